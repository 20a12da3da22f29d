#!/usr/bin/env bash
# The nightly job: the sweep of configs/nightly.toml into results/nightly/<date>/, the
# micro-benchmarks into <date>/bench.json, then the night's report against the previous
# night's sweep, if there is one, and the index of all nights (results/nightly/index.html);
# both show each benchmark's trend over the last --bench-nights nights.
#   scripts/nightly.sh [--config FILE] [--seed N] [--threads N] [--no-bench]
#                      [--bench-repetitions N] [--bench-filter REGEX] [--bench-min-time S]
#                      [--bench-nights N] [--roa-samples N] [--nights DIR] [--no-build]
# --nights: the folder of the nights (default results/nightly); --no-build: use the
# binaries of an existing build (SWINGUP_BUILD_DIR, default build/) as they are.
# The seed is fixed (default 1) so that night-to-night changes come from the code, not
# from sampling. An interrupted night resumes when the script runs again the same day.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=$root/configs/nightly.toml seed=1 threads=0
bench=1 bench_reps=9 bench_nights=14  # 9: the fewest the slow-down criterion judges
bench_filter= bench_min_time= roa_samples= nights=$root/results/nightly build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --no-bench) bench=0; shift ;;
    --bench-repetitions) bench_reps=$2; shift 2 ;;
    --bench-nights) bench_nights=$2; shift 2 ;;
    --bench-filter) bench_filter=$2; shift 2 ;;
    --bench-min-time) bench_min_time=$2; shift 2 ;;
    --roa-samples) roa_samples=$2; shift 2 ;;
    --nights) nights=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    *) echo "nightly.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ "$build" = 1 ]; then
  "$root/scripts/setup.sh"
  "$root/scripts/build.sh"
fi
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
mkdir -p "$nights"
today=$(date -u +%Y-%m-%d)
out=$nights/$today
previous=$(ls -1d "$nights"/????-??-?? 2>/dev/null | grep -v "/$today\$" | while read -r d; do [ -f "$d/summary.json" ] && echo "$d"; done | tail -n 1 || true)
"$bin" sweep --config "$config" --out "$out" --seed "$seed" --threads "$threads"
# The LQR's region of attraction: the same linearisation serves every case (all targets
# are multiples of 2 pi), so case 2's explains the failures of all.
roa_args=()
[ -n "$roa_samples" ] && roa_args=(--samples "$roa_samples")
[ -f "$out/roa.json" ] || "$bin" roa --config "$root/configs/case2.toml" --seed "$seed" --threads "$threads" \
  "${roa_args[@]}" --out "$out/roa.json" --quiet
# The micro-benchmarks after the sweep, so that they do not share the cores with it.
# bench.sh writes bench.json.tmp and renames it: a bench.json is always whole, and a
# night that has one does not run them again.
# A failing benchmark does not cost the night its report: the job goes on and exits 1.
bench_rc=0
if [ "$bench" = 1 ] && [ ! -f "$out/bench.json" ]; then
  bench_args=(--out "$out/bench.json" --repetitions "$bench_reps")
  [ "$build" = 1 ] || bench_args+=(--no-build)
  extra=()
  [ -n "$bench_filter" ] && extra+=(--benchmark_filter="$bench_filter")
  [ -n "$bench_min_time" ] && extra+=(--benchmark_min_time="$bench_min_time")
  [ ${#extra[@]} -eq 0 ] || bench_args+=(-- "${extra[@]}")
  "$root/scripts/bench.sh" "${bench_args[@]}" || bench_rc=$?
  [ $bench_rc -eq 0 ] || echo "nightly.sh: the benchmarks failed (exit $bench_rc): no bench.json tonight" >&2
fi
args=()
[ -n "$previous" ] && args=(--baseline "$previous")
"$bin" report "$out" "${args[@]}" --bench-nights "$bench_nights" --out "$out/report.html"
"$bin" report --index "$nights" --bench-nights "$bench_nights" --out "$nights/index.html" --quiet
echo "report: $out/report.html${previous:+ (against $previous)}; index of the nights: $nights/index.html"
[ $bench_rc -eq 0 ] || exit 1
