#!/usr/bin/env python3
"""The APP's golden outputs, compared (docs/architecture.md, 'Golden outputs').

    golden_compare.py GOLDEN_DIR NEW_DIR [--rtol 1e-12]

Every file of GOLDEN_DIR (JSON, or gzip'd JSON lines) must be in NEW_DIR with the same
structure, the same strings and booleans, and every number within rtol of the golden one,
relative to the larger magnitude (a golden 0 must stay exactly 0). Keys that name the run
rather than its figures (code revisions) are skipped. Prints the worst relative difference
per file and the first paths that differ; exit 1 on any difference.
"""
import gzip
import json
import math
import os
import sys

# A run's identity hashes its config as given (paths included), so it is the machine's.
SKIPPED = {"git_revision", "code_revision", "run", "run_id"}


def load(path):
    if path.endswith(".jsonl.gz"):
        with gzip.open(path, "rt") as f:
            return [json.loads(line) for line in f if line.strip()]
    with open(path) as f:
        return json.load(f)


def walk(a, b, where, out):
    """Appends (path, message) for every difference; returns the worst relative difference."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None or isinstance(a, str):
        if a != b:
            out.append((where, f"{a!r} != {b!r}"))
        return 0.0
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if a == b:
            return 0.0
        if not (math.isfinite(a) and math.isfinite(b)):
            out.append((where, f"{a!r} != {b!r}"))
            return math.inf
        rel = abs(a - b) / max(abs(a), abs(b))
        return rel
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) - SKIPPED != set(b) - SKIPPED:
            out.append((where, f"keys differ: {sorted((set(a) ^ set(b)) - SKIPPED)}"))
            return 0.0
        return max([walk(a[k], b[k], f"{where}.{k}", out) for k in a if k not in SKIPPED], default=0.0)
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append((where, f"length {len(a)} != {len(b)}"))
            return 0.0
        return max([walk(x, y, f"{where}[{i}]", out) for i, (x, y) in enumerate(zip(a, b))], default=0.0)
    out.append((where, f"type {type(a).__name__} != {type(b).__name__}"))
    return 0.0


def main(argv):
    rtol = 1e-12
    if "--rtol" in argv:
        i = argv.index("--rtol")
        rtol = float(argv[i + 1])
        del argv[i:i + 2]
    golden, new = argv[1], argv[2]
    names = sorted(n for n in os.listdir(golden) if n.endswith((".json", ".jsonl.gz")))
    if not names:
        print(f"{golden}: no golden files", file=sys.stderr)
        return 1
    failed = False
    for name in names:
        path = os.path.join(new, name)
        if not os.path.exists(path):
            print(f"{name}: missing from {new}")
            failed = True
            continue
        diffs = []
        worst = walk(load(os.path.join(golden, name)), load(path), name, diffs)
        if worst > rtol:
            diffs.append((name, f"worst relative difference {worst:.3g} > {rtol:g}"))
        status = "ok" if not diffs else "DIFFERS"
        print(f"{status} {name}: worst relative difference {worst:.3g}")
        for where, msg in diffs[:10]:
            print(f"    {where}: {msg}")
        failed |= bool(diffs)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
