#!/usr/bin/env python3
"""The envelope table: for each `thermo sweep` output folder, where the
headline metrics cross the sweep's level (0.9) for each variant, with the
interval `thermo sweep` derived from the pointwise 95 % bounds, and each
metric's value per cell with its interval.

    tools/analysis/envelope_table.py SWEEP_DIR... [--times FILE]

Each SWEEP_DIR holds sweep.json (thermo-sweep-result/1). The headline metrics
are walls success rate, windows F1 and label accuracy, plus the metric a
sweep's parameter acts on (recall of damaged windows for leak severity, of
open and tilted windows for opening). --times names a file of lines
"<sweep> <seconds>" (the wall time of each sweep's run) for the table of
run times. Python 3 standard library only; prints markdown.
"""
import argparse
import json
import os
import sys

HEADLINE = ["walls_success_rate", "windows_f1", "label_accuracy"]
EXTRA = {
    "leak_severity": ["recall_damaged", "label_accuracy_damaged"],
    "opening": ["recall_open", "recall_tilted"],
}


def number(v):
    return "%.4g" % v


def load(folder):
    path = os.path.join(folder, "sweep.json")
    try:
        with open(path, encoding="utf-8") as f:
            sweep = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit("envelope_table.py: %s: %s" % (path, e))
    if sweep.get("schema") != "thermo-sweep-result/1":
        sys.exit("envelope_table.py: %s: not a sweep result" % path)
    return sweep


def crossing_table(sweep, metrics):
    variants = sweep["variants"]
    by_key = {(c["metric"], c["variant"]): c for c in sweep["crossings"]}
    head = "| metric | " + " | ".join("%s: crosses %s at | interval" %
                                      (v, number(sweep["crossing_level"])) for v in variants)
    lines = [head + " |", "|---|" + "---|---|" * len(variants)]
    for m in metrics:
        cells = []
        for v in variants:
            c = by_key.get((m, v))
            if c is None:
                cells += ["—", "—"]
            else:
                cells += [c["crossing"], c.get("interval_text", "—")]
        lines.append("| %s | %s |" % (m, " | ".join(cells)))
    return lines


def value_table(sweep, metrics):
    rows = {}
    for r in sweep["rows"]:
        rows[(r["cell"], r["variant"], r["metric"])] = r
    cells = sweep["cells"]
    lines = ["| variant | metric | " + " | ".join(number(c["values"][0]) for c in cells) +
             " |", "|---|---|" + "---|" * len(cells)]
    for v in sweep["variants"]:
        for m in metrics:
            out = []
            for c in cells:
                r = rows.get((c["name"], v, m))
                out.append("—" if r is None else "%.2f [%.2f, %.2f]" % (r["value"], r["lo"], r["hi"]))
            lines.append("| %s | %s | %s |" % (v, m, " | ".join(out)))
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dirs", nargs="+")
    parser.add_argument("--times")
    args = parser.parse_args()
    times = {}
    if args.times:
        with open(args.times, encoding="utf-8") as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2:
                    times[parts[0]] = float(parts[1])
    out = []
    summary = ["| sweep | parameter | cells × rooms | variants | run time (s) |", "|---|---|---|---|---|"]
    for d in args.dirs:
        sweep = load(d)
        name = sweep["sweep"]
        param = sweep["parameters"][0]
        values = param["values"]
        unit = (" " + param["unit"]) if param.get("unit") else ""
        metrics = HEADLINE + EXTRA.get(name, [])
        summary.append("| %s | %s %s–%s%s | %d × %d | %s | %s |" % (
            name, param["key"], number(values[0]), number(values[-1]),
            unit if unit != " 0..1" else "", len(sweep["cells"]),
            sweep["rooms_per_cell"], ", ".join(sweep["variants"]),
            "%.0f" % times[name] if name in times else "—"))
        out.append("")
        out.append("## %s: %s%s (%s)" % (name, param["key"], " [%s]" % param["unit"]
                                         if param.get("unit") else "", sweep.get("file", "")))
        out.append("")
        out += crossing_table(sweep, metrics)
        out.append("")
        out += value_table(sweep, metrics)
    print("\n".join(summary + out))


if __name__ == "__main__":
    main()
