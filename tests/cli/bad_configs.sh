#!/usr/bin/env bash
# Every config in DIR must be refused by `swingup evaluate`: exit code 2, a message
# naming the file and a key, and no output file written.
set -u
bin=$1 dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
for cfg in "$dir"/*.toml; do
  out="$tmp/out.json"
  "$bin" evaluate --config "$cfg" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
  rc=$?
  msg=$(cat "$tmp/stderr")
  if [ "$rc" -ne 2 ]; then echo "FAIL $cfg: exit code $rc, expected 2"; fail=1; fi
  if [ -e "$out" ] || ls "$tmp"/out.json.tmp.* >/dev/null 2>&1; then echo "FAIL $cfg: wrote an output file"; fail=1; fi
  case "$msg" in *"$cfg"*"key '"*) ;; *) echo "FAIL $cfg: message does not name the file and the key: $msg"; fail=1 ;; esac
  [ "$fail" -eq 0 ] && echo "ok   $(basename "$cfg"): $msg"
done
# A missing file and a missing --params file are errors of the same kind.
"$bin" evaluate --config "$tmp/none.toml" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL missing config: exit $rc"; fail=1; }
"$bin" evaluate --config "$dir/../../../configs/case2.toml" --params "$tmp/none.json" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL missing params: exit $rc"; fail=1; }
"$bin" evaluate --bogus-flag >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL unknown flag: exit $rc"; fail=1; }
exit $fail
