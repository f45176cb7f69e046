#!/usr/bin/env python3
"""Why the paper variant misses windows: one reason per missed window.

Usage: python3 tools/analysis/paper_windows.py PAPER_OUT SIM_CACHE [ROBUST_OUT]
PAPER_OUT is a `thermo suite --variant paper` output folder, SIM_CACHE the
`--sim-cache` folder of that run (the mapped clouds and ground truth of its
rooms), ROBUST_OUT optionally the robust run of the same suite (to show how
many of each group the robust variant finds).

Only rooms without clutter whose walls the paper variant found are read, so
the reasons concern the window stages alone. For each true window the paper
run did not match, the points of the mapped cloud on the window are those
within 0.05 m inside its true rectangle (along the wall and in height) and
between 0.10 m in front of the true wall plane and 0.60 m behind it (glass,
frame and reveal). The reasons, first that applies:

  not in the thermal cloud   fewer coloured points on the window than the
                             smallest cluster kept (30): not scanned, or no
                             image coloured them. An input limitation, shared
                             by every variant.
  glass not in the cold tail fewer than half of the coloured window points
                             pass the paper threshold (μ ∓ σ of the room's
                             wall points, result.json wall_threshold_c):
                             the method's assumption that windows are the
                             room's temperature extreme does not hold here.
  no rectangle on it         its points pass the threshold but no detected
                             rectangle overlaps the window.
  rectangle too large        the best overlapping rectangle is larger than
                             the window: the candidates around it (cold wall
                             below an open window, reveal, a neighbouring
                             window) belong to its cluster, and the paper
                             takes the cluster's extremes as the rectangle.
  rectangle too small        the best overlapping rectangle is smaller:
                             only part of the window passes the threshold, or
                             its candidates fall into several clusters.
"""
import collections
import glob
import json
import math
import os
import sys

import numpy as np

MIN_CLUSTER = 30


def read_ply(path):
    with open(path, 'rb') as f:
        data = f.read()
    end = data.index(b'end_header\n') + len(b'end_header\n')
    types = {'float': '<f4', 'uchar': 'u1', 'ushort': '<u2'}
    fields = []
    for line in data[:end].decode().splitlines():
        parts = line.split()
        if parts[:1] == ['property']:
            fields.append((parts[2], types[parts[1]]))
    return np.frombuffer(data[end:], dtype=np.dtype(fields))


def rect_iou(a, b):
    iu = max(0.0, min(a[1], b[1]) - max(a[0], b[0]))
    iz = max(0.0, min(a[3], b[3]) - max(a[2], b[2]))
    inter = iu * iz
    union = (a[1] - a[0]) * (a[3] - a[2]) + (b[1] - b[0]) * (b[3] - b[2]) - inter
    return inter / union if union > 0 else 0.0


def window_frame(truth_window, truth_wall):
    corners = np.array(truth_window['corners'])
    direction = np.array(truth_wall['direction'])
    normal = np.array(truth_wall['normal'])  # into the room
    origin = corners[0, :2]
    u = (corners[:, :2] - origin) @ direction
    return origin, direction, normal, (u.min(), u.max(), corners[:, 2].min(), corners[:, 2].max())


