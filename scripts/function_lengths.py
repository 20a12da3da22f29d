#!/usr/bin/env python3
"""Lists C++ functions longer than a limit (default 60 lines) under the given folders.

A function is a brace block opened at the end of a line that looks like a definition
(a closing parenthesis, optionally followed by const/noexcept/override or an
initialiser list) at namespace or class level; lambdas and control blocks inside a
function count toward it. Usage: scripts/function_lengths.py [--limit N] DIR...
Exit status 1 when any function exceeds the limit.
"""
import argparse
import pathlib
import re
import sys

HEAD = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>, ]+)?\s*(:.*)?\{\s*(//.*)?$")
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|else|do)\b|\[.*\]\s*\(.*\)\s*(mutable)?\s*(->.*)?\{\s*$|=\s*\[")


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//")[0]


def functions(path):
    lines = path.read_text(errors="replace").splitlines()
    depth, start, name, out = 0, None, "", []
    for i, raw in enumerate(lines):
        line = strip(raw)
        if start is None and HEAD.search(line) and not CONTROL.search(line):
            start, name, open_depth = i, raw.strip(), depth
        depth += line.count("{") - line.count("}")
        if start is not None and depth <= open_depth:
            out.append((i - start + 1, start + 1, name))
            start = None
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=60)
    ap.add_argument("dirs", nargs="+")
    a = ap.parse_args()
    bad = 0
    for d in a.dirs:
        for p in sorted(pathlib.Path(d).rglob("*")):
            if p.suffix not in (".cpp", ".hpp"):
                continue
            for n, line, name in functions(p):
                if n > a.limit:
                    print(f"{p}:{line}: {n} lines: {name[:90]}")
                    bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
