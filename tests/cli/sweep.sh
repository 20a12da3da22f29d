#!/usr/bin/env bash
# swingup sweep: 1 and 2 threads give identical files; a sweep resumed from any
# partial journal (including a torn last line), or killed and restarted, ends with
# files equal to an uninterrupted run; bad sweep configs fail before any trial.
set -u
bin=$1 configs=$2 bad=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check_same() {  # dir_a dir_b what
  for f in trials.jsonl.gz summary.json; do
    cmp -s "$1/$f" "$2/$f" || { echo "FAIL $3: $f differs"; fail=1; }
  done
}
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/t1" --threads 1 --seed 11 --quiet || { echo "FAIL sweep 1 thread"; exit 1; }
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/t2" --threads 2 --seed 11 --quiet || { echo "FAIL sweep 2 threads"; exit 1; }
check_same "$tmp/t1" "$tmp/t2" "1 vs 2 threads"
n=$(zcat "$tmp/t1/trials.jsonl.gz" | wc -l)
[ "$n" -eq 32 ] || { echo "FAIL expected 32 rows, got $n"; fail=1; }
# Another seed gives other numbers (the seed is really used).
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/s2" --threads 2 --seed 12 --quiet
cmp -s "$tmp/t1/trials.jsonl.gz" "$tmp/s2/trials.jsonl.gz" && { echo "FAIL seed 12 equals seed 11"; fail=1; }
# Resume from the odd rows, then from the even rows plus a torn line: both halves
# completed by a resume equal the whole.
for half in odd even; do
  d="$tmp/r-$half"; mkdir -p "$d"; cp "$tmp/t1/manifest.json" "$d/"
  if [ $half = odd ]; then zcat "$tmp/t1/trials.jsonl.gz" | awk 'NR % 2 == 1' > "$d/journal.jsonl"
  else zcat "$tmp/t1/trials.jsonl.gz" | awk 'NR % 2 == 0' > "$d/journal.jsonl"; printf '{"cell":"nftsmc/case2/all/0/none","tri' >> "$d/journal.jsonl"; fi
  "$bin" sweep --config "$configs/smoke.toml" --out "$d" --threads 2 --seed 11 --quiet
  check_same "$tmp/t1" "$d" "resume from the $half half"
  [ -e "$d/journal.jsonl" ] && { echo "FAIL journal left behind"; fail=1; }
done
# Killed at some moment, then restarted with the same command.
for delay in 0.05 0.15; do
  d="$tmp/k-$delay"
  ( timeout --foreground -s KILL "$delay" "$bin" sweep --config "$configs/smoke.toml" --out "$d" --threads 2 --seed 11 --quiet ) 2>/dev/null
  [ -e "$d/trials.jsonl.gz" ] && echo "note: the kill after ${delay}s came after the sweep had finished"
  "$bin" sweep --config "$configs/smoke.toml" --out "$d" --threads 2 --seed 11 --quiet
  check_same "$tmp/t1" "$d" "kill after ${delay}s and resume"
done
# The torque_limit group, a rate-limited case, lag and torque noise: 1 and 2 threads agree too.
tl="$bad/../torque_limit_sweep.toml"
"$bin" sweep --config "$tl" --out "$tmp/l1" --threads 1 --seed 3 --quiet || { echo "FAIL torque_limit sweep 1 thread"; exit 1; }
"$bin" sweep --config "$tl" --out "$tmp/l2" --threads 2 --seed 3 --quiet || { echo "FAIL torque_limit sweep 2 threads"; exit 1; }
check_same "$tmp/l1" "$tmp/l2" "torque_limit sweep, 1 vs 2 threads"
zgrep -q '"torque_limit"' "$tmp/l1/trials.jsonl.gz" || { echo "FAIL torque_limit sweep: no drawn torque_limit"; fail=1; }
# A finished sweep rerun does nothing and changes nothing.
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/t1" --threads 2 --seed 11 --quiet
check_same "$tmp/t2" "$tmp/t1" "rerun of a finished sweep"
[ -e "$tmp/t1/trials.resume.jsonl" ] && { echo "FAIL the rerun left its unpacked rows behind"; fail=1; }
# A directory of an earlier build, its final rows plain (trials.jsonl): rerun, it ends in
# the same trials.jsonl.gz, and the plain copy is gone.
cp -r "$tmp/t2" "$tmp/legacy"; gunzip "$tmp/legacy/trials.jsonl.gz"
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/legacy" --threads 2 --seed 11 --quiet
check_same "$tmp/t2" "$tmp/legacy" "rerun over plain final rows"
[ -e "$tmp/legacy/trials.jsonl" ] && { echo "FAIL the plain rows were left beside trials.jsonl.gz"; fail=1; }
# trials.jsonl.gz is plain gzip around JSON Lines: zcat and Python read it.
zcat "$tmp/t1/trials.jsonl.gz" | python3 -c 'import json, sys; [json.loads(l) for l in sys.stdin]' ||
  { echo "FAIL trials.jsonl.gz does not hold JSON Lines"; fail=1; }
# Same directory, other seed: refused.
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/t1" --seed 99 --quiet 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || { echo "FAIL other seed into the same dir: exit $rc"; fail=1; }
# Bad sweep configs: exit 2, the file and key named, no output directory.
for cfg in "$bad"/*.toml; do
  out="$tmp/bad-$(basename "$cfg" .toml)"
  "$bin" sweep --config "$cfg" --out "$out" --quiet 2>"$tmp/err"; rc=$?
  msg=$(cat "$tmp/err")
  [ $rc -eq 2 ] || { echo "FAIL $cfg: exit $rc"; fail=1; }
  [ -e "$out" ] && { echo "FAIL $cfg: created $out"; fail=1; }
  case "$msg" in *"key '"*) echo "ok   $(basename "$cfg"): $msg" ;; *) echo "FAIL $cfg: no key named: $msg"; fail=1 ;; esac
done
[ $fail -eq 0 ] && echo "ok: sweep determinism, resume and validation"
exit $fail
