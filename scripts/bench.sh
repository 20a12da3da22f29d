#!/usr/bin/env bash
# Builds Release and runs the micro-benchmarks with repetitions, writing Google
# Benchmark JSON (every repetition, so bench-compare.sh can run its U test; the
# terminal shows the aggregates).
#   scripts/bench.sh [--out FILE.json] [--repetitions N] [--no-build] [-- extra benchmark flags]
# --no-build: run the benchmark binary of an existing build as it is.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/results/bench.json
reps=9   # compare.py's Mann-Whitney U test wants at least 9
extra=() build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --repetitions) reps=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "bench.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ "$build" = 1 ]; then
  "$root/scripts/setup.sh"
  "$root/scripts/build.sh"
fi
mkdir -p "$(dirname "$out")"
"${SWINGUP_BUILD_DIR:-$root/build}/bench/swingup_bench" \
  --benchmark_repetitions="$reps" --benchmark_display_aggregates_only=true \
  --benchmark_out="$out.tmp" --benchmark_out_format=json "${extra[@]}"
mv "$out.tmp" "$out"
echo "wrote $out" >&2
