#!/usr/bin/env python3
"""Where a true window's 64-point roughness comes from, by surface pair (session 4, issue 5).

usage: /usr/bin/python3 roughness_pairs.py DATASET [DATASET ...]   (needs python3-numpy)

For every true window of a dataset folder (thermo simulate): the mapped points of
mapped/cloud.ply inside the true rectangle and within -0.05..0.35 m behind the
wall plane (about the labeler's band), joined with truth/labels.bin (surface label
and true field temperature per point, same order). An octree-like subsample of 64
points (voxel size bisected until 64 voxels are occupied, the point nearest each
voxel centre, as core/src/octree.cpp) and its K = 4 nearest-neighbour graph give
the roughness d = mean over j of (1/K) sum_kNN |t_j - t_k| for the mapped and the
true temperatures. Each graph edge is attributed to the surface pair of its ends
(glass-glass, frame-glass, sash-sash, ...), so the printed shares say how much of
d is steps between elements and how much is within one element; "grad" is the
part a least-squares plane (1, a, b) of the true field predicts for each edge
(|grad f . dx|), i.e. gradient x spacing. Approximate: the band is a fixed depth
range, not core::FilterWallPoints; scenarios/src/window_stats.cpp is the exact one.
"""
import json
import struct
import sys

import numpy as np

NAMES = {1: 'wall', 2: 'floor', 3: 'ceiling', 4: 'glass', 5: 'frame', 6: 'sash', 7: 'clutter',
         8: 'heater', 9: 'outside'}
K = 4


def load(d):
    raw = open(d + '/mapped/cloud.ply', 'rb').read()
    h = raw.index(b'end_header\n') + len(b'end_header\n')
    hdr = raw[:h].decode(errors='ignore')
    nv = int(hdr.split('element vertex ')[1].split()[0])
    dt = np.dtype([('x', '<f4'), ('y', '<f4'), ('z', '<f4'), ('t', '<f4'), ('r', '<f4'),
                   ('seen', 'u1'), ('st', '<u2')])
    V = np.frombuffer(raw[h:h + nv * dt.itemsize], dtype=dt)
    L = open(d + '/truth/labels.bin', 'rb').read()
    ns = struct.unpack('<I', L[12:16])[0]
    off = 16
    recs = []
    ldt = np.dtype([('label', 'u1'), ('win', '<i2'), ('surf', '<u4'), ('tc', '<f4')])
    for _ in range(ns):
        c = struct.unpack('<Q', L[off:off + 8])[0]
        off += 8
        recs.append(np.frombuffer(L[off:off + c * 11], dtype=ldt))
        off += c * 11
    T = np.concatenate(recs)
    assert len(T) == nv, (len(T), nv)
    return V, T, json.load(open(d + '/truth/ground_truth.json'))


def octree64(P, n=64):
    lo = P.min(0)
    size_hi, size_lo = float(np.ptp(P, 0).max()) + 1e-6, 1e-4
    best = None
    for _ in range(40):
        s = np.sqrt(size_hi * size_lo)
        keys = np.floor((P - lo) / s).astype(np.int64)
        _, inv = np.unique(keys, axis=0, return_inverse=True)
        m = inv.max() + 1
        if m >= n:
            size_lo = s
            best = (s, keys, inv)
            if m == n:
                break
        else:
            size_hi = s
    s, keys, inv = best
    centre = lo + (keys + 0.5) * s
    dist = np.linalg.norm(P - centre, axis=1)
    chosen = {}
    for i in np.argsort(dist, kind='stable'):
        chosen.setdefault(inv[i], i)
    idx = np.array(sorted(chosen.values()))
    if len(idx) > n:  # surplus voxels: keep a seeded random n
        idx = np.sort(np.random.default_rng(0).choice(idx, n, replace=False))
    return idx


def main():
    for d in sys.argv[1:]:
        V, T, g = load(d)
        P = np.stack([V['x'], V['y'], V['z']], 1).astype(float)
        for w in g['windows']:
            C = np.array(w['corners'])
            o = C[0]
            a = C[1] - o
            b = C[3] - o
            W = np.linalg.norm(a)
            H = np.linalg.norm(b)
            a /= W
            b /= H
            n = np.cross(a, b)
            q = P - o
            u = q @ a
            v = q @ b
            dep = q @ n
            if (-o) @ n > 0:
                dep = -dep
            m = (u >= 0) & (u <= W) & (v >= 0) & (v <= H) & (dep > -0.05) & (dep < 0.35) & \
                np.isfinite(V['t'])
            ids = np.nonzero(m)[0]
            if len(ids) < 64:
                continue
            s = ids[octree64(P[ids])]
            X = P[s]
            tm = V['t'][s].astype(float)
            tf = T['tc'][s].astype(float)
            lab = T['label'][s]
            D = np.linalg.norm(X[:, None] - X[None], axis=2)
            np.fill_diagonal(D, np.inf)
            nb = np.argsort(D, 1)[:, :K]
            A = np.stack([np.ones(len(s)), u[s], v[s]], 1)
            coef = np.linalg.lstsq(A, tf, rcond=None)[0]
            nn = len(s)
            print(f"{d.rstrip('/').split('/')[-1]} {w['id']} {w['state']} opening {w['opening']} "
                  f"severity {w['leak_severity']}: band points {len(ids)}, "
                  f"spacing {np.mean(D[np.arange(nn)[:, None], nb]):.3f} m")
            print(f"  d mapped {np.mean(np.abs(tm[:, None] - tm[nb])):.3f} K  field "
                  f"{np.mean(np.abs(tf[:, None] - tf[nb])):.3f} K  plane-gradient part "
                  f"{np.mean(np.abs(coef[1] * (u[s][:, None] - u[s][nb]) + coef[2] * (v[s][:, None] - v[s][nb]))):.3f} K"
                  f"  (|grad| {np.hypot(coef[1], coef[2]):.2f} K/m)")
            share = {}
            for j in range(nn):
                for k in nb[j]:
                    key = '-'.join(sorted((NAMES.get(lab[j], str(lab[j])),
                                           NAMES.get(lab[k], str(lab[k])))))
                    e = share.setdefault(key, [0, 0.0, 0.0])
                    e[0] += 1
                    e[1] += abs(tm[j] - tm[k]) / (K * nn)
                    e[2] += abs(tf[j] - tf[k]) / (K * nn)
            for key, (cnt, dm, df) in sorted(share.items(), key=lambda x: -x[1][1]):
                print(f"    {key:14s} edges {cnt:3d}  adds to d: mapped {dm:.3f} K  field {df:.3f} K")


if __name__ == '__main__':
    main()
