#!/usr/bin/env python3
"""Per-state table of the true windows' variance and roughness from a suite run.

usage: window_stats.py SUITE_OUT_DIR > window_stats.md

Reads SUITE_OUT_DIR/rooms/*.json (the `window_stats` of every room, computed by
scenarios/src/window_stats.cpp on the labeler's point set) and prints, per
state, the window count and the median and interquartile range (25th-75th
percentile, linear interpolation) of the variance (K^2), the roughness (K) and
the roughness relative to the standard deviation (d / sigma: about 1.13 for
independent neighbours, near 0 for a smooth field).
"""
import glob
import json
import math
import os
import sys


def quantile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    x = q * (len(v) - 1)
    i = int(math.floor(x))
    j = min(i + 1, len(v) - 1)
    return v[i] + (x - i) * (v[j] - v[i])


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: window_stats.py SUITE_OUT_DIR")
    rooms = sorted(glob.glob(os.path.join(sys.argv[1], "rooms", "*.json")))
    if not rooms:
        sys.exit(f"window_stats.py: no rooms/*.json under {sys.argv[1]}")
    by_state = {}
    unseen = {}
    for path in rooms:
        with open(path) as f:
            room = json.load(f)
        for w in room.get("window_stats", []):
            if w["points"] == 0:
                unseen[w["state"]] = unseen.get(w["state"], 0) + 1
                continue
            sd = math.sqrt(max(w["variance_k2"], 1e-12))
            by_state.setdefault(w["state"], []).append(
                (w["variance_k2"], w["roughness_k"], w["roughness_k"] / sd))
    print(f"{len(rooms)} rooms\n")
    print("| state | windows | variance K² median | IQR | roughness K median | IQR "
          "| roughness/σ median | IQR |")
    print("|---|---|---|---|---|---|---|---|")
    for state in ("closed", "open", "tilted", "damaged"):
        rows = by_state.get(state, [])
        cells = [state, str(len(rows))]
        for k in range(3):
            col = [r[k] for r in rows]
            cells.append(f"{quantile(col, 0.5):.3f}")
            cells.append(f"{quantile(col, 0.25):.3f}–{quantile(col, 0.75):.3f}")
        print("| " + " | ".join(cells) + " |")
    if unseen:
        print("\nWindows without enough sampled points (not counted): " +
              ", ".join(f"{k} {v}" for k, v in sorted(unseen.items())))


if __name__ == "__main__":
    main()
