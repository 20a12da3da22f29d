#!/usr/bin/env bash
# The collocation solve time per case over five starts (docs/collocation.md, 'Solve
# time'): the config's eq. (6) start and seeded restarts 1-4 (a 30 N m perturbation of
# the initial torque), effort objective, 186 N m bound, one thread per solve.
#   scripts/solve-times.sh OUT [JOBS] [COLLOCATE OPTIONS...]
# Options after JOBS go to every solve (e.g. --segment 15), to compare settings on the
# same starts; CASES="1 2" limits the cases (default all three), STARTS="5 6 7" picks the
# starts (default 0-4: start 0 is the config's eq. (6) vector, start s > 0 the seeded
# restart with seed s). JOBS solves run at once
# (default 1; 2 on this 2-core machine halves the wall time and slows each solve by
# sharing the memory bus: say which when you quote a figure).
# Writes OUT/caseN-sS.summary.json per solve and OUT/table.md: per case and start the
# status, iterations, Ipopt's seconds (both solves), the whole command's seconds (with the
# refinement and the check) and the peak torque; then each case's medians.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(mkdir -p "${1:?output folder}" && cd "$1" && pwd)
jobs=${2:-1}
shift $(( $# < 2 ? $# : 2 ))
export SOLVE_ARGS="$*"
export SOLVE_BIN="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup" SOLVE_ROOT="$root" SOLVE_OUT="$out"
solve() {  # case, start
  local noise=30 seed=$2
  [ "$2" = 0 ] && noise=0 seed=1
  "$SOLVE_BIN" collocate --config "$SOLVE_ROOT/configs/case$1.toml" --seed "$seed" --guess-noise "$noise" \
    --threads 1 --out "$SOLVE_OUT/case$1-s$2.json" --summary "$SOLVE_OUT/case$1-s$2.summary.json" \
    --max-seconds 300 --quiet $SOLVE_ARGS || echo "case $1 start $2: no verified nominal"
}
export -f solve
export STARTS=${STARTS:-0 1 2 3 4}
for c in ${CASES:-1 2 3}; do for s in $STARTS; do echo "$c $s"; done; done | xargs -P "$jobs" -L 1 bash -c 'solve "$@"' _
python3 - "$out" > "$out/table.md" <<'PY'
import json, os, statistics, sys
out = sys.argv[1]
print("| case | start | Ipopt | iterations (free + snapped) | Ipopt [s] (free + snapped) | command [s] | peak [N m] | effort [N^2 m^2 s] |")
print("|---|---|---|---|---|---|---|---|")
medians = []
for c in (1, 2, 3):
    ipopt, total = [], []
    if str(c) not in os.environ.get("CASES", "1 2 3").split():
        continue
    for s in map(int, os.environ["STARTS"].split()):
        p = os.path.join(out, f"case{c}-s{s}.summary.json")
        if not os.path.exists(p):
            print(f"| {c} | {s} | no summary | | | | | |")
            continue
        j = json.load(open(p))
        sv = j["solver"]
        ipopt.append(sv.get("ipopt_seconds", float("nan"))); total.append(sv["seconds"])
        fs = sv.get("free_solve", {"iterations": 0, "seconds": float("nan")})
        ip = sv.get("ipopt_seconds", float("nan"))
        print(f"| {c} | {s} | {sv['status']} | {sv['iterations']} ({fs['iterations']} + {sv['iterations'] - fs['iterations']}) "
              f"| {ip:.1f} ({fs['seconds']:.1f} + {ip - fs['seconds']:.1f}) | {sv['seconds']:.1f} | {j['check']['max_torque']:.1f} "
              f"| {j['objective']['effort']:.0f} |")
    if ipopt:
        medians.append(f"case {c}: Ipopt {statistics.median(ipopt):.1f} s, command {statistics.median(total):.1f} s")
print()
print("Medians over the starts: " + "; ".join(medians) + ".")
PY
cat "$out/table.md"
