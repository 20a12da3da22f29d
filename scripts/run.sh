#!/usr/bin/env bash
# Fresh machine to the main job: installs what is missing, builds, then runs the
# pipeline on the default config (case 2): the switching cost of its trajectory, the
# paper's closed loop and the torque-limited one, and a small Monte Carlo sweep with its report.
#   scripts/run.sh [configs/caseN.toml]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=${1:-$root/configs/case2.toml}
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
mkdir -p "$root/results"
"$bin" evaluate --config "$config" --out "$root/results/evaluate.json"
# The paper's pipeline under the shipped 186 N m limit: in case 2 its nominal needs 396 N m
# and the trial fails (README, 'Headline results'). The torque-limited nominal of the same
# case, flown by the TVLQR (configs/limited/), is the swing-up that works under that limit.
"$bin" simulate --config "$config" --out "$root/results/simulate.json" --trace "$root/results/simulate.csv"
limited="$root/configs/limited/$(basename "$config")"
if [ -f "$limited" ]; then
  "$bin" simulate --config "$limited" --out "$root/results/simulate-limited.json" --trace "$root/results/simulate-limited.csv"
fi
# A fresh sweep each time: a rerun after an update would otherwise refuse to resume rows
# of another build (docs/cli.md, `sweep`).
rm -rf "$root/results/smoke"
"$bin" sweep --config "$root/configs/smoke.toml" --out "$root/results/smoke"
"$bin" report "$root/results/smoke" --out "$root/results/smoke/report.html"
echo "report: $root/results/smoke/report.html"
