#!/usr/bin/env python3
"""Scores the faults suite: every room of SUITE is simulated, run and scored
with `thermo` (simulate, run, score; --threads THREADS), and every fault room
(rooms/faults/<base>__<fault>.yaml) is compared with its clean twin (<base>):

  recovered  same outcome per true window (predicted label, or missed) and
             the same number of false detections as the twin;
  refused    simulate or run exits non-zero with a message (printed);
  flagged    a different outcome, with quality warnings on stderr and in
             result.json (the user is told the input is faulty);
  silent     a different outcome without any warning: the failure to avoid.

Prints a markdown table per fault and writes it to --table. Exit 1 when a
room is silent (except for the faults of --known-silent), or when a clean
twin is refused or reports a quality warning (a check that fires on clean
input), else 0.

  python3 tools/faults/faults_check.py --thermo build/scenarios/thermo \\
      --out /tmp/faults [--suite scenarios/suites/faults.yaml] [--table results/faults.md]
"""
import argparse
import collections
import json
import pathlib
import subprocess
import sys
import time


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def rooms_of(suite):
    files = []
    in_rooms = False
    for line in suite.read_text().splitlines():
        if line.startswith("rooms:"):
            in_rooms = True
            continue
        if in_rooms and line.startswith("  - "):
            files.append((suite.parent / line[4:].strip()).resolve())
        elif in_rooms and line and not line.startswith(" "):
            in_rooms = False
    return files


def outcome(score):
    per_window = tuple(sorted(
        (o["id"], o["predicted"] if o["matched"] else "missed")
        for o in score["windows"]["outcomes"]))
    false_detections = score["windows"]["detected"] - score["windows"]["matched"]
    return per_window, false_detections


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thermo", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--suite", default=str(pathlib.Path(__file__).resolve().parents[2] /
                                           "scenarios" / "suites" / "faults.yaml"))
    ap.add_argument("--threads", default="2")
    ap.add_argument("--table", default="")
    ap.add_argument("--known-silent", default="",
                    help="comma-separated faults whose silent rooms are reported as a known gap "
                         "and do not fail the check")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    start = time.time()
    for room in rooms_of(pathlib.Path(args.suite)):
        name = room.stem
        data, rundir = out / "datasets" / name, out / "runs" / name
        rec = {"name": name, "warnings": [], "message": ""}
        code, _, err = run([args.thermo, "simulate", str(room), "--out", str(data), "--force",
                            "--threads", args.threads])
        if code == 0:
            code, _, err = run([args.thermo, "run", str(data), "--out", str(rundir), "--force",
                                "--threads", args.threads])
        rec["warnings"] = [l for l in err.splitlines() if l.startswith("thermo: warning:")]
        if code != 0:
            rec["refused"] = True
            rec["exit"] = code
            rec["message"] = next((l for l in err.splitlines() if "error" in l or "failed" in l),
                                  err.strip()[:300])
            result = rundir / "result.json"
            if result.exists():
                failure = json.loads(result.read_text()).get("failure", "")
                rec["message"] = rec["message"] or failure
                if failure:
                    rec["message"] = "pipeline failed at stage input: " + failure
        else:
            code, _, err = run([args.thermo, "score", str(data), str(rundir)])
            if code != 0:
                print(f"{name}: score failed: {err}", file=sys.stderr)
                return 2
            rec["refused"] = False
            rec["outcome"] = outcome(json.loads((rundir / "score.json").read_text()))
        results[name] = rec
        print(f"{name}: {'refused' if rec['refused'] else rec['outcome']} "
              f"({len(rec['warnings'])} warnings)", flush=True)
    table = collections.OrderedDict()
    bad = 0
    details = []
    for name, rec in results.items():
        if "__" not in name:
            if rec["refused"] or rec["warnings"]:
                details.append(f"- clean `{name}`: {'refused' if rec['refused'] else ''} "
                               f"{len(rec['warnings'])} warnings: {rec['warnings'][:2]}")
                bad += 1
            continue
        base, fault = name.split("__", 1)
        twin = results.get(base, {})
        row = table.setdefault(fault, collections.Counter())
        if rec["refused"]:
            verdict = "refused"
            details.append(f"- `{name}` refused (exit {rec['exit']}): {rec['message']}")
        elif rec["outcome"] == twin.get("outcome"):
            verdict = "recovered"
        elif rec["warnings"]:
            verdict = "flagged"
            details.append(f"- `{name}` flagged: {rec['outcome']} vs clean {twin.get('outcome')}; "
                           f"{rec['warnings'][0]}")
        else:
            verdict = "silent"
            known = fault in args.known_silent.split(",")
            details.append(f"- `{name}` SILENT{' (known gap)' if known else ''}: "
                           f"{rec['outcome']} vs clean {twin.get('outcome')}")
            bad += 0 if known else 1
        row[verdict] += 1
        if rec["warnings"] and verdict == "recovered":
            row["recovered_with_warning"] += 1
    lines = ["| fault | rooms | recovered | (of which warned) | refused | flagged (changed, warned) "
             "| silent |", "|---|---|---|---|---|---|---|"]
    for fault, c in table.items():
        n = c["recovered"] + c["refused"] + c["flagged"] + c["silent"]
        lines.append(f"| {fault} | {n} | {c['recovered']} | {c['recovered_with_warning']} | "
                     f"{c['refused']} | {c['flagged']} | {c['silent']} |")
    text = "\n".join(lines) + "\n\n" + "\n".join(details) + "\n"
    print(text)
    print(f"{len(results)} rooms in {time.time() - start:.0f} s")
    if args.table:
        pathlib.Path(args.table).write_text(text)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
