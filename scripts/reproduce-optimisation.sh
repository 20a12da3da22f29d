#!/usr/bin/env bash
# Reproduction of the paper's trajectory optimisation: both modes, cases 1-3, 10 seeds
# each, on this machine's cores; and "corrected" (beyond the paper): the hybrid mode
# with the terminal correction of q1 (30 Chebyshev terms, trajectory.hpp). Writes results/optimisation/*.json (one optimize output
# per run; existing outputs are kept, so an interrupted run resumes) and
# results/optimisation/table.md.
#   scripts/reproduce-optimisation.sh [--seeds N] [--modes "paper hybrid corrected"] [--cases "1 2 3"]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seeds=10 modes="paper hybrid corrected" cases="1 2 3"
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    *) echo "reproduce-optimisation.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
out="$root/results/optimisation"
mkdir -p "$out"
for mode in $modes; do
  for c in $cases; do
    for seed in $(seq 1 "$seeds"); do
      f="$out/case$c-$mode-seed$seed.json"
      [ -s "$f" ] && continue
      case "$mode" in
        corrected) args=(--mode hybrid --correction-terms 30) ;;
        *) args=(--mode "$mode") ;;
      esac
      "$bin" optimize --config "$root/configs/case$c.toml" "${args[@]}" --seed "$seed" --threads "$(nproc)" --out "$f"
    done
  done
done
python3 "$root/scripts/optimisation_table.py" "$out" > "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"
cat "$out/table.md"
