#!/usr/bin/env bash
# The objective against its arithmetic limit, ARKODE and scipy, in one run
# (docs/performance.md, 'The objective'): on the paper's vector (32), case 2, rtol 1e-8,
#   - swingup's prediction (FixedErk, dopri5), the same right-hand sides alone, and the
#     same prediction on ARKODE (BM_Objective_Case2/0/1, BM_Objective_RhsOnly/1,
#     BM_Objective_Arkode/1; medians of the repetitions, wall time);
#   - scipy's solve_ivp DOP853 on the independent Python model (bench/peers), best of N;
#   - the paper's IDE run (Np 50, Gmax 500) on 2 threads (BM_Ide_Case2_Paper).
# Installs python3-scipy if missing. Writes results/objective/ (JSON and table.md).
#   scripts/bench-objective.sh [--repetitions N]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
reps=5
while [ $# -gt 0 ]; do
  case "$1" in
    --repetitions) reps=$2; shift 2 ;;
    *) echo "bench-objective.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
"$root/scripts/setup.sh" --with-bench-tools  # python3-scipy
"$root/scripts/build.sh"
build=${SWINGUP_BUILD_DIR:-$root/build}
out=$root/results/objective
mkdir -p "$out"
echo '{"params": {"ts": 2.86, "A1": -6.8, "A2": 7.5151, "t1": 0.0703, "t2": 0.6026, "s1": 0.2320, "s2": 0.4164, "k": 4.5037}}' \
  > "$out/paper-vector-32.json"
"$build/bench/swingup_bench" --benchmark_filter='BM_Objective_(Case2/0/1|RhsOnly/1|Arkode/1)$|BM_Ide_Case2_Paper' \
  --benchmark_repetitions="$reps" --benchmark_out="$out/swingup.json" --benchmark_out_format=json >/dev/null
/usr/bin/python3 "$root/bench/peers/objective_scipy.py" "$out/paper-vector-32.json" --method DOP853 --repeat "$reps" \
  > "$out/scipy.json"
/usr/bin/python3 - "$out" <<'PY'
import json, statistics, sys
d = sys.argv[1]
runs = {}
for b in json.load(open(f"{d}/swingup.json"))["benchmarks"]:
    if b.get("run_type") == "iteration":
        runs.setdefault(b["run_name"], []).append(b)
def med(prefix, key="real_time"):
    rs = next(v for k, v in runs.items() if k.startswith(prefix))
    return statistics.median(r[key] for r in rs), rs[0]
t_fix, b_fix = med("BM_Objective_Case2/0/1")
t_rhs, b_rhs = med("BM_Objective_RhsOnly/1")
t_ark, b_ark = med("BM_Objective_Arkode/1")
t_ide, b_ide = med("BM_Ide_Case2_Paper")
py = json.load(open(f"{d}/scipy.json"))
t_py = py["seconds_per_evaluation"] * 1e6
lines = ["## Objective, case 2, paper vector (32), rtol = atol = 1e-8 (one run, medians)", "",
         "| what | right-hand sides | time per evaluation [us] | ratio |", "|---|---|---|---|",
         f"| right-hand sides alone (the arithmetic limit) | {b_rhs['rhs_per_eval']:.0f} | {t_rhs:.0f} | 1 |",
         f"| swingup, FixedErk dopri5 | {b_fix['rhs_per_eval']:.0f} | {t_fix:.0f} | {t_fix / t_rhs:.2f} x the limit |",
         f"| swingup, ARKODE dopri5 | {b_ark['rhs_per_eval']:.0f} | {t_ark:.0f} | {t_ark / t_fix:.2f} x FixedErk |",
         f"| scipy solve_ivp DOP853 (best of runs) | {py['rhs_evaluations']} | {t_py:.0f} | {t_py / t_fix:.0f} x FixedErk |",
         "", f"Paper IDE run (Np 50, Gmax 500, {b_ide['evaluations']:.0f} evaluations), 2 threads: {t_ide / 1000:.2f} s"]
open(f"{d}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
