#!/usr/bin/env bash
# kill -9 at random moments of a sweep and of a merge, then the same command again:
# every cycle must end with files equal byte for byte to an uninterrupted run's, and a
# killed merge must leave only whole files (each equal to the final one) or none.
# Usage: scripts/fault-inject.sh [--bin build/app/swingup] [--config configs/smoke.toml]
#                                [--cycles 50] [--seed 1]
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/app/swingup" config="$root/configs/smoke.toml" cycles=50 seed=1
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --cycles) cycles=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    *) echo "fault-inject.sh: unknown option '$1' (allowed: --bin, --config, --cycles, --seed)" >&2; exit 2 ;;
  esac
done
RANDOM=$seed
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
run() { "$bin" sweep --config "$config" --seed 7 --threads 2 --quiet "$@"; }
# In the background, as the swingup process itself (exec), so that kill -9 hits it.
run_bg() { ( exec "$bin" sweep --config "$config" --seed 7 --threads 2 --quiet "$@" 2>/dev/null ) & pid=$!; }
merge_bg() { ( exec "$bin" merge "$@" --quiet 2>/dev/null ) & pid=$!; }
now() { date +%s.%N; }
# A random delay in [0, limit] seconds (limit a decimal), as text for sleep.
pick() { python3 -c "import sys; print(f'{int(sys.argv[1]) / 32767 * float(sys.argv[2]):.3f}')" "$RANDOM" "$1"; }
same() {  # reference dir, dir, files...
  local ref=$1 d=$2; shift 2
  for f in "$@"; do cmp -s "$ref/$f" "$d/$f" || { echo "FAIL $d: $f differs from the uninterrupted run"; return 1; }; done
}

t0=$(now); run --out "$tmp/ref" || { echo "FAIL reference sweep"; exit 1; }; t1=$(now)
sweep_s=$(python3 -c "print(max(0.05, $t1 - $t0))")
run --out "$tmp/s1" --shard 1/2 && run --out "$tmp/s2" --shard 2/2 || { echo "FAIL shards"; exit 1; }
t0=$(now); "$bin" merge "$tmp/s1" "$tmp/s2" --out "$tmp/mref" --quiet || { echo "FAIL reference merge"; exit 1; }; t1=$(now)
merge_s=$(python3 -c "print(max(0.02, $t1 - $t0))")
same "$tmp/ref" "$tmp/mref" trials.jsonl.gz summary.json manifest.json || fail=1

ok_sweep=0 ok_merge=0
for i in $(seq 1 "$cycles"); do
  # A sweep killed once or twice (the second kill hits the resume), then finished.
  d="$tmp/sweep-$i"
  for k in 1 $((RANDOM % 2 + 1)); do
    run_bg --out "$d"
    sleep "$(pick "$sweep_s")"; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
    [ "$k" -eq 1 ] && [ $((RANDOM % 2)) -eq 0 ] && break
  done
  run --out "$d" || { echo "FAIL cycle $i: the resumed sweep failed"; fail=1; continue; }
  same "$tmp/ref" "$d" trials.jsonl.gz summary.json manifest.json && ok_sweep=$((ok_sweep + 1)) || fail=1
  rm -rf "$d"
  # A merge killed at a random moment: what it left is whole; the rerun equals the reference.
  m="$tmp/merge-$i"
  merge_bg "$tmp/s1" "$tmp/s2" --out "$m"
  sleep "$(pick "$merge_s")"; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  for f in manifest.json trials.jsonl.gz summary.json; do
    [ -e "$m/$f" ] && ! cmp -s "$tmp/mref/$f" "$m/$f" && { echo "FAIL cycle $i: the killed merge left a partial $f"; fail=1; }
  done
  "$bin" merge "$tmp/s1" "$tmp/s2" --out "$m" --quiet || { echo "FAIL cycle $i: the merge rerun failed"; fail=1; continue; }
  same "$tmp/mref" "$m" trials.jsonl.gz summary.json manifest.json && ok_merge=$((ok_merge + 1)) || fail=1
  ls "$m" | grep -q '\.tmp\.' && { echo "FAIL cycle $i: temporary files left in $m"; fail=1; }
  rm -rf "$m"
done
echo "kill -9 cycles: sweep $ok_sweep/$cycles identical, merge $ok_merge/$cycles identical (sweep ${sweep_s} s, merge ${merge_s} s)"
exit $fail
