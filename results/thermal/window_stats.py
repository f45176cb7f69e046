#!/usr/bin/env python3
"""Per-state tables of the true windows' variance and roughness forms from a suite run.

usage: window_stats.py SUITE_OUT_DIR [--svg FILE] > window_stats_table.md

Reads SUITE_OUT_DIR/rooms/*.json (the `window_stats` of every room, computed by
scenarios/src/window_stats.cpp) and prints, per state, the window count and the
median and interquartile range (25th-75th percentile, linear interpolation) of:

  variance      Σ(t − μ)²/n on the labeler's 64-point octree sample (K²)
  d64           roughness d(x, K = 4) on that sample (K), the paper's statistic
  d64/σ         d64 over the sample's standard deviation (≈ 1.13 for independent
                neighbours, ≈ 0 for a smooth field)
  d64 field     d64 of the TRUE field at the same 64 points (no camera, no mapping)
  d64 error     d64 of (mapped − field): what camera and mapping add, at most
  d64 occl.fix  d64 with the points mapped from a blind image set to truth + bias
  d64 detr.     d64 of the residual after a quadratic fit in the wall plane
  d full        d(x, 4) over all band points in the rectangle (full density)
  d full field  the same on the true field

The fields absent in records written before session 4 are skipped. With --svg,
also writes a log-log plot of variance against four roughness forms (d64, d64
field, d64 detrended, d full), one colour per state; headless Chromium turns it
into a PNG (see window_stats.md).
"""
import glob
import json
import math
import os
import sys

STATES = ("closed", "open", "tilted", "damaged")
COLOURS = {"closed": "#286edc", "open": "#e68214", "tilted": "#963cc8", "damaged": "#c81e1e"}
FORMS = [  # (label, function of a window_stats entry, unit)
    ("variance", lambda w: w["variance_k2"], "K²"),
    ("d64", lambda w: w["roughness_k"], "K"),
    ("d64/σ", lambda w: w["roughness_k"] / math.sqrt(max(w["variance_k2"], 1e-12)), ""),
    ("d64 field", lambda w: w["roughness_field_k"], "K"),
    ("d64 error", lambda w: w["roughness_error_k"], "K"),
    ("d64 occl.fix", lambda w: w["roughness_occlusion_fixed_k"], "K"),
    ("d64 detr.", lambda w: w["roughness_detrended_k"], "K"),
    ("d full", lambda w: w["roughness_full_k"], "K"),
    ("d full field", lambda w: w["roughness_full_field_k"], "K"),
    ("d full/σ", lambda w: w["roughness_full_k"] / math.sqrt(max(w["variance_k2"], 1e-12)), ""),
]


def quantile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    x = q * (len(v) - 1)
    i = int(math.floor(x))
    j = min(i + 1, len(v) - 1)
    return v[i] + (x - i) * (v[j] - v[i])


def load(out_dir):
    rooms = sorted(glob.glob(os.path.join(out_dir, "rooms", "*.json")))
    if not rooms:
        sys.exit(f"window_stats.py: no rooms/*.json under {out_dir}")
    by_state, unseen = {}, {}
    for path in rooms:
        with open(path) as f:
            room = json.load(f)
        for w in room.get("window_stats", []):
            if w["points"] == 0:
                unseen[w["state"]] = unseen.get(w["state"], 0) + 1
                continue
            by_state.setdefault(w["state"], []).append(w)
    return len(rooms), by_state, unseen


def value(form, w):
    try:
        return form[1](w)
    except KeyError:
        return None


def table(by_state):
    forms = [f for f in FORMS if any(value(f, w) is not None for ws in by_state.values()
                                     for w in ws)]
    print("| state | windows | " + " | ".join(f"{f[0]}{' ' + f[2] if f[2] else ''}"
                                            for f in forms) + " |")
    print("|---|---|" + "---|" * len(forms))
    for state in STATES:
        ws = by_state.get(state, [])
        cells = [state, str(len(ws))]
        for f in forms:
            col = [v for v in (value(f, w) for w in ws) if v is not None]
            cells.append(f"{quantile(col, 0.5):.3f} ({quantile(col, 0.25):.2f}–"
                         f"{quantile(col, 0.75):.2f})" if col else "n/a")
        print("| " + " | ".join(cells) + " |")


DECOMPOSITION = [  # (label, function); medians over a state's windows with the mapping truth
    ("d64 field", lambda w: w["roughness_field_k"]),
    ("camera+mapping: d64 − d64 field", lambda w: w["roughness_k"] - w["roughness_field_k"]),
    ("d64 error (bound)", lambda w: w["roughness_error_k"]),
    ("wrong image: d64 − occl.fix", lambda w: w["roughness_k"] - w["roughness_occlusion_fixed_k"]),
    ("occluded pts", lambda w: w["occluded_points"]),
    ("trend: d64 − d64 detr.", lambda w: w["roughness_k"] - w["roughness_detrended_k"]),
    ("spacing: d64 field − d full field", lambda w: w["roughness_field_k"] - w["roughness_full_field_k"]),
    ("d full − d full field", lambda w: w["roughness_full_k"] - w["roughness_full_field_k"]),
]


