#!/usr/bin/env python3
"""Window by window: one window-statistics form in two suite runs of the same rooms.

usage: compare_runs.py RUN_A RUN_B [FIELD ...]   (default fields: variance_k2 roughness_k
roughness_field_k roughness_full_k)

Prints, per state, the median of each field in A and B and the median of B − A over
the windows present in both (same room, same window id, seen in both). Used for the
frame–glass continuity before/after (session 4) and the noise-off run.
"""
import glob
import json
import os
import statistics
import sys


def load(d):
    out = {}
    for path in glob.glob(os.path.join(d, "rooms", "*.json")):
        room = json.load(open(path))
        for w in room.get("window_stats", []):
            if w["points"]:
                out[(room["room"], w["id"])] = w
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: compare_runs.py RUN_A RUN_B [FIELD ...]")
    a, b = load(sys.argv[1]), load(sys.argv[2])
    fields = sys.argv[3:] or ["variance_k2", "roughness_k", "roughness_field_k", "roughness_full_k"]
    keys = sorted(set(a) & set(b))
    print(f"{len(keys)} windows in both runs\n")
    print("| state | windows | " + " | ".join(f"{f} A → B (median B−A)" for f in fields) + " |")
    print("|---|---|" + "---|" * len(fields))
    for state in ("closed", "open", "tilted", "damaged"):
        ks = [k for k in keys if a[k]["state"] == state]
        if not ks:
            continue
        cells = [state, str(len(ks))]
        for f in fields:
            ks_f = [k for k in ks if f in a[k] and f in b[k]]
            if not ks_f:
                cells.append("n/a")
                continue
            ma = statistics.median(a[k][f] for k in ks_f)
            mb = statistics.median(b[k][f] for k in ks_f)
            md = statistics.median(b[k][f] - a[k][f] for k in ks_f)
            cells.append(f"{ma:.3f} → {mb:.3f} ({md:+.3f})")
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
