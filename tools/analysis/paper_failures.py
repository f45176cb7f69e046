#!/usr/bin/env python3
"""Per-room failure reasons of a paper-variant suite run (results/paper_failures.md).

Usage: python3 tools/analysis/paper_failures.py OUT_DIR
Per room: whether the walls succeeded (within 10 cm and 2°), their errors and
confidence, Algorithm 1's failure or note, the windows true / detected /
matched, and how many of Algorithm 1's 90 rotations (θ1 = 1°, θ2 = 8°) put
all eight axis points on the room's four walls, one wall per axis, by the
geometry of the room and station 0 alone (from the scenario: no occlusion, no
windows). A room with 0 such rotations fails by the method's own assumption
(every axis must meet its own wall); a room with some fails for another
reason (clutter, windows on the axes, noise). The first table groups the
rooms by their first failure.
"""
import collections
import glob
import json
import math
import os
import sys

import yaml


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


def wall_hit(p, angle, size):
    """The wall (x0, x1, y0, y1) that the ray from p at `angle` meets first."""
    c, s = math.cos(angle), math.sin(angle)
    hits = []
    if c < -1e-12:
        hits.append((-p[0] / c, 'x0'))
    if c > 1e-12:
        hits.append(((size[0] - p[0]) / c, 'x1'))
    if s < -1e-12:
        hits.append((-p[1] / s, 'y0'))
    if s > 1e-12:
        hits.append(((size[1] - p[1]) / s, 'y1'))
    return min(hits)[1]


def feasible_rotations(scenario, theta2_deg=8.0, rotations=90):
    """Rotations (1° apart) whose four axes and their θ2-rotated copies from
    station 0 each meet one wall, four different walls."""
    size = [float(v) for v in scenario['room']['size']]
    station = scenario['stations'][0]
    position = [float(v) for v in station['position']]
    # Station 0's heading in the room frame (headings are given in W, the
    # room is turned by room.yaw_deg in W; docs/frames.md).
    heading = float(station.get('yaw_deg', 0.0)) - float(scenario['room'].get('yaw_deg', 0.0))
    count = 0
    for phi in range(rotations):
        walls = []
        for k in range(4):
            a = math.radians(heading - phi + 90 * k)
            first = wall_hit(position, a, size)
            if first != wall_hit(position, a - math.radians(theta2_deg), size):
                break
            walls.append(first)
        if len(walls) == 4 and len(set(walls)) == 4:
            count += 1
    return count


def feasible(out, d):
    path = os.path.join(out, 'scenarios', d['room'] + '.yaml')
    if not os.path.exists(path):
        return '?'
    return str(feasible_rotations(yaml.safe_load(open(path))))


def main():
    out = sys.argv[1]
    rooms = [json.load(open(f)) for f in sorted(glob.glob(out + '/rooms/*.json'))]
    groups = collections.Counter(reason(d) for d in rooms)
    print('| first failure | rooms |')
    print('|---|---|')
    for k, v in groups.most_common():
        print('| %s | %d |' % (k, v))
    print()
    rotations = {d['room']: feasible(out, d) for d in rooms}
    failed = [d for d in rooms if not d['walls'].get('success')]
    possible = [rotations[d['room']] for d in failed]
    impossible = sum(1 for p in possible if p == '0')
    known = [int(p) for p in possible if p not in ('?', '0')]
    print('Walls failed in %d of %d rooms; in %d of them no rotation puts the eight axis '
          'points on four different walls (the method cannot succeed there); the others allow '
          '%s rotations (min–max), so they fail on what lies on the axes (clutter, windows, '
          'noise), not on the room\'s geometry.' % (
              len(failed), len(rooms), impossible,
              '%d–%d' % (min(known), max(known)) if known else 'no'))
    print()
    print('| room | clutter | walls | offset err (m) | angle err (°) | confidence | '
          'windows true / detected / matched | reason | rotations possible | Algorithm 1 |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for d in rooms:
        walls, w, res = d['walls'], d['windows'], d['result']
        note = d['failure'] if d['failed_stage'] else res['walls'].get('note', '')
        print('| %s | %s | %s | %.3f | %.2f | %.2f | %d / %d / %d | %s | %s | %s |' % (
            d['room'], 'yes' if 'clutter' in d['features'] else 'no',
            'ok' if walls.get('success') else 'no', walls.get('offset_error_m', 0.0),
            walls.get('angle_error_deg', 0.0), walls.get('confidence', 0.0), w['true'],
            w['detected'], w['matched'], reason(d), rotations[d['room']], note.replace('|', '/')))


if __name__ == '__main__':
    main()
