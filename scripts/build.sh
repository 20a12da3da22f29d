#!/usr/bin/env bash
# Configures and builds swingup in build/ (Release). Used by the other scripts.
# Usage: scripts/build.sh [--target T ...] [extra cmake -D options]
#   --target T: build only T and what it needs (scripts/run.sh builds the program alone);
#   default: everything, tests and benchmarks included.
# On a terminal cmake's progress is shown; elsewhere (CI, a log) the build is quiet and
# only a failure prints, with the end of the build's output (the whole of it is in
# build/build.log).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SWINGUP_BUILD_DIR:-$root/build}
targets=() defs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --target) targets+=(--target "$2"); shift 2 ;;
    *) defs+=("$1"); shift ;;
  esac
done
mkdir -p "$build"
log=$build/build.log
start=$(date +%s)
if [ -t 1 ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${defs[@]}"
  cmake --build "$build" -j "$(nproc)" "${targets[@]}" 2>&1 | tee "$log"  # pipefail: a failed build fails here
  echo "build: $(( $(date +%s) - start )) s (${targets[*]:-all targets})"
else
  if ! { cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${defs[@]}" &&
         cmake --build "$build" -j "$(nproc)" "${targets[@]}"; } >"$log" 2>&1; then
    tail -n 60 "$log" >&2
    echo "build.sh: the build failed; the whole output is in $log" >&2
    exit 1
  fi
fi
warnings=$(grep -c ': warning: ' "$log" || true)
[ "$warnings" -eq 0 ] || echo "build.sh: $warnings compiler warnings (see $log)" >&2
