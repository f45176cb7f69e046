#!/usr/bin/env python3
"""Stage-ablation table with 95 % Wilson intervals from suite output folders.

Usage: python3 tools/analysis/ablation.py [--rooms-of DIR] NAME=OUT_DIR [NAME=OUT_DIR ...]
With --rooms-of, every run is restricted to the rooms DIR holds (a run on a
subset of the suite compared with full runs on the same rooms).
Each OUT_DIR is a `thermo suite` output folder (rooms/*.json). Per run: walls
success over rooms, windows precision (matched / detected), recall (matched /
true), recall on rooms without clutter, label accuracy (right / matched and
labelled), each with its 95 % Wilson score interval; f1 as a point value.
"""
import glob
import json
import math
import os
import sys


def wilson(k, n, z=1.959964):
    if n == 0:
        return float('nan'), float('nan'), float('nan')
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return p, c - h, c + h


def fmt(k, n):
    p, lo, hi = wilson(k, n)
    if n == 0:
        return '– (0)'
    return '%.3f [%.3f, %.3f] (%d/%d)' % (p, lo, hi, k, n)


def counts(out, only=None):
    c = dict(rooms=0, walls_ok=0, det=0, true=0, matched=0, true_nc=0, matched_nc=0,
             labelled=0, right=0)
    for f in sorted(glob.glob(out + '/rooms/*.json')):
        d = json.load(open(f))
        if only is not None and d['room'] not in only:
            continue
        c['rooms'] += 1
        c['walls_ok'] += 1 if d['walls'].get('success') else 0
        w = d['windows']
        c['det'] += w['detected']
        c['true'] += w['true']
        c['matched'] += w['matched']
        no_clutter = 'clutter' not in d.get('features', [])
        for o in w['outcomes']:
            if no_clutter:
                c['true_nc'] += 1
                c['matched_nc'] += 1 if o['matched'] else 0
            if o['matched'] and o.get('labelled', True):
                c['labelled'] += 1
                truth = 'open' if o['state'] == 'tilted' else o['state']
                c['right'] += 1 if o['predicted'] == truth else 0
    return c


def main():
    print('| run | rooms | walls success | windows precision | windows recall | '
          'recall, no clutter | f1 | label accuracy |')
    print('|---|---|---|---|---|---|---|---|')
    args = sys.argv[1:]
    only = None
    if args and args[0] == '--rooms-of':
        only = {os.path.basename(f)[:-5] for f in glob.glob(args[1] + '/rooms/*.json')}
        args = args[2:]
    for arg in args:
        name, out = arg.split('=', 1)
        c = counts(out, only)
        p = c['matched'] / c['det'] if c['det'] else 0.0
        r = c['matched'] / c['true'] if c['true'] else 0.0
        f1 = 2 * p * r / (p + r) if p + r else 0.0
        print('| %s | %d | %s | %s | %s | %s | %.3f | %s |' % (
            name, c['rooms'], fmt(c['walls_ok'], c['rooms']), fmt(c['matched'], c['det']),
            fmt(c['matched'], c['true']), fmt(c['matched_nc'], c['true_nc']), f1,
            fmt(c['right'], c['labelled'])))


if __name__ == '__main__':
    main()
