#!/usr/bin/env python3
"""Function body lengths of the C++ library code, longest first.

    tools/function_lengths.py [--min N] [--root DIR] [PATH ...]

PATHs are files or folders below the repository root (default: the library
folders base/ core/ hw/ sim/ scenarios/; tests/ and bench/ are not library
code). Prints one row per function whose body spans at least N lines
(default 100): lines, file:first line of the body, the function's name.

The length of a body is the line of its closing brace minus the line of its
opening brace, the count clang-tidy's readability-function-size check
compares with its LineThreshold.

Method: a brace-matching heuristic, not a C++ parser. Comments, string and
character literals (raw strings too) and preprocessor lines are blanked
first; then every `{` at namespace or class scope opens either a scope
(namespace, class, struct, union, enum, extern "C") or, when the text before
it ends in a parameter list (with optional qualifiers, a trailing return type
or a constructor's initializer list), a function body, matched to its `}`.
Braces of initializers (`= {`, `T x{...}`) are skipped. Lambdas and local
classes count as part of the function that holds them. On
sim/src/scanner.cpp and scenarios/src/fit_command.cpp its counts equal
clang-tidy-14's (`--checks=-*,readability-function-size`, LineThreshold
100), which needs a configured build and parses every file. Python 3
standard library only.
"""
import argparse
import os
import re
import sys

LIBRARY_DIRS = ["base", "core", "hw", "sim", "scenarios"]
SOURCE_SUFFIXES = (".cpp", ".cc", ".h", ".hpp")
SCOPE_RE = re.compile(
    r'(^|[\s;{}])(namespace|class|struct|union|enum|extern\s+"C")\b[^()]*$', re.S)
CONTROL_RE = re.compile(r"\b(if|for|while|switch|catch|do|else|try)\s*$")
QUALIFIERS_RE = re.compile(
    r"\)\s*((const|noexcept|override|final|volatile|&|&&|mutable)\s*|->\s*[\w:<>,\s*&]+)*$")


def blank_non_code(text):
    """text with comments, literals and preprocessor lines replaced by
    spaces; newlines are kept so that line numbers stay valid."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # A preprocessor line, with its continuations.
            j = i
            while j < n and not (text[j] == "\n" and text[j - 1] != "\\"):
                j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == "\n":
            line_start = True
            out.append(c)
            i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('"', i + 1) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i + m.end())
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")  # a digit separator: 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def strip_parens(header):
    """header with every balanced (...) replaced by ()."""
    prev = None
    while prev != header:
        prev = header
        header = re.sub(r"\((?:[^()]|\(\))*\)", "()", header)
    return header


def is_function_header(header):
    """True when the text before a `{` ends a function declarator."""
    h = strip_parens(" ".join(header.split()))
    if not h or CONTROL_RE.search(h):
        return False
    # A constructor's initializer list: `X(...) : a(b), c{d}` (the members'
    # braces are initializers inside the list, so only `(` forms count here).
    m = re.search(r"\)\s*(noexcept\s*)?:(?!:)\s*[\w:<>]+\s*\(\)(\s*,\s*[\w:<>]+\s*\(\))*$", h)
    if m:
        h = h[: m.start() + 1]
    if not QUALIFIERS_RE.search(h):
        return False
    before = h[: h.rfind("()")] if "()" in h else h
    # `T x = f()` or `T x(...)` with `=`: an initializer, unless operator=.
    if re.search(r"(?<![=!<>])=(?!=)", before) and "operator" not in before:
        return False
    return re.search(r"[\w>~\]=*&|+\-!<%^/,\[\]()]\s*\(\)", h) is not None


def function_name(header):
    h = strip_parens(" ".join(header.split()))
    h = re.sub(r"__attribute__\s*\(\)", " ", h)
    names = re.findall(r"(operator\s*\(\)|[~\w:]*operator\s*[^\s(\w]+|[~\w:]+)\s*\(\)", h)
    return names[0] if names else "?"


def functions(path):
    """(body lines, first line, name) of every function body in the file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        code = blank_non_code(f.read())
    result = []
    stack = []  # "scope" or "skip" for each open brace outside function bodies
    header_start = 0
    i, n = 0, len(code)
    while i < n:
        c = code[i]
        if c == ";":
            header_start = i + 1
        elif c == "}":
            if stack:
                stack.pop()
            header_start = i + 1
        elif c == "{":
            header = code[header_start:i]
            if stack and stack[-1] == "skip":
                stack.append("skip")
            elif SCOPE_RE.search(" " + " ".join(header.split())) and "(" not in header.split(
                    "=")[0][-1:]:
                stack.append("scope")
            elif is_function_header(header):
                depth, j = 0, i
                while j < n:
                    if code[j] == "{":
                        depth += 1
                    elif code[j] == "}":
                        depth -= 1
                        if depth == 0:
                            break
                    j += 1
                first = code.count("\n", 0, i) + 1
                last = code.count("\n", 0, j) + 1
                result.append((last - first, first, function_name(header)))
                i = j
            else:
                stack.append("skip")  # an initializer's braces
            header_start = i + 1
        i += 1
    return result


def source_files(root, paths):
    for p in paths:
        full = os.path.join(root, p)
        if os.path.isfile(full):
            yield p
            continue
        for d, dirs, files in os.walk(full):
            dirs.sort()
            for f in sorted(files):
                if f.endswith(SOURCE_SUFFIXES):
                    yield os.path.relpath(os.path.join(d, f), root)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="*", help="files or folders (default: the library)")
    parser.add_argument("--min", type=int, default=100, help="shortest body listed (lines)")
    parser.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."),
                        help="repository root")
    args = parser.parse_args()
    rows = []
    for rel in source_files(args.root, args.paths or LIBRARY_DIRS):
        for lines, first, name in functions(os.path.join(args.root, rel)):
            if lines >= args.min:
                rows.append((lines, f"{rel}:{first}", name))
    rows.sort(key=lambda r: (-r[0], r[1]))
    for lines, where, name in rows:
        print(f"{lines:5d}  {where}  {name}")
    print(f"{len(rows)} functions of {args.min} lines or more", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
