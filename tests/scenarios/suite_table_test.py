#!/usr/bin/env python3
"""Test of tools/suite_table.py (ctest suite_table_test): one row per summary
in argument order, the role of each suite, rates with their 95 % Wilson
intervals taken from the summary or, for summaries without *_ci95 keys,
recomputed from the counts (Newcombe 1998: 81/263 -> [0.2553, 0.3662])."""
import io
import json
import os
import sys
import tempfile
from contextlib import redirect_stdout

sys.path.insert(0, os.path.join(sys.argv[1], "tools"))
import suite_table  # noqa: E402


def check(condition, message):
    if not condition:
        print("FAIL:", message)
        sys.exit(1)


lo, hi = suite_table.wilson(81, 263)
check(abs(lo - 0.2553) < 5e-5 and abs(hi - 0.3662) < 5e-5, f"wilson(81, 263) = {lo}, {hi}")
check(suite_table.wilson(0, 0) == (0.0, 1.0), "wilson over nothing is [0, 1]")

with tempfile.TemporaryDirectory() as tmp:
    new = {"suite": "test", "role": "test", "variant": "robust", "rooms": 80,
           "walls": {"success_rate": 0.95, "success_rate_ci95": [0.9, 0.98]},
           "windows": {"precision": 0.9, "precision_ci95": [0.85, 0.93], "recall": 0.8,
                       "recall_ci95": [0.75, 0.84], "f1": 0.847, "matched": 200,
                       "detected": 222, "true": 250},
           "labels": {"accuracy": 0.9, "accuracy_ci95": [0.86, 0.93], "log_loss": 0.3,
                      "ece": 0.042, "matched": 200}}
    old = {"suite": "regression", "variant": "paper", "rooms": 263,
           "walls": {"success_rate": 81 / 263},
           "windows": {"precision": 1.0, "recall": 0.5, "f1": 0.667, "matched": 1,
                       "detected": 1, "true": 2},
           "labels": {"accuracy": 1.0, "log_loss": 0.1, "matched": 1}}
    os.makedirs(os.path.join(tmp, "a"))
    with open(os.path.join(tmp, "a", "summary.json"), "w") as f:
        json.dump(new, f)
    with open(os.path.join(tmp, "old.json"), "w") as f:
        json.dump(old, f)
    out = io.StringIO()
    with redirect_stdout(out):
        suite_table.main([os.path.join(tmp, "a"), os.path.join(tmp, "old.json")])
    lines = out.getvalue().splitlines()
    check(len(lines) == 4, f"header, rule and two rows: {lines}")
    check(lines[2].startswith("| test | test | robust | 80 | 0.950 [0.900, 0.980] | "
                              "0.900 [0.850, 0.930] | 0.800 [0.750, 0.840] | 0.847 | "
                              "0.900 [0.860, 0.930] | 0.300 | 0.042 |"), lines[2])
    check(lines[3].startswith("| regression | unknown | paper | 263 | 0.308 [0.255, 0.366] | "),
          lines[3])
    check("| – |" in lines[3], "no ECE in an old summary prints a dash: " + lines[3])
print("suite_table_test: ok")
