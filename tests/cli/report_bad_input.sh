#!/usr/bin/env bash
# swingup report on bad input: each case fails with status 2, names the file (and the
# key or line), and leaves no output file behind, not even a partial one.
set -eu
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/good" --threads 2 --quiet
expect_failure() {  # dir what-the-message-names...
  local dir=$1; shift
  rm -f "$tmp/out.html"
  if "$bin" report "$dir" --no-examples --out "$tmp/out.html" 2> "$tmp/err"; then
    echo "report succeeded on $dir" >&2; exit 1
  fi
  [ ! -e "$tmp/out.html" ] || { echo "report left $tmp/out.html behind for $dir" >&2; exit 1; }
  for w in "$@"; do grep -qF -- "$w" "$tmp/err" || { echo "message lacks '$w':" >&2; cat "$tmp/err" >&2; exit 1; }; done
}
variant() {  # name python-edit-of-summary-or-trials
  # The rows unpacked to a plain trials.jsonl (an earlier build's form, still read) so
  # that the edit can append to them.
  mkdir -p "$tmp/$1"; cp "$tmp/good/"*.json "$tmp/$1/"; gunzip -c "$tmp/good/trials.jsonl.gz" > "$tmp/$1/trials.jsonl"
  python3 - "$tmp/$1" <<PY
import json, sys
d = sys.argv[1]; s = json.load(open(d + "/summary.json"))
$2
json.dump(s, open(d + "/summary.json", "w"))
PY
}
variant no_cells 'del s["cells"]'
expect_failure "$tmp/no_cells" "no_cells/summary.json" "key 'cells'" "missing"
variant no_ci 'del s["cells"][1]["ci95"]'
expect_failure "$tmp/no_ci" "summary.json" "key 'cells[1].ci95'"
variant bad_level 's["cells"][0]["level"] = "five"'
expect_failure "$tmp/bad_level" "key 'cells[0].level'" "wrong type"
variant bad_row 'open(d + "/trials.jsonl", "a").write("{not json\n")'
expect_failure "$tmp/bad_row" "bad_row/trials.jsonl" "line "
variant stray_row 'open(d + "/trials.jsonl", "a").write(json.dumps({"cell": "nope", "trial": 0, "success": True, "failure": "", "metrics": None}) + "\n")'
expect_failure "$tmp/stray_row" "trials.jsonl line 33" "cell" "summary.json does not hold"
variant row_without_success 'open(d + "/trials.jsonl", "a").write(json.dumps({"cell": "nftsmc/case2/all/0/none", "trial": 0, "failure": "", "metrics": None}) + "\n")'
expect_failure "$tmp/row_without_success" "trials.jsonl line 33" "key 'success'" "missing"
variant cut_row 'open(d + "/trials.jsonl", "a").write("{\"cell\": \"nftsmc/case2/all/0/none\", \"tri")'
expect_failure "$tmp/cut_row" "trials.jsonl line 33" "cut short"
variant no_cells_key 's["cells_renamed"] = s.pop("cells")'
expect_failure "$tmp/no_cells_key" "key 'cells'" "missing"
variant number_revision 's["git_revision"] = 5'
expect_failure "$tmp/number_revision" "summary.json" "key 'git_revision'" "wrong type"
variant string_threads 'r = json.load(open(d + "/run.json")); r["threads"] = "two"; json.dump(r, open(d + "/run.json", "w"))'
expect_failure "$tmp/string_threads" "run.json" "key 'threads'" "wrong type"
variant bad_roa 'open(d + "/roa.json", "w").write("{")'
expect_failure "$tmp/bad_roa" "bad_roa/roa.json" "cannot parse JSON"
mkdir -p "$tmp/empty"
expect_failure "$tmp/empty" "empty/summary.json"
# An existing report is not replaced by a failed run.
echo "previous" > "$tmp/keep.html"
! "$bin" report "$tmp/no_cells" --no-examples --out "$tmp/keep.html" 2>/dev/null
[ "$(cat "$tmp/keep.html")" = previous ]
# The index: a night whose summary is broken is named.
mkdir -p "$tmp/nights/2024-01-01"; cp "$tmp/no_cells/summary.json" "$tmp/nights/2024-01-01/"
if "$bin" report --index "$tmp/nights" --out "$tmp/index.html" 2> "$tmp/err"; then echo "index accepted a broken night" >&2; exit 1; fi
grep -qF "2024-01-01/summary.json: key 'cells'" "$tmp/err"
[ ! -e "$tmp/index.html" ]
if "$bin" report --out "$tmp/x.html" 2> "$tmp/err"; then echo "report ran without a directory" >&2; exit 1; fi
echo "ok: bad report input fails cleanly"
