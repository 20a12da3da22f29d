#!/usr/bin/env bash
# Fuzzes every reader (fuzz/fuzz_*.cpp) with libFuzzer under AddressSanitizer and
# UndefinedBehaviorSanitizer: builds them with clang into build-fuzz/ (SWINGUP_FUZZ=ON,
# SWINGUP_SANITIZE=ON), then runs each for --seconds from its seed corpus (fuzz/CMakeLists.txt)
# with a 1 s timeout per input. Crashes, leaks and timeouts are saved in
# build-fuzz/fuzz/artifacts/NAME/; add them to the harness's corpus once fixed.
# --runs N stops each harness after N executions (whichever of --seconds and --runs comes
# first); --parallel P runs P harnesses at once (each is one process).
# Usage: scripts/fuzz.sh [--seconds 60] [--runs N] [--only NAME] [--jobs N] [--parallel P]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=60 runs=-1 only="" jobs=1 parallel=1
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --parallel) parallel=$2; shift 2 ;;
    *) echo "fuzz.sh: unknown option '$1' (allowed: --seconds N, --runs N, --only NAME, --jobs N, --parallel P)" >&2; exit 2 ;;
  esac
done
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
build="${SWINGUP_FUZZ_BUILD_DIR:-$root/build-fuzz}"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWINGUP_FUZZ=ON \
  -DSWINGUP_SANITIZE=ON -DSWINGUP_BUILD_TESTS=OFF -DSWINGUP_BUILD_BENCH=OFF -DSWINGUP_FUZZ_SECONDS="$seconds" >/dev/null
harnesses=(case_config sweep_config params sweep_rows report_input nominal_file plant_file chain_nominal)
[ -n "$only" ] && harnesses=("$only")
cmake --build "$build" -j "$jobs" --target "${harnesses[@]/#/fuzz_}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One harness: its own corpus, log and artifacts; prints one line and returns non-zero on a finding.
fuzz_one() {
  local h=$1 status seeds work art log n
  IFS=";" read -r -a seeds < "$build/fuzz/seeds_$h.txt" || true  # written by fuzz/CMakeLists.txt (no newline)
  work="$build/fuzz/corpus_$h" art="$build/fuzz/artifacts/$h/"
  mkdir -p "$work" "$art"
  log="$build/fuzz/$h.log"
  if "$build/fuzz/fuzz_$h" -max_total_time="$seconds" -runs="$runs" -timeout=1 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$art" "$work" "${seeds[@]}" >"$log" 2>&1; then
    status=ok
  else
    status=FAILED
  fi
  n=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  local t=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  echo "$status $h: ${n:-?} executions in ${t:-$seconds} s; log $log; artifacts $(ls "$art" | wc -l)"
  [ $status = ok ]
}
fail=0 pids=()
for h in "${harnesses[@]}"; do
  fuzz_one "$h" & pids+=($!)
  if [ ${#pids[@]} -ge "$parallel" ]; then wait "${pids[0]}" || fail=1; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p" || fail=1; done
exit $fail
