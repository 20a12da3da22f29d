#!/usr/bin/env bash
# Hardening of the sweep directory and the readers, end to end: bad --seed and --out,
# the lock on the output folder, a full disk (a small tmpfs where this can mount one,
# and a file-size limit everywhere), a read-only output, mixed code revisions, forged
# shard manifests, bad rows in a resume or a merge, and bad params files. Each case
# checks the exit code, the message (file and key or line) and that nothing was written.
set -u
bin=$1 configs=$2
tmp=$(mktemp -d)
cleanup() { mountpoint -q "$tmp/disk" 2>/dev/null && umount "$tmp/disk"; mountpoint -q "$tmp/ro" 2>/dev/null && umount "$tmp/ro"; rm -rf "$tmp"; }
trap cleanup EXIT
fail=0
smoke="$configs/smoke.toml"
sweep() { "$bin" sweep --config "$smoke" --seed 11 --threads 2 --quiet "$@"; }
expect() {  # what, expected exit code, words the message must hold, -- command...
  local what=$1 code=$2; shift 2
  local words=()
  while [ "$1" != "--" ]; do words+=("$1"); shift; done
  shift
  "$@" >/dev/null 2>"$tmp/err"; local rc=$?
  if [ $rc -ne "$code" ]; then echo "FAIL $what: exit $rc, expected $code: $(head -c 300 "$tmp/err")"; fail=1; return; fi
  for w in "${words[@]}"; do
    grep -qF -- "$w" "$tmp/err" || { echo "FAIL $what: message lacks '$w': $(head -c 300 "$tmp/err")"; fail=1; return; }
  done
  echo "ok   $what: $(head -c 200 "$tmp/err")"
}
same() {  # dir_a dir_b what
  for f in trials.jsonl.gz summary.json; do cmp -s "$1/$f" "$2/$f" || { echo "FAIL $3: $f differs"; fail=1; }; done
}
# A directory's rows unpacked to a plain trials.jsonl (an earlier build's form, still
# read) so that a line can be edited.
plain() { gunzip -c "$1/trials.jsonl.gz" > "$1/trials.jsonl" && rm "$1/trials.jsonl.gz"; }
sweep --out "$tmp/ref" || { echo "FAIL reference sweep"; exit 1; }

# --seed outside 0 .. 2^64 - 1 is refused (CLI11 alone turned both into 2^64 - 1).
expect "--seed -1" 2 "--seed" "2^64 - 1" -- "$bin" sweep --config "$smoke" --seed -1 --out "$tmp/seed" --quiet
expect "--seed 2^64" 2 "--seed" "18446744073709551615" -- "$bin" sweep --config "$smoke" --seed 18446744073709551616 --out "$tmp/seed" --quiet
[ -e "$tmp/seed" ] && { echo "FAIL a refused --seed created its --out"; fail=1; }
"$bin" evaluate --config "$configs/case2.toml" --seed 18446744073709551615 --quiet || { echo "FAIL --seed 2^64 - 1 refused"; fail=1; }

# A missing parent of --out: exit 2, naming it, nothing created.
expect "missing parent of --out" 2 "$tmp/nowhere" "does not exist" -- sweep --out "$tmp/nowhere/out"
[ -e "$tmp/nowhere" ] && { echo "FAIL created the missing parent"; fail=1; }

# The lock: while another process holds DIR/.lock, a sweep or a merge into DIR is refused
# and writes nothing; once it is released the sweep runs.
mkdir -p "$tmp/locked"
python3 -c 'import fcntl, sys, time; f = open(sys.argv[1], "w"); fcntl.flock(f, fcntl.LOCK_EX); time.sleep(60)' "$tmp/locked/.lock" & holder=$!
for _ in $(seq 50); do flock -n "$tmp/locked/.lock" true 2>/dev/null || break; sleep 0.1; done
expect "sweep into a locked directory" 2 "$tmp/locked" "in use" -- sweep --out "$tmp/locked"
[ -e "$tmp/locked/manifest.json" ] && { echo "FAIL the refused sweep wrote a manifest"; fail=1; }
kill "$holder"; wait "$holder" 2>/dev/null
if sweep --out "$tmp/locked"; then same "$tmp/ref" "$tmp/locked" "sweep after the lock was released"; else echo "FAIL sweep after the lock was released"; fail=1; fi

# A full disk, injected as a file-size limit (works anywhere): the journal's first failed
# write stops the sweep (exit 1, the journal named), every journaled line is whole, and a
# rerun without the limit ends equal to an uninterrupted run.
( trap '' XFSZ; ulimit -f 8; exec "$bin" sweep --config "$smoke" --seed 11 --threads 2 --quiet --out "$tmp/full" ) 2>"$tmp/err"; rc=$?
lines=$(wc -l < "$tmp/full/journal.jsonl" 2>/dev/null || echo 0)
if [ $rc -eq 1 ] && grep -qF "journal.jsonl" "$tmp/err" && [ "$lines" -ge 1 ] && [ "$lines" -lt 32 ] && [ ! -e "$tmp/full/trials.jsonl.gz" ]; then
  echo "ok   write failure at journal line $((lines + 1)): $(head -c 200 "$tmp/err")"
