#!/usr/bin/env python3
"""Tables of results/detection/summary.md from suite runs (robust, paper).

Usage: python3 results/detection/tables.py OUT_ROBUST OUT_PAPER [REFERENCE_SUMMARY_JSON]
Prints markdown: the side-by-side table, recall over observable windows, the
missed windows by class, the robust wall failures and the paper failures.
A true window is observable when its outcome in the room record says so
(scoring's `observable`, session 4, when the suite passes the mapped points'
positions to ScoreRoom); for records without it, when the room record's
window_stats gives it points > 0 (enough points with a temperature on it; the
session-3 criterion).
"""
import glob
import json
import os
import sys

rob_dir, pap_dir = sys.argv[1], sys.argv[2]
ref = sys.argv[3] if len(sys.argv) > 3 else 'results/regression/robust/summary.json'


def rooms(d):
    return [json.load(open(f)) for f in sorted(glob.glob(d + '/rooms/*.json'))]


def is_observable(d, o):
    if 'observable' in o:
        return o['observable']
    pts = {w['id']: w['points'] for w in d.get('window_stats', [])}
    return pts.get(o['id'], 0) > 0


def observable_recall(rs):
    obs = hit = 0
    for d in rs:
        for o in d['windows']['outcomes']:
            if is_observable(d, o):
                obs += 1
                hit += 1 if o['matched'] else 0
    return obs, hit


def row(name, s, rs):
    w, x = s['walls'], s['windows']
    obs, hit = observable_recall(rs) if rs else (0, 0)
    ro = '%.3f (%d/%d)' % (hit / obs, hit, obs) if obs else '–'
    return '| %s | %.3f | %.4f | %.3f | %d/%d | %.3f / %.3f / %.3f | %s | %.3f |' % (
        name, w['success_rate'], w['mean_offset_error_m'], w['mean_angle_error_deg'],
        w.get('rooms_detected', 0), s['rooms'], x['precision'], x['recall'], x['f1'], ro,
        x['mean_iou'])


R, P = rooms(rob_dir), rooms(pap_dir)
rob = json.load(open(rob_dir + '/summary.json'))
pap = json.load(open(pap_dir + '/summary.json'))
old = json.load(open(ref))
print('| variant | walls success | mean offset err (m) | mean angle err (°) | rooms with walls |'
      ' windows P / R / f1 | recall (observable) | mean IoU |')
print('|---|---|---|---|---|---|---|---|')
print(row('robust (this run)', rob, R))
print(row('robust (reference summary)', old, []))
print(row('paper (baseline, no threshold)', pap, P))
print()
print('Missed true windows (robust) by class:')
cls = {}
for d in R:
    for o in d['windows']['outcomes']:
        if o['matched']:
            continue
        k = 'walls stage failed' if d['failed_stage'] else (
            'observable' if is_observable(d, o) else 'unobservable')
        cls.setdefault(k, []).append('%s/%s(%s)' % (d['room'], o['id'], o['state']))
for k, v in sorted(cls.items()):
    print('- %s: %d — %s' % (k, len(v), ', '.join(v)))
print()
print('False detections (robust): unmatched detected windows, wall-plane size and label:')
for d in R:
    used = {o['detected'] for o in d['windows']['outcomes'] if o['matched']}
    fps = []
    for i, w in enumerate(d['result']['windows']):
        if i in used:
            continue
        c = w['corners']
        width = ((c[1][0] - c[0][0]) ** 2 + (c[1][1] - c[0][1]) ** 2) ** 0.5
        fps.append('%.2f x %.2f m %s' % (width, c[2][2] - c[0][2], w['label']))
    if fps:
        print('- %s: %s' % (d['room'], '; '.join(fps)))
print()
print('Robust rooms whose walls fail the 10 cm / 2° test:')
for d in R:
    if not d['walls'].get('success'):
        print('- `%s`: %s' % (d['room'], d.get('failure') or (
            'walls ok (one inferred), mean offset error %.2f m, confidence %.2f' %
            (d['walls']['offset_error_m'], d['walls']['confidence']))))
print()
print('| room | stage | reason |')
print('|---|---|---|')
for d in P:
    w = d['walls']
    if w.get('success'):
        continue
    fs, fl = d.get('failed_stage', ''), d.get('failure', '')
    if not fs:
        print('| `%s` | walls accepted but wrong | mean offset error %.2f m, angle %.2f°, '
              'confidence %.2f |' % (d['room'], w['offset_error_m'], w['angle_error_deg'],
                                     w['confidence']))
    else:
        print('| `%s` | %s | %s |' % (d['room'], fs, fl.replace('|', '/')))
