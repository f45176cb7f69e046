#!/usr/bin/env python3
"""Per-room failure reasons of a paper-variant suite run (results/paper_failures.md).

Usage: python3 tools/analysis/paper_failures.py OUT_DIR
Per room: whether the walls succeeded (within 10 cm and 2°), their errors and
confidence, Algorithm 1's failure or note, and the windows true / detected /
matched. The first table groups the rooms by their first failure.
"""
import collections
import glob
import json
import sys


def reason(d):
    res = d['result']
    walls = d['walls']
    if d['failed_stage']:
        msg = d['failure']
        if 'slope test' in msg:
            return 'walls: no rotation passed the slope test'
        if 'a line holds' in msg:
            return 'walls: no rotation gave supported lines'
        if 'no supported point' in msg:
            return 'walls: an axis without a supported point'
        return d['failed_stage'] + ': ' + msg.split(';')[0]
    if not walls.get('success'):
        off = walls.get('offset_error_m', 0.0)
        if off > 1.0:
            return 'walls: a line beyond the room (facade or clutter run taken)'
        if walls.get('confidence', 1.0) < 1.0:
            return 'walls: accepted with a corner unsupported, > 10 cm or > 2° off'
        return 'walls: > 10 cm or > 2° off with four supported corners'
    w = d['windows']
    if w['matched'] < w['true']:
        return 'windows: walls right, %s' % ('some windows missed' if w['matched'] else
                                               'every window missed')
    return 'ok'


def main():
    out = sys.argv[1]
    rooms = [json.load(open(f)) for f in sorted(glob.glob(out + '/rooms/*.json'))]
    groups = collections.Counter(reason(d) for d in rooms)
    print('| first failure | rooms |')
    print('|---|---|')
    for k, v in groups.most_common():
        print('| %s | %d |' % (k, v))
    print()
    print('| room | clutter | walls | offset err (m) | angle err (°) | confidence | '
          'windows true / detected / matched | reason | Algorithm 1 |')
    print('|---|---|---|---|---|---|---|---|---|')
    for d in rooms:
        walls, w, res = d['walls'], d['windows'], d['result']
        note = d['failure'] if d['failed_stage'] else res['walls'].get('note', '')
        print('| %s | %s | %s | %.3f | %.2f | %.2f | %d / %d / %d | %s | %s |' % (
            d['room'], 'yes' if 'clutter' in d['features'] else 'no',
            'ok' if walls.get('success') else 'no', walls.get('offset_error_m', 0.0),
            walls.get('angle_error_deg', 0.0), walls.get('confidence', 0.0), w['true'],
            w['detected'], w['matched'], reason(d), note.replace('|', '/')))


if __name__ == '__main__':
    main()