else
  echo "FAIL write failure: exit $rc, $lines journal lines: $(head -c 300 "$tmp/err")"; fail=1
fi
python3 -c "import json,sys; [json.loads(l) for l in open(sys.argv[1])]" "$tmp/full/journal.jsonl" || { echo "FAIL torn journal line"; fail=1; }
if sweep --out "$tmp/full"; then same "$tmp/ref" "$tmp/full" "resume after the write failure"; else echo "FAIL resume after the write failure"; fail=1; fi

# A real full disk: a 24 KiB tmpfs, full before the journal is (needs mount rights;
# skipped without them).
mkdir -p "$tmp/disk"
if mount -t tmpfs -o size=24k tmpfs "$tmp/disk" 2>/dev/null; then
  "$bin" sweep --config "$smoke" --seed 11 --threads 2 --quiet --out "$tmp/disk/s" 2>"$tmp/err"; rc=$?
  if [ $rc -eq 1 ] && grep -qF "journal.jsonl: No space left on device" "$tmp/err"; then
    echo "ok   full tmpfs: $(head -c 200 "$tmp/err")"
  else echo "FAIL full tmpfs: exit $rc: $(head -c 300 "$tmp/err")"; fail=1; fi
  [ -e "$tmp/disk/s/journal.jsonl" ] && python3 -c "import json,sys; [json.loads(l) for l in open(sys.argv[1])]" "$tmp/disk/s/journal.jsonl" \
    || { [ -e "$tmp/disk/s/journal.jsonl" ] && { echo "FAIL torn journal on the full tmpfs"; fail=1; }; }
  cp -r "$tmp/disk/s" "$tmp/from-disk"; umount "$tmp/disk"
  rm -f "$tmp/from-disk"/*.tmp.*
  if sweep --out "$tmp/from-disk"; then same "$tmp/ref" "$tmp/from-disk" "resume of the full tmpfs's directory"
  else echo "FAIL resume of the full tmpfs's directory"; fail=1; fi
  # A read-only output folder: exit 1 naming it, nothing written.
  mkdir -p "$tmp/ro" && mount -t tmpfs -o ro,size=16k tmpfs "$tmp/ro"
  expect "read-only output" 1 "$tmp/ro/out" "Read-only" -- sweep --out "$tmp/ro/out"
  umount "$tmp/ro"
else
  echo "note: cannot mount a tmpfs here; the full disk is tested by the file-size limit only"
fi

# Mixed code revisions: a resume or a merge refuses rows of another build unless told.
mkdir -p "$tmp/mixed"; cp "$tmp/ref/manifest.json" "$tmp/mixed/"; zcat "$tmp/ref/trials.jsonl.gz" | head -n 10 > "$tmp/mixed/journal.jsonl"
sed -i 's/"code_revision": "[^"]*"/"code_revision": "0123456789ab"/' "$tmp/mixed/manifest.json"
expect "resume across revisions" 2 "manifest.json" "code_revision" "--allow-mixed-revisions" -- sweep --out "$tmp/mixed"
[ -e "$tmp/mixed/trials.jsonl.gz" ] && { echo "FAIL the refused resume wrote rows"; fail=1; }
sweep --out "$tmp/mixed" --allow-mixed-revisions && same "$tmp/ref" "$tmp/mixed" "resume with --allow-mixed-revisions"
grep -q '"code_revision": "mixed"' "$tmp/mixed/manifest.json" || { echo "FAIL mixed revisions not recorded"; fail=1; }
sweep --out "$tmp/s1" --shard 1/2 && sweep --out "$tmp/s2" --shard 2/2
cp -r "$tmp/s2" "$tmp/s2-other"; sed -i 's/"code_revision": "[^"]*"/"code_revision": "0123456789ab"/' "$tmp/s2-other/manifest.json"
expect "merge across revisions" 2 "code_revision" "--allow-mixed-revisions" -- "$bin" merge "$tmp/s1" "$tmp/s2-other" --out "$tmp/m-mixed" --quiet
[ -e "$tmp/m-mixed" ] && { echo "FAIL the refused merge created its --out"; fail=1; }
"$bin" merge "$tmp/s1" "$tmp/s2-other" --out "$tmp/m-mixed" --quiet --allow-mixed-revisions || { echo "FAIL merge with --allow-mixed-revisions"; fail=1; }

# Forged shard fields: refused (exit 2, manifest.json and 'shard' named), nothing written.
for v in '[5, 2]' '[2, 1]' '[1, -1]' '[1, 2000000000]' '[0, 2]' '"1/2"' '[1.5, 2]' '[1]'; do
  cp -r "$tmp/s2" "$tmp/forged"
  python3 - "$tmp/forged/manifest.json" "$v" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["shard"] = json.loads(sys.argv[2]); json.dump(m, open(sys.argv[1], "w"))
PY
  expect "shard = $v" 2 "manifest.json" "key 'shard" -- "$bin" merge "$tmp/s1" "$tmp/forged" --out "$tmp/m-forged" --quiet
  [ -e "$tmp/m-forged" ] && { echo "FAIL merge with shard $v created its --out"; fail=1; rm -rf "$tmp/m-forged"; }
  rm -rf "$tmp/forged"
done

# Bad rows: a merge or a resume names the file and the line, writes nothing.
cp -r "$tmp/s2" "$tmp/badline"; plain "$tmp/badline"; sed -i '2s/.*/{"cell": tor/' "$tmp/badline/trials.jsonl"
expect "merge of an unparsable row" 2 "trials.jsonl line 2" "cannot parse JSON" -- "$bin" merge "$tmp/s1" "$tmp/badline" --out "$tmp/m-bad" --quiet
cp -r "$tmp/s2" "$tmp/cut"; plain "$tmp/cut"; truncate -s -10 "$tmp/cut/trials.jsonl"
expect "merge of a cut-short trials.jsonl" 2 "trials.jsonl line 16" "cut short" -- "$bin" merge "$tmp/s1" "$tmp/cut" --out "$tmp/m-bad" --quiet
cp -r "$tmp/s2" "$tmp/typed"; plain "$tmp/typed"
python3 - "$tmp/typed/trials.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]; rows[0]["success"] = "yes"
open(sys.argv[1], "w").write("".join(json.dumps(r) + "\n" for r in rows))
PY
expect "merge of a row with a string success" 2 "trials.jsonl line 1" "key 'success'" -- "$bin" merge "$tmp/s1" "$tmp/typed" --out "$tmp/m-bad" --quiet
[ -e "$tmp/m-bad" ] && { echo "FAIL a refused merge created its --out"; fail=1; }
mkdir -p "$tmp/garbled"; cp "$tmp/ref/manifest.json" "$tmp/garbled/"
{ zcat "$tmp/ref/trials.jsonl.gz" | head -n 3; echo '{"cell": oops'; zcat "$tmp/ref/trials.jsonl.gz" | sed -n 5p; } > "$tmp/garbled/journal.jsonl"
expect "resume over a garbled journal line" 2 "journal.jsonl line 4" -- sweep --out "$tmp/garbled"

# Params files: upper bounds, numbers beyond double, strings for numbers.
"$bin" evaluate --config "$configs/case2.toml" --out "$tmp/ev.json" --quiet
param() {  # name, python edit of j["params"] as p
  python3 - "$tmp/ev.json" "$tmp/$1.json" "$2" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); p = j["params"]; exec(sys.argv[3]); open(sys.argv[2], "w").write(json.dumps(j))
PY
}
param ts101 'p["ts"] = 101'; param hugeA 'p["A1"] = 1e300'; param strk 'p["k"] = "2"'
printf '{"params": {"ts": 1e999}}' > "$tmp/inf.json"
expect "params ts = 101" 2 "ts101.json" "key 'params.ts'" "(0, 100]" -- "$bin" evaluate --config "$configs/case2.toml" --params "$tmp/ts101.json" --out "$tmp/o.json"
expect "params A1 = 1e300" 2 "key 'params.A1'" -- "$bin" evaluate --config "$configs/case2.toml" --params "$tmp/hugeA.json" --out "$tmp/o.json"
expect "params k a string" 2 "key 'params.k'" -- "$bin" evaluate --config "$configs/case2.toml" --params "$tmp/strk.json" --out "$tmp/o.json"
expect "params 1e999" 2 "inf.json" "cannot parse JSON" -- "$bin" evaluate --config "$configs/case2.toml" --params "$tmp/inf.json" --out "$tmp/o.json"
[ -e "$tmp/o.json" ] && { echo "FAIL a refused evaluate wrote its --out"; fail=1; }

