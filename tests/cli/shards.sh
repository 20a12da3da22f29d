#!/usr/bin/env bash
# Shards: the K/N subsets merged equal a single-process run byte for byte; a missing,
# repeated or foreign shard, or a shard missing a trial, is refused (exit 2).
set -u
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/whole" --seed 5 --threads 2 --quiet
for n in 2 3; do
  dirs=()
  for k in $(seq 1 $n); do
    "$bin" sweep --config "$configs/smoke.toml" --out "$tmp/s$n-$k" --shard "$k/$n" --seed 5 --threads 1 --quiet
    [ -e "$tmp/s$n-$k/summary.json" ] && { echo "FAIL: a shard wrote a summary"; fail=1; }
    dirs+=("$tmp/s$n-$k")
  done
  # Reverse order on purpose: the merge must not depend on it.
  "$bin" merge $(printf '%s\n' "${dirs[@]}" | tac) --out "$tmp/m$n" --quiet || { echo "FAIL: merge of $n shards"; fail=1; }
  for f in trials.jsonl.gz summary.json manifest.json; do
    cmp -s "$tmp/whole/$f" "$tmp/m$n/$f" || { echo "FAIL: $n shards merged: $f differs"; fail=1; }
  done
  # The merged run keeps the sweep config's absolute path, by which the report reloads it.
  python3 -c 'import json, sys; a, b = (json.load(open(p)).get("config_file") for p in sys.argv[1:3]); sys.exit(a is None or a != b)' \
    "$tmp/m$n/run.json" "$tmp/whole/run.json" || { echo "FAIL: $n shards merged: run.json has no config_file"; fail=1; }
done
# A shard's rows unpacked to a plain trials.jsonl (an earlier build's form, which merge
# still reads) so that a line can be edited.
plain() { gunzip -c "$1/trials.jsonl.gz" > "$1/trials.jsonl" && rm "$1/trials.jsonl.gz"; }
refuse() {  # description, then the merge arguments
  local what=$1; shift
  "$bin" merge "$@" --out "$tmp/bad" --quiet 2>"$tmp/err"; local rc=$?
  if [ $rc -eq 2 ]; then echo "ok   refused $what: $(cat "$tmp/err")"; else echo "FAIL: accepted $what (exit $rc)"; fail=1; fi
}
refuse "a missing shard" "$tmp/s3-1" "$tmp/s3-3"
refuse "a repeated shard" "$tmp/s3-1" "$tmp/s3-2" "$tmp/s3-2" "$tmp/s3-3"
refuse "shards of two splits" "$tmp/s2-1" "$tmp/s3-2" "$tmp/s3-3"
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/other" --shard 2/2 --seed 6 --quiet
refuse "a shard of another seed" "$tmp/s2-1" "$tmp/other"
cp -r "$tmp/s2-2" "$tmp/cut"; plain "$tmp/cut"; sed -i '3d' "$tmp/cut/trials.jsonl"
refuse "a shard missing a trial" "$tmp/s2-1" "$tmp/cut"
cp -r "$tmp/s2-2" "$tmp/dup"; plain "$tmp/dup"; head -n 1 "$tmp/dup/trials.jsonl" >> "$tmp/dup/trials.jsonl"
refuse "a shard repeating a trial" "$tmp/s2-1" "$tmp/dup"
cp -r "$tmp/s2-2" "$tmp/foreign"; plain "$tmp/foreign"; zcat "$tmp/s2-1/trials.jsonl.gz" | head -n 1 >> "$tmp/foreign/trials.jsonl"
refuse "a shard holding another shard's trial" "$tmp/s2-1" "$tmp/foreign"
# The same foreign row in the shard's own gzip file.
cp -r "$tmp/s2-2" "$tmp/foreign-gz"
{ zcat "$tmp/s2-2/trials.jsonl.gz"; zcat "$tmp/s2-1/trials.jsonl.gz" | head -n 1; } | gzip > "$tmp/foreign-gz/trials.jsonl.gz"
refuse "a gzip shard holding another shard's trial" "$tmp/s2-1" "$tmp/foreign-gz"
cp -r "$tmp/s2-2" "$tmp/cut-gz"; truncate -s -12 "$tmp/cut-gz/trials.jsonl.gz"
refuse "a shard whose trials.jsonl.gz is cut short" "$tmp/s2-1" "$tmp/cut-gz"
grep -qF "cut-gz/trials.jsonl.gz" "$tmp/err" || { echo "FAIL: the cut-short gzip is not named: $(cat "$tmp/err")"; fail=1; }
[ -e "$tmp/bad/summary.json" ] && { echo "FAIL: a refused merge wrote a summary"; fail=1; }
[ $fail -eq 0 ] && echo "ok: shards merged equal the whole; bad merges refused"
exit $fail
