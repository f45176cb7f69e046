#!/usr/bin/env python3
"""Writes scenarios/rooms/faults/<base>__<fault>.yaml (a base room with one
sensor fault in its `faults` section) and scenarios/suites/faults.yaml (every
fault room and its base room, the clean twin). Run from the repository root;
the files it writes are committed.

  python3 tools/faults/make_fault_rooms.py
"""
import pathlib
import re

BASES = ["smoke_two_windows", "closed_single", "open_single", "damaged_low"]
# fault name -> the `faults` section (YAML lines under `faults:`)
FAULTS = {
    "dead_frame": ["  dead_frames: [{station: 0, image: 1}]"],
    "dead_frames_two": ["  dead_frames: [{station: 0, image: 3}, {station: 0, image: 7}]"],
    "constant_frame": ["  constant_frames: [{station: 0, image: 5}]"],
    "saturated_frame": ["  saturated_frames: [{station: 0, image: 2}]"],
    "outlier_burst": ["  outlier_burst: {fraction: 0.02, scale: 100}"],
    "head_angle_shift_small": ["  head_angle_time_shift_s: 0.1"],
    "head_angle_shift_large": ["  head_angle_time_shift_s: 1.0"],
    "units_mm": ["  units: mm"],
    "units_cm": ["  units: cm"],
}

root = pathlib.Path(__file__).resolve().parents[2]
rooms = root / "scenarios" / "rooms"
out = rooms / "faults"
out.mkdir(exist_ok=True)
suite = [
    "# Sensor-fault suite: every fault of FAULTS in tools/faults/make_fault_rooms.py",
    "# (which writes this file and rooms/faults/) on each base room, and the base",
    "# rooms themselves, the clean twins. tools/faults/faults_check.py scores each",
    "# fault room against its twin: recovered, refused or changed.",
    "schema: thermo-suite/1",
    "name: faults",
    "role: other",
    "rooms:",
]
for base in BASES:
    text = (rooms / f"{base}.yaml").read_text()
    suite.append(f"  - ../rooms/{base}.yaml")
    for fault, lines in FAULTS.items():
        name = f"{base}__{fault}"
        body = re.sub(r"^name: .*$", f"name: {name}", text, count=1, flags=re.M)
        header = (f"# {base}.yaml with the sensor fault '{fault}' "
                  f"(tools/faults/make_fault_rooms.py writes this file).\n")
        (out / f"{name}.yaml").write_text(header + body.rstrip("\n") + "\nfaults:\n" +
                                          "\n".join(lines) + "\n")
        suite.append(f"  - ../rooms/faults/{name}.yaml")
(root / "scenarios" / "suites" / "faults.yaml").write_text("\n".join(suite) + "\n")
