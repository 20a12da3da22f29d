#!/usr/bin/env bash
# Compares two scripts/bench.sh outputs and flags regressions that are statistically
# significant: `swingup bench-compare`, the criterion the nightly report flags with too
# (reports/bench_compare.hpp): compare.py's two-sided Mann-Whitney U test at p < ALPHA
# over at least 9 repetitions, and a median slow-down above THRESHOLD. Exit code 1 when
# one is flagged, 2 on bad input.
#   scripts/bench-compare.sh OLD.json NEW.json [--alpha 0.05] [--threshold 0.05] [--json FILE]
# SWINGUP_BIN names the swingup program (default: the build directory's, built if missing).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 2 ] || { echo "usage: bench-compare.sh OLD.json NEW.json [--alpha A] [--threshold T] [--json FILE]" >&2; exit 2; }
bin=${SWINGUP_BIN:-${SWINGUP_BUILD_DIR:-$root/build}/app/swingup}
[ -x "$bin" ] || "$root/scripts/build.sh"
exec "$bin" bench-compare "$@"