def classify(record, truth, cloud, outcome, truth_window):
    wall = truth['walls'][truth_window['wall']]
    origin, direction, normal, rect = window_frame(truth_window, wall)
    xyz = np.stack([cloud['x'], cloud['y'], cloud['z']], 1).astype(float)
    t = cloud['temperature'].astype(float)
    u = (xyz[:, :2] - origin) @ direction
    depth = xyz[:, :2] @ normal - wall['offset']  # > 0 in the room
    inside = ((u > rect[0] + 0.05) & (u < rect[1] - 0.05) & (xyz[:, 2] > rect[2] + 0.05) &
              (xyz[:, 2] < rect[3] - 0.05) & (depth < 0.10) & (depth > -0.60))
    coloured = inside & np.isfinite(t)
    n = int(coloured.sum())
    if n < MIN_CLUSTER:
        return 'not in the thermal cloud', n, float('nan'), float('nan')
    side = wall['side']
    detected = None
    for m in record['detail'].get('wall_matches', []):
        if m['truth'] == side:
            detected = m['detected']
    thresholds = record['result'].get('wall_threshold_c', [])
    median = float(np.median(t[coloured]))
    if detected is None or not thresholds:
        return 'no threshold recorded', n, median, float('nan')
    thr = thresholds[detected]
    cooling = record['result'].get('detection_season') == 'cooling'
    passing = (t[coloured] > thr) if cooling else (t[coloured] < thr)
    if passing.mean() < 0.5:
        return 'glass not in the cold tail', n, median, thr
    best, best_area = 0.0, None
    for w in record['result']['windows']:
        c = np.array(w['corners'])
        if np.abs(c[:, :2] @ normal - wall['offset']).mean() > 0.6:
            continue
        du = (c[:, :2] - origin) @ direction
        r = (du.min(), du.max(), c[:, 2].min(), c[:, 2].max())
        iou = rect_iou(rect, r)
        if iou > best:
            best, best_area = iou, (r[1] - r[0]) * (r[3] - r[2])
    if best_area is None:
        return 'no rectangle on it', n, median, thr
    area = (rect[1] - rect[0]) * (rect[3] - rect[2])
    return ('rectangle too large' if best_area > area else 'rectangle too small'), n, median, thr


def main():
    paper_out, cache = sys.argv[1], sys.argv[2]
    robust = {}
    if len(sys.argv) > 3:
        for f in glob.glob(sys.argv[3] + '/rooms/*.json'):
            d = json.load(open(f))
            for o in d['windows']['outcomes']:
                robust[(d['room'], o['id'])] = o['matched']
    reasons = collections.Counter()
    robust_found = collections.Counter()
    rows = []
    rooms = matched = true = 0
    for f in sorted(glob.glob(paper_out + '/rooms/*.json')):
        d = json.load(open(f))
        if 'clutter' in d['features'] or not d['walls'].get('success'):
            continue
        entries = glob.glob(os.path.join(cache, d['room'] + '-' + '?' * 16))
        if len(entries) != 1:
            sys.exit('paper_windows.py: %s: expected one cache entry of room %s, found %d' %
                     (cache, d['room'], len(entries)))
        truth = json.load(open(os.path.join(entries[0], 'ground_truth.json')))
        cloud = read_ply(os.path.join(entries[0], 'cloud.ply'))
        by_id = {w['id']: w for w in truth['windows']}
        rooms += 1
        for o in d['windows']['outcomes']:
            true += 1
            if o['matched']:
                matched += 1
                continue
            why, n, median, thr = classify(d, truth, cloud, o, by_id[o['id']])
            reasons[why] += 1
            if robust.get((d['room'], o['id'])):
                robust_found[why] += 1
            rows.append((d['room'], o['id'], o['state'], by_id[o['id']]['glazing_u'], n, median,
                         thr, why, robust.get((d['room'], o['id']))))
    missed = true - matched
    print('Rooms without clutter whose walls the paper variant found: %d; true windows %d, '
          'matched %d (recall %.3f), missed %d.' % (rooms, true, matched,
                                                    matched / true if true else math.nan, missed))
    print()
    header = '| reason | missed windows | share of missed |'
    if robust:
        header += ' found by robust |'
    print(header)
    print('|---|---|---|' + ('---|' if robust else ''))
    for why, k in reasons.most_common():
        line = '| %s | %d | %.2f |' % (why, k, k / missed)
        if robust:
            line += ' %d of %d |' % (robust_found[why], k)
        print(line)
    print()
    print('| room | window | state | glazing U | coloured points | median °C | threshold °C | '
          'reason | robust |')
    print('|---|---|---|---|---|---|---|---|---|')
    for r in rows:
        print('| %s | %s | %s | %.2f | %d | %s | %s | %s | %s |' % (
            r[0], r[1], r[2], r[3], r[4], '–' if math.isnan(r[5]) else '%.2f' % r[5],
            '–' if math.isnan(r[6]) else '%.2f' % r[6], r[7],
            '' if r[8] is None else ('found' if r[8] else 'missed')))


if __name__ == '__main__':
    main()