# A simulation beyond 1e6 control samples (rate x time) is refused before it allocates.
expect "simulate --rate 1e6" 2 "--rate" "<= 1e6" -- "$bin" simulate --config "$configs/case2.toml" --rate 1e6 --quiet

# A case whose name holds '/', and two case files of one name: refused before any trial.
mkdir -p "$tmp/cfg"; sed 's/^name = .*/name = "case\/2"/' "$configs/case2.toml" > "$tmp/cfg/slash.toml"
cp "$configs/case2.toml" "$tmp/cfg/a.toml"; cp "$configs/case2.toml" "$tmp/cfg/b.toml"
for c in slash twin; do
  cases='["slash.toml"]'; [ $c = twin ] && cases='["a.toml", "b.toml"]'
  sed "s|^cases = .*|cases = $cases|" "$smoke" > "$tmp/cfg/$c-sweep.toml"
  expect "sweep with cases $cases" 2 "key 'sweep.cases[" -- "$bin" sweep --config "$tmp/cfg/$c-sweep.toml" --out "$tmp/o-$c" --quiet
  [ -e "$tmp/o-$c" ] && { echo "FAIL refused sweep created its --out"; fail=1; }
done

[ $fail -eq 0 ] && echo "ok: hardening (seed, --out, lock, write failures, revisions, shards, rows, params, ids)"
exit $fail
