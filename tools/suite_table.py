#!/usr/bin/env python3
"""Cross-suite table: one markdown row per (suite, variant) from the
summary.json files of `thermo suite` output folders.

    tools/suite_table.py OUT/test/robust OUT/shifted_wide/robust ... [--out FILE]

Each argument is a suite output folder (DIR/summary.json) or a summary.json
itself. Columns: suite, role, variant, rooms, walls success, windows precision
/ recall / F1, label accuracy, log loss, ECE; every rate with its 95 % Wilson
interval (from the summary's *_ci95 keys; recomputed from the counts for
summaries written before those keys existed). Rows keep the order of the
arguments. Python 3 standard library only.
"""
import argparse
import json
import math
import os
import sys

Z95 = 1.959963984540054


def wilson(successes, n):
    """95 % Wilson score interval of successes / n; [0, 1] when n is 0."""
    if not n or n <= 0:
        return (0.0, 1.0)
    p = min(max(successes / n, 0.0), 1.0)
    z2n = Z95 * Z95 / n
    centre = (p + 0.5 * z2n) / (1.0 + z2n)
    half = Z95 * math.sqrt(p * (1.0 - p) / n + 0.25 * z2n / n) / (1.0 + z2n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def load(path):
    file = os.path.join(path, "summary.json") if os.path.isdir(path) else path
    try:
        with open(file, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        sys.exit(f"suite_table.py: {file}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        sys.exit(f"suite_table.py: {file}: not valid JSON: {e}")


def number(group, key):
    value = group.get(key) if isinstance(group, dict) else None
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def rate(group, key, successes, n):
    """'0.953 [0.921, 0.973]' for group[key] with its interval, '–' when absent."""
    value = number(group, key)
    if value is None:
        return "–"
    ci = group.get(key + "_ci95")
    if not (isinstance(ci, list) and len(ci) == 2 and all(isinstance(c, (int, float)) for c in ci)):
        ci = wilson(successes, n) if n is not None and successes is not None else None
    text = f"{value:.3f}"
    return text + (f" [{ci[0]:.3f}, {ci[1]:.3f}]" if ci else "")


def plain(group, key):
    value = number(group, key)
    return "–" if value is None else f"{value:.3f}"


def row(summary):
    walls = summary.get("walls", {})
    windows = summary.get("windows", {})
    labels = summary.get("labels", {})
    rooms = summary.get("rooms")
    matched = number(windows, "matched")
    detected = number(windows, "detected")
    true = number(windows, "true")
    label_matched = number(labels, "matched")
    success = number(walls, "success_rate")
    accuracy = number(labels, "accuracy")
    return [
        str(summary.get("suite", "?")),
        str(summary.get("role", "unknown")),
        str(summary.get("variant", "?")),
        str(rooms if rooms is not None else "–"),
        rate(walls, "success_rate", None if success is None or rooms is None else round(success * rooms), rooms),
        rate(windows, "precision", matched, detected),
        rate(windows, "recall", matched, true),
        plain(windows, "f1"),
        rate(labels, "accuracy",
             None if accuracy is None or label_matched is None else round(accuracy * label_matched),
             label_matched),
        plain(labels, "log_loss"),
        plain(labels, "ece"),
    ]


HEADER = ["suite", "role", "variant", "rooms", "walls success [95 % CI]",
          "windows precision [95 % CI]", "windows recall [95 % CI]", "windows F1",
          "label accuracy [95 % CI]", "log loss", "ECE"]


def table(summaries):
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    for summary in summaries:
        lines.append("| " + " | ".join(row(summary)) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="+", help="suite output folders or summary.json files")
    parser.add_argument("--out", help="markdown file to write (default: standard output)")
    args = parser.parse_args(argv)
    text = table([load(d) for d in args.dirs])
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