def decomposition(by_state):
    rows = []
    for state in STATES:
        ws = [w for w in by_state.get(state, []) if "roughness_error_k" in w]
        if not ws:
            continue
        cells = [state, str(len(ws))]
        for label, f in DECOMPOSITION:
            m = quantile([f(w) for w in ws], 0.5)
            if label == "occluded pts":
                cells.append(f"{m:.0f}")
            elif label == "d64 field":
                cells.append(f"{m:.3f}")
            else:
                cells.append(f"{m:+.3f}")
        rows.append("| " + " | ".join(cells) + " |")
    if not rows:
        return
    print("\nDecomposition of d64 (K; median over the state's windows of each difference)\n")
    print("| state | windows | " + " | ".join(d[0] for d in DECOMPOSITION) + " |")
    print("|---|---|" + "---|" * len(DECOMPOSITION))
    print("\n".join(rows))


def svg(by_state, path):
    panels = [("d64 (paper's 64-point sample)", FORMS[1]), ("d64 of the true field", FORMS[3]),
              ("d64 after a quadratic detrend", FORMS[6]), ("d at full density", FORMS[7])]
    pw, ph, ml, mb, mt = 420, 320, 60, 45, 30
    width, height = 2 * pw, 2 * ph + 30
    xs = [w["variance_k2"] for ws in by_state.values() for w in ws if w["variance_k2"] > 0]
    x_lo, x_hi = math.log10(max(min(xs), 1e-3)) - 0.1, math.log10(max(xs)) + 0.1
    y_lo, y_hi = math.log10(0.02), math.log10(5.0)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="11"><rect width="100%" height="100%" '
           f'fill="white"/>']
    for p, (title, form) in enumerate(panels):
        ox, oy = (p % 2) * pw, (p // 2) * ph
        x0, x1, y0, y1 = ox + ml, ox + pw - 15, oy + ph - mb, oy + mt

        def px(x):
            return x0 + (math.log10(x) - x_lo) / (x_hi - x_lo) * (x1 - x0)

        def py(y):
            return y0 - (math.log10(min(max(y, 0.02), 5.0)) - y_lo) / (y_hi - y_lo) * (y0 - y1)

        out.append(f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="none" '
                   f'stroke="#444"/><text x="{(x0 + x1) / 2}" y="{oy + 18}" text-anchor="middle" '
                   f'font-size="13">{title}</text>')
        for e in range(math.ceil(x_lo), math.floor(x_hi) + 1):
            out.append(f'<line x1="{px(10 ** e)}" y1="{y0}" x2="{px(10 ** e)}" y2="{y1}" '
                       f'stroke="#ddd"/><text x="{px(10 ** e)}" y="{y0 + 14}" '
                       f'text-anchor="middle">{10 ** e:g}</text>')
        for t in (0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5):
            out.append(f'<line x1="{x0}" y1="{py(t)}" x2="{x1}" y2="{py(t)}" stroke="#ddd"/>'
                       f'<text x="{x0 - 4}" y="{py(t) + 4}" text-anchor="end">{t:g}</text>')
        out.append(f'<text x="{(x0 + x1) / 2}" y="{y0 + 32}" text-anchor="middle">variance '
                   f'(K²), 64-point sample</text><text transform="translate({ox + 14},'
                   f'{(y0 + y1) / 2}) rotate(-90)" text-anchor="middle">roughness d(x,4) (K)'
                   f'</text>')
        for state in STATES:
            for w in by_state.get(state, []):
                v = value(form, w)
                if v is None or w["variance_k2"] <= 0:
                    continue
                out.append(f'<circle cx="{px(w["variance_k2"]):.1f}" cy="{py(v):.1f}" r="2.6" '
                           f'fill="{COLOURS[state]}" fill-opacity="0.7"/>')
            col = [v for v in (value(form, w) for w in by_state.get(state, [])) if v is not None]
            if col:  # the state's median as a cross
                mx = quantile([w["variance_k2"] for w in by_state[state]], 0.5)
                my = quantile(col, 0.5)
                out.append(f'<path d="M{px(mx) - 7:.1f},{py(my):.1f}h14M{px(mx):.1f},'
                           f'{py(my) - 7:.1f}v14" stroke="{COLOURS[state]}" stroke-width="3"/>')
    for i, state in enumerate(STATES):
        out.append(f'<circle cx="{80 + 150 * i}" cy="{height - 12}" r="5" '
                   f'fill="{COLOURS[state]}"/><text x="{90 + 150 * i}" y="{height - 8}">'
                   f'{state} (cross: median)</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    args = sys.argv[1:]
    svg_path = None
    if "--svg" in args:
        i = args.index("--svg")
        if i + 1 >= len(args):
            sys.exit("window_stats.py: --svg needs a file name")
        svg_path = args[i + 1]
        del args[i:i + 2]
    if len(args) != 1:
        sys.exit("usage: window_stats.py SUITE_OUT_DIR [--svg FILE]")
    n_rooms, by_state, unseen = load(args[0])
    print(f"{n_rooms} rooms; median (IQR) per state\n")
    table(by_state)
    decomposition(by_state)
    if unseen:
        print("\nWindows without enough sampled points (not counted): " +
              ", ".join(f"{k} {v}" for k, v in sorted(unseen.items())))
    if svg_path:
        svg(by_state, svg_path)


if __name__ == "__main__":
    main()
