#!/usr/bin/env bash
# Peers measured in the same run (not part of the tests):
#   1. the case-2 objective in Python with scipy's solve_ivp (RK45, the same pair and
#      tolerance) against swingup's, time per evaluation and the ratio;
#   2. pagmo2's de, sade and de1220 against swingup's paper and hybrid modes on the
#      case-2 objective, same evaluation budget and seeds.
# Installs python3-scipy and libpagmo-dev if missing. Writes results/peers/.
#   scripts/bench-peers.sh [--seeds N] [--budget EVALS] [--config FILE]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seeds=3 budget=22550 config=$root/configs/case2.toml
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    *) echo "bench-peers.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
"$root/scripts/setup.sh" --with-peers
"$root/scripts/build.sh"
build=${SWINGUP_BUILD_DIR:-$root/build}
out=$root/results/peers
mkdir -p "$out"
"$build/app/swingup" evaluate --config "$config" --out "$out/params.json" --quiet
"$build/bench/swingup_bench" --benchmark_filter='BM_Objective_Case2/0/0$' --benchmark_repetitions=5 \
  --benchmark_out="$out/objective-swingup.json" --benchmark_out_format=json >/dev/null
/usr/bin/python3 "$root/bench/peers/objective_scipy.py" "$out/params.json" > "$out/objective-scipy.json"
"$build/bench/swingup_pagmo_peers" "$config" --seeds "$seeds" --budget "$budget" > "$out/optimisers.jsonl"
/usr/bin/python3 - "$out" <<'PY'
import json, statistics, sys
d = sys.argv[1]
sw = json.load(open(f"{d}/objective-swingup.json"))
times = [b["real_time"] for b in sw["benchmarks"] if b.get("run_type") == "iteration"]  # microseconds
sw_s = statistics.median(times) * 1e-6
py = json.load(open(f"{d}/objective-scipy.json"))
ev = json.load(open(f"{d}/params.json"))
lines = ["## Objective evaluation (case 2, rtol = atol = 1e-8, Dormand-Prince 5(4))", "",
         "| implementation | f | seconds per evaluation | ratio to swingup |", "|---|---|---|---|",
         f"| swingup (FixedErk dopri5) | {ev['f']:.9f} | {sw_s:.3g} | 1 |",
         f"| scipy solve_ivp RK45 | {py['f']:.9f} | {py['seconds_per_evaluation']:.3g} | {py['seconds_per_evaluation'] / sw_s:.1f} |",
         "", "## Optimisers on the case-2 objective (same budget and seeds)", "",
         "| algorithm | runs | best f at budget (median) | best f (best run) | runs reaching f < 1 | median evaluations to f < 1 | runs reaching f < 0.001 | median evaluations used |",
         "|---|---|---|---|---|---|---|---|"]
runs = {}
for l in open(f"{d}/optimisers.jsonl"):
    r = json.loads(l); runs.setdefault(r["algorithm"], []).append(r)
for a, rs in runs.items():
    f = [r["best_f"] for r in rs]
    to1 = [r["evaluations_to_f_below_1"] for r in rs if r["evaluations_to_f_below_1"] is not None]
    lines.append(f"| {a} | {len(rs)} | {statistics.median(f):.4g} | {min(f):.4g} | {len(to1)} | "
                 f"{statistics.median(to1) if to1 else '-'} | {sum(r['evaluations_to_f_below_0.001'] is not None for r in rs)} | "
                 f"{statistics.median(r['evaluations'] for r in rs):.0f} |")
open(f"{d}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
