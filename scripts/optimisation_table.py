#!/usr/bin/env python3
"""Summarises swingup optimize outputs (one JSON per run) into a Markdown table:
per case and mode, the success rate (verified f < target with t_s in its interval),
best / median / worst verified f, median evaluations and seconds."""
import glob
import json
import os
import re
import statistics
import sys

runs = {}
for path in sorted(glob.glob(os.path.join(sys.argv[1], "case*-*-seed*.json"))):
    m = re.match(r"case(\d+)-(\w+)-seed(\d+)\.json", os.path.basename(path))
    if not m:
        continue
    with open(path) as fh:
        runs.setdefault((int(m.group(1)), m.group(2)), []).append(json.load(fh))

print("| case | mode | runs | success (f < 0.001, t_s in interval) | best f | median f | worst f | median evaluations | median seconds | threads |")
print("|---|---|---|---|---|---|---|---|---|---|")
for (case, mode), rs in sorted(runs.items()):
    f = sorted(r["f_verified"] for r in rs)
    ok = sum(1 for r in rs if r["success"])
    print(f"| {case} | {mode} | {len(rs)} | {ok}/{len(rs)} | {f[0]:.4g} | {statistics.median(f):.4g} | {f[-1]:.4g} "
          f"| {statistics.median(r['evaluations'] for r in rs):.0f} | {statistics.median(r['seconds'] for r in rs):.1f} "
          f"| {rs[0]['threads']} |")
print()
print("Best vector per case (verified f, then the params object):")
print()
for case in sorted({c for c, _ in runs}):
    best = min((r for (c, _), rs in runs.items() if c == case for r in rs), key=lambda r: r["f_verified"])
    p = ", ".join(f'"{k}": ' + (f"{v:.6g}" if not isinstance(v, list) else "[" + ", ".join(f"{x:.4g}" for x in v) + "]")
                  for k, v in best["params"].items())
    label = best["mode"] + (" + terminal correction" if best["params"].get("correction") else "")
    print(f"- case {case} ({label}, seed {best['seed']}): f = {best['f_verified']:.6g}, "
          f"state at t_s = [{', '.join(f'{x:.4f}' for x in best['state_at_ts'])}]; params {{{p}}}")
