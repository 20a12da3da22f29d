#!/usr/bin/env bash
# Resident memory of a long sweep against the trials it has finished: a cheap sweep
# (the balance canary at 100 Hz, 4 levels) of 4 x N trials, its VmRSS sampled every 2 s.
# Usage: scripts/sweep-rss.sh [--bin build/app/swingup] [--trials-per-cell 25000] [--threads 2]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/app/swingup" per_cell=25000 threads=2
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --trials-per-cell) per_cell=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) echo "sweep-rss.sh: unknown option '$1' (allowed: --bin, --trials-per-cell, --threads)" >&2; exit 2 ;;
  esac
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/rss.toml" <<TOML
[sweep]
name = "rss"
cases = ["$root/configs/balance.toml"]
pipelines = ["nftsmc"]
levels = [0, 1, 2, 5]
trials = $per_cell
rate_hz = 100

[perturbations]
mass = 1.0
initial_error = 0.01
TOML
( exec "$bin" sweep --config "$tmp/rss.toml" --out "$tmp/out" --threads "$threads" --quiet ) & pid=$!
echo "seconds trials rss_MB"
t0=$(date +%s)
while kill -0 $pid 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null || true)
  n=$(wc -l < "$tmp/out/journal.jsonl" 2>/dev/null || echo 0)
  [ -n "$rss" ] && echo "$(( $(date +%s) - t0 )) $n $(( rss / 1024 ))"
  sleep 2
done
wait $pid
