#!/usr/bin/env bash
# The nightly job: the sweep of configs/nightly.toml into results/nightly/<date>/, then
# its report against the previous night's sweep, if there is one, and the index of all
# nights (results/nightly/index.html).
#   scripts/nightly.sh [--config FILE] [--seed N] [--threads N]
# The seed is fixed (default 1) so that night-to-night changes come from the code, not
# from sampling. An interrupted night resumes when the script runs again the same day.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=$root/configs/nightly.toml seed=1 threads=0
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) echo "nightly.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
nights=$root/results/nightly
mkdir -p "$nights"
today=$(date -u +%Y-%m-%d)
out=$nights/$today
previous=$(ls -1d "$nights"/????-??-?? 2>/dev/null | grep -v "/$today\$" | while read -r d; do [ -f "$d/summary.json" ] && echo "$d"; done | tail -n 1 || true)
"$bin" sweep --config "$config" --out "$out" --seed "$seed" --threads "$threads"
# The LQR's region of attraction: the same linearisation serves every case (all targets
# are multiples of 2 pi), so case 2's explains the failures of all.
[ -f "$out/roa.json" ] || "$bin" roa --config "$root/configs/case2.toml" --seed "$seed" --threads "$threads" --out "$out/roa.json" --quiet
args=()
[ -n "$previous" ] && args=(--baseline "$previous")
"$bin" report "$out" "${args[@]}" --out "$out/report.html"
"$bin" report --index "$nights" --out "$nights/index.html" --quiet
echo "report: $out/report.html${previous:+ (against $previous)}; index of the nights: $nights/index.html"
