#!/usr/bin/env bash
# Trials in lanes (docs/performance.md, 'Trials in lanes'): a sweep's rows and summary are
# the same bytes with --lanes 1 and with --lanes 4, the default, which is then run on 1 and
# 2 threads, killed and resumed, in shards merged and on two MPI ranks (when built with
# MPI: sweep_equivalence.sh); a sweep started with --lanes 1, killed and resumed with
# --lanes 4 ends in the same bytes; --lanes takes 1 or 4.
set -u
bin=$1 data=$2 mpiexec=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
. "$(dirname "$0")/sweep_equivalence.sh"
cfg="$data/lanes_sweep.toml"
"$bin" sweep --config "$cfg" --out "$tmp/scalar" --seed 5 --lanes 1 --threads 2 --quiet || { echo "FAIL sweep --lanes 1"; exit 1; }
n=$(zcat "$tmp/scalar/trials.jsonl.gz" | wc -l)
[ "$n" -eq 360 ] || { echo "FAIL expected 360 rows, got $n"; fail=1; }
s=$(zcat "$tmp/scalar/trials.jsonl.gz" | grep -c '"success":true')
f=$(zcat "$tmp/scalar/trials.jsonl.gz" | grep -c '"success":false')
{ [ "$s" -gt 20 ] && [ "$f" -gt 20 ]; } || { echo "FAIL want both successes and failures: $s and $f"; fail=1; }
"$bin" sweep --config "$cfg" --out "$tmp/lanes" --seed 5 --lanes 4 --threads 2 --quiet || { echo "FAIL sweep --lanes 4"; exit 1; }
same "--lanes 1 against --lanes 4" "$tmp/scalar" "$tmp/lanes"
grep -q '"lanes": 4' "$tmp/lanes/run.json" || { echo "FAIL run.json does not record the lanes"; fail=1; }
# The build's default width (4 unless built with -DSWINGUP_LANES=1) through threads, a
# kill and resume, shards and MPI.
sweep_equivalence "$bin" "$cfg" "$tmp" 5 3 0.4 "$mpiexec" || exit 1
same "--lanes 1 against the default" "$tmp/scalar" "$tmp/one"
# Started one at a time, killed, resumed in lanes: the lanes are not the run's identity.
"$bin" sweep --config "$cfg" --out "$tmp/mixed" --seed 5 --lanes 1 --threads 1 --quiet & pid=$!
sleep 0.5; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
[ -e "$tmp/mixed/summary.json" ] && echo "note: the --lanes 1 sweep ended before the kill"
"$bin" sweep --config "$cfg" --out "$tmp/mixed" --seed 5 --lanes 4 --threads 2 --quiet || { echo "FAIL resume in lanes"; fail=1; }
same "--lanes 1 killed, resumed with --lanes 4" "$tmp/scalar" "$tmp/mixed"
for bad in 0 2 8 x; do
  if "$bin" sweep --config "$cfg" --out "$tmp/bad" --lanes "$bad" --quiet 2>"$tmp/err"; then echo "FAIL --lanes $bad accepted"; fail=1; fi
  grep -q -- "--lanes" "$tmp/err" || { echo "FAIL --lanes $bad: the error does not name the flag"; cat "$tmp/err"; fail=1; }
done
[ -e "$tmp/bad" ] && { echo "FAIL a refused --lanes left a directory"; fail=1; }
[ $fail -eq 0 ] && echo "ok: rows in lanes are the rows one at a time"
exit $fail
