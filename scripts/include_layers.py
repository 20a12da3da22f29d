#!/usr/bin/env python3
"""Checks that includes follow the data flow (docs/architecture.md, 'Layers').

The folders stand in one order, lowest first (LAYERS below). A file may include files
of its own folder and of folders below it; an include of a folder above is against the
flow, and two folders that include each other are a cycle. Both are reported with file
and line, and either is exit 1.

    scripts/include_layers.py REPO            check the repository
    scripts/include_layers.py --self-test     plant a violation and a cycle in a
                                              scratch tree and check they are caught
"""
import os
import pathlib
import re
import sys
import tempfile

# Lowest first. The top-level headers of lib/swingup (enum_names.hpp) are the ground.
LAYERS = [
    "lib/swingup",
    "lib/swingup/numerics",
    "lib/swingup/files",
    "lib/swingup/model",
    "lib/swingup/trajectory",
    "lib/swingup/optimisation",
    "lib/swingup/sensing",
    "lib/swingup/control",
    "lib/swingup/simulation",
    "lib/swingup/io",
    "montecarlo",
    "reports",
    "app",
    "bench",
    "fuzz",
]
# Programs on top: each may include everything below, none another.
PROGRAMS = {"app", "bench", "fuzz"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCES = (".hpp", ".cpp", ".h")
GENERATED = {"swingup_revision.hpp"}


def folder_of(repo, path):
    rel = path.parent.relative_to(repo).as_posix()
    while rel and rel not in LAYERS:
        rel = rel.rsplit("/", 1)[0] if "/" in rel else ""
    return rel or None


def resolve(repo, src, name, by_name):
    if name.startswith("swingup/"):
        return repo / "lib" / name
    local = src.parent / name
    if local.exists():
        return local
    hits = by_name.get(name, [])
    return hits[0] if len(hits) == 1 else None


def scan(repo):
    repo = pathlib.Path(repo).resolve()
    files = [p for layer in LAYERS for p in (repo / layer).glob("*" if layer == "lib/swingup" else "**/*")
             if p.suffix in SOURCES and p.is_file()]
    by_name = {}
    for p in files:
        by_name.setdefault(p.name, []).append(p)
    edges, problems = {}, []
    for src in files:
        here = folder_of(repo, src)
        for lineno, line in enumerate(src.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m or m.group(1) in GENERATED:
                continue
            target = resolve(repo, src, m.group(1), by_name)
            if target is None or not target.exists():
                problems.append(f"{src.relative_to(repo)}:{lineno}: includes {m.group(1)}, which is no file of the layers")
                continue
            there = folder_of(repo, target)
            if there is None or there == here:
                continue
            edges.setdefault((here, there), []).append(f"{src.relative_to(repo)}:{lineno}")
            upward = LAYERS.index(there) > LAYERS.index(here)
            sideways = here in PROGRAMS and there in PROGRAMS
            if upward or sideways:
                problems.append(f"{src.relative_to(repo)}:{lineno}: {here} includes {m.group(1)} "
                                f"of {there}, which stands above it in the flow")
    for (a, b), where in sorted(edges.items()):
        if a < b and (b, a) in edges:
            problems.append(f"folders {a} and {b} include each other: {where[0]} and {edges[(b, a)][0]}")
    return problems, len(files), len(edges)


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for layer in LAYERS:
            (root / layer).mkdir(parents=True, exist_ok=True)
        (root / "lib/swingup/model/model.hpp").write_text('#include "swingup/numerics/rk4.hpp"\n')
        (root / "lib/swingup/numerics/rk4.hpp").write_text("// clean\n")
        clean, _, _ = scan(root)
        (root / "lib/swingup/numerics/rk4.hpp").write_text('#include "swingup/model/model.hpp"\n')
        planted, _, _ = scan(root)
    ok = not clean and any("above it" in p for p in planted) and any("each other" in p for p in planted)
    print("self-test:", "ok" if ok else f"FAILED (clean: {clean}, planted: {planted})")
    return 0 if ok else 1


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    problems, n_files, n_edges = scan(argv[1])
    for p in problems:
        print(p)
    print(f"{n_files} files, {n_edges} folder-to-folder include pairs, {len(problems)} against the flow or in a cycle")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
