#!/usr/bin/env bash
# Fresh machine to the main job: installs what is missing, builds the program (only it:
# no tests, no benchmarks), then runs the pipeline on the default case (case 2): the
# switching cost of its eq. (6) trajectory, the paper's closed loop and the torque-limited
# one, and the main sweep (configs/main.toml: the paper's pipeline against the
# torque-limited TVLQR over a few perturbation levels) with its report. Ends with what
# it found and where the report is.
#   scripts/run.sh [configs/caseN.toml]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=${1:-$root/configs/case2.toml}
"$root/scripts/setup.sh"
"$root/scripts/build.sh" --target swingup
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
out=$root/results
mkdir -p "$out"
q=(--quiet)
[ -t 1 ] && q=()  # on a terminal: the progress of the sweep
"$bin" evaluate --config "$config" --out "$out/evaluate.json" --quiet
# The paper's pipeline under the shipped 186 N m limit: in case 2 its nominal needs 396 N m
# and the trial fails (README, 'Headline results'). The torque-limited nominal of the same
# case, flown by the TVLQR (configs/limited/), is the swing-up that works under that limit.
"$bin" simulate --config "$config" --out "$out/simulate.json" --trace "$out/simulate.csv" --quiet
limited="$root/configs/limited/$(basename "$config")"
[ -f "$limited" ] && "$bin" simulate --config "$limited" --out "$out/simulate-limited.json" \
  --trace "$out/simulate-limited.csv" --quiet
# A fresh sweep each time: a rerun after an update would otherwise refuse to resume rows
# of another build (docs/cli.md, `sweep`).
rm -rf "$out/main"
"$bin" sweep --config "$root/configs/main.toml" --out "$out/main" "${q[@]}"
"$bin" report "$out/main" --out "$out/main/report.html" --quiet
python3 "$root/scripts/summarise_main.py" "$out" "$config"
