#!/usr/bin/env python3
"""Fails when core/ holds a numeric literal equal to a simulator model constant
or a scenario-generator default (a copy of the data's model) that the
allow-list does not explain.

Constants are extracted from the sources named in CONSTANT_SOURCES: every
numeric literal in the body of a named struct (its default member
initialisers), on a `constexpr` line, or anywhere in a file's code, and the
middle of every `{lo, hi}` range among them (the generator's "typical"
value, e.g. 1.2 m of window_width {0.6, 1.8}). Comments
and string literals are ignored on both sides. Values compare numerically
(0.35 == .35 == 35e-2, float suffixes dropped).

Trivial values are never compared (see Trivial): 0, the 1-2-5 series
k * 10^n (0.01, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 100, ...), 3 and 4, and
the angles 90, 180, 360. Core's integer literals (no '.' and no exponent)
are counts, indices and bit widths and are not compared either.

Allow-list: one entry a line, `file[:name] | value | reason`, file relative
to the repository root; with `:name` the entry covers only literals on a
line that holds that identifier (e.g. the option's name), without it every
literal of that value in the file. '#' starts a comment. An entry that
matches no hit fails the check too (the list stays short and true).

Usage: check_copied_constants.py <repo root> <allow-list> [core dir ...]
The optional core dirs replace core/src, core/include and core/fit (the fixture test).
"""
import math
import os
import re
import sys

# (file, kind, name): kind 'struct' takes the body of `struct name`,
# 'constexpr' the constexpr lines, 'code' every literal of the file.
CONSTANT_SOURCES = [
    ("sim/include/thermo/sim/thermal_field.h", "struct", "ThermalFieldParams"),
    ("sim/src/mesh_builder.h", "struct", "MeshParams"),
    ("sim/src/mesh_builder.cpp", "constexpr", None),
    ("sim/include/thermo/sim/scanner.h", "struct", "ScanOptions"),
    ("sim/include/thermo/sim/room_spec.h", "struct", "ScannerSpec"),
    ("sim/include/thermo/sim/room_spec.h", "struct", "CameraSpec"),
    ("sim/include/thermo/sim/room_spec.h", "struct", "RoomSpec"),
    ("sim/include/thermo/sim/room_spec.h", "struct", "ObjectSpec"),
    ("sim/include/thermo/sim/thermal_camera.h", "struct", "CameraModel"),
    ("scenarios/include/thermo/scenarios/generator.h", "struct", "GeneratorRanges"),
    ("scenarios/src/generator.cpp", "code", None),
]

RANGE = re.compile(r"\{\s*(-?[\d.]+(?:[eE][+-]?\d+)?)\s*,\s*(-?[\d.]+(?:[eE][+-]?\d+)?)\s*\}")
NUMBER = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)[fFlL]?(?![\w.])")


def strip_comments_and_strings(text):
    """The code with comments and string/char literals blanked (lines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" ")
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def literals(code):
    """(line number, token, value, is_integer) of each numeric literal."""
    found = []
    for lineno, line in enumerate(code.split("\n"), 1):
        for m in NUMBER.finditer(line):
            token = m.group(1)
            # Skip hex literals' digits and digit separators' neighbours.
            if m.start() > 0 and line[m.start() - 1] in "xX'":
                continue
            is_int = not any(ch in token for ch in ".eE")
            found.append((lineno, token, float(token), is_int, line))
    return found


def struct_body(code, name):
    m = re.search(r"\bstruct\s+" + re.escape(name) + r"\s*\{", code)
    if not m:
        return None
    depth, i = 1, m.end()
    while i < len(code) and depth:
        depth += {"{": 1, "}": -1}.get(code[i], 0)
        i += 1
    return code[m.end():i]


def constants(root):
    """value -> list of 'file: name' descriptions of where it comes from."""
    table = {}
    for path, kind, name in CONSTANT_SOURCES:
        with open(os.path.join(root, path), encoding="utf-8") as f:
            code = strip_comments_and_strings(f.read())
        if kind == "struct":
            body = struct_body(code, name)
            if body is None:
                sys.exit(f"check_copied_constants: struct {name} not found in {path}")
            text = body
        elif kind == "constexpr":
            text = "\n".join(l for l in code.split("\n") if "constexpr" in l)
        else:
            text = code
        where = f"{path}" + (f" ({name})" if name else "")
        values = [value for _, _, value, _, _ in literals(text)]
        # A range {lo, hi} also gives its middle (a "typical" value).
        for lo, hi in RANGE.findall(text):
            values.append(0.5 * (float(lo) + float(hi)))
        for value in values:
            if not Trivial(value):
                table.setdefault(Key(value), set()).add(where)
    return table


def Key(value):
    return float(f"{value:.12g}")


def Trivial(value):
    v = abs(value)
    if v == 0.0 or v in (0.25, 0.75, 3.0, 4.0, 90.0, 180.0, 360.0):
        return True
    if any(abs(v - m * math.pi) < 1e-9 for m in (0.25, 0.5, 1.0, 2.0)):
        return True
    exponent = math.floor(math.log10(v))
    mantissa = v / 10.0 ** exponent
    return any(abs(mantissa - k) < 1e-9 for k in (1.0, 2.0, 5.0, 10.0))


def read_allow_list(path):
    entries = []
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = [p.strip() for p in line.split("|")]
            if len(parts) != 3 or not parts[2]:
                sys.exit(f"{path}:{lineno}: expected 'file | value | reason'")
            try:
                value = float(parts[1].rstrip("fFlL"))
            except ValueError:
                sys.exit(f"{path}:{lineno}: value '{parts[1]}' is not a number")
            file, _, name = parts[0].partition(":")
            entries.append((file, name, Key(value), lineno))
    return entries


def core_files(root, dirs):
    for d in dirs:
        for base, _, names in os.walk(d):
            for name in sorted(names):
                if name.endswith((".h", ".cpp", ".inc")):
                    yield os.path.join(base, name)


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    root, allow_path = argv[1], argv[2]
    dirs = argv[3:] or [
        os.path.join(root, "core", "src"),
        os.path.join(root, "core", "include"),
        os.path.join(root, "core", "fit"),
    ]
    table = constants(root)
    allow = read_allow_list(allow_path)
    used = set()
    failures = []
    for path in core_files(root, dirs):
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8") as f:
            code = strip_comments_and_strings(f.read())
        for lineno, token, value, is_int, line in literals(code):
            if is_int or Trivial(value) or Key(value) not in table:
                continue
            match = [e for e in allow if e[0] == rel and e[2] == Key(value) and
                     (not e[1] or re.search(r"\b" + re.escape(e[1]) + r"\b", line))]
            if match:
                used.update(e[3] for e in match)
                continue
            sources = "; ".join(sorted(table[Key(value)]))
            failures.append(f"{rel}:{lineno}: literal {token} equals a constant of {sources}")
    for file, name, value, lineno in allow:
        if lineno not in used:
            where = f"{file}:{name}" if name else file
            failures.append(f"{allow_path}:{lineno}: entry ({where}, {value:g}) matches no literal")
    for line in failures:
        print(line)
    print(f"check_copied_constants: {len(table)} model/generator values, "
          f"{len(failures)} problem(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
