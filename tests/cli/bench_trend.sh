#!/usr/bin/env bash
# The benchmark trend of the nightly pages, on synthetic nights (no benchmark runs):
# the index and a night's report flag the night of a slow-down, skip a night without
# bench.json, honour --bench-nights; a damaged bench.json leaves its night out, and the
# page, still written, names the file and the key; Google Benchmark's NaN is read.
#   bench_trend.sh SWINGUP CONFIGS
set -eu
bin=$1 configs=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=$tmp/nightly
mkdir -p "$n/2024-03-01" "$n/2024-03-02" "$n/2024-03-03" "$n/2024-03-05"
"$bin" sweep --config "$configs/smoke.toml" --out "$n/2024-03-04" --threads 2 --quiet
python3 "$here/bench_json.py" "$n/2024-03-01/bench.json" --seed 1
# 2024-03-02 ran no benchmarks (nightly.sh --no-bench).
python3 "$here/bench_json.py" "$n/2024-03-03/bench.json" --seed 2
python3 "$here/bench_json.py" "$n/2024-03-04/bench.json" --seed 3 --scale BM_B=1.2
python3 "$here/bench_json.py" "$n/2024-03-05/bench.json" --seed 4 --scale BM_B=1.2
"$bin" report "$n/2024-03-04" --no-examples --out "$tmp/night.html" --quiet
"$bin" report --index "$n" --out "$tmp/index.html" --quiet
"$bin" report --index "$n" --bench-nights 2 --out "$tmp/index2.html" --quiet
python3 - "$tmp" <<'PY'
import re, sys
d = sys.argv[1]
def section(page):
    h = open(f"{d}/{page}").read()
    assert "<h2 id='benchmarks'" in h, f"{page}: no Benchmarks section"
    s = h[h.index("<h2 id='benchmarks'"):]
    s = s[:s.index("<h2", 5)] if "<h2" in s[5:] else s
    return s[:s.index("<div class='row'>")] + s[s.index("<div class='row'>"):].count("<figure") * "<figure"  # text and figure count; the axes tick every day
def row(s, name):
    m = re.search(r"<tr[^>]*><td><code>" + name + r"</code>.*?</tr>", s)
    assert m, f"no row for {name}"
    return m.group(0)
idx, night, two = section("index.html"), section("night.html"), section("index2.html")
assert "2024-03-05 against 2024-03-04: 0 slow-downs" in idx, "index headline"
assert "4 nights with a <code>bench.json</code>" in idx and "2024-03-02" not in idx, "the night without bench.json"
assert "<td>2024-03-04</td></tr>" in row(idx, "BM_B"), "index: BM_B's slow-down night not listed"
for b in ("BM_A", "BM_C"):
    assert "<td>none</td></tr>" in row(idx, b), f"index: {b} flagged"
assert idx.count("<figure") == 3, f"index: {idx.count('<figure')} figures, expected one per benchmark"
assert "2024-03-04 against 2024-03-03: 1 slow-down<" in night, "night report headline"
assert "class='moved'" in row(night, "BM_B") and night.count("class='moved'") == 1, "night report: the flagged row"
assert "2024-03-05" not in night, "the night's report shows a later night"
assert "2 nights with a <code>bench.json</code>" in two and "<td>2024-03-04</td></tr>" in row(two, "BM_B"), "--bench-nights 2"
print("ok: index, night report and --bench-nights 2 flag 2024-03-04 for BM_B only")
PY
# A damaged bench.json costs its night's benchmarks, not the page: the page is written,
# exit 0, and the Benchmarks section names the file and the key.
expect_damaged() {  # what-to-corrupt python-edit key
  cp "$n/2024-03-05/bench.json" "$tmp/keep.json"
  python3 -c "import json, sys; j = json.load(open(sys.argv[1])); $2; json.dump(j, open(sys.argv[1], 'w'))" "$n/2024-03-05/bench.json"
  rm -f "$tmp/bad.html"
  rc=0; "$bin" report --index "$n" --out "$tmp/bad.html" --quiet 2> "$tmp/err" || rc=$?
  [ $rc -eq 0 ] || { echo "FAIL: exit $rc on $1"; cat "$tmp/err"; exit 1; }
  { grep -qF "The benchmarks of 2024-03-05 are missing from this section" "$tmp/bad.html" &&
    grep -qF "2024-03-05/bench.json: key '$3'" "$tmp/bad.html"; } ||
    { echo "FAIL: $1: the page does not say why 2024-03-05's benchmarks are missing (key $3)"; exit 1; }
  grep -qF "2024-03-04 against 2024-03-03" "$tmp/bad.html" || { echo "FAIL: $1: the other nights' trend is gone"; exit 1; }
  cp "$tmp/keep.json" "$n/2024-03-05/bench.json"
}
expect_damaged "a string time" 'j["benchmarks"][2]["real_time"] = "fast"' "benchmarks[2].real_time"
expect_damaged "no run_type" 'del j["benchmarks"][0]["run_type"]' "benchmarks[0].run_type"
expect_damaged "no benchmarks" 'del j["benchmarks"]' "benchmarks"
head -c 300 "$n/2024-03-05/bench.json" > "$n/2024-03-05/cut" && mv "$n/2024-03-05/cut" "$n/2024-03-05/bench.json"
rc=0; "$bin" report --index "$n" --out "$tmp/bad.html" --quiet 2> "$tmp/err" || rc=$?
[ $rc -eq 0 ] && grep -qF "The benchmarks of 2024-03-05 are missing" "$tmp/bad.html" ||
  { echo "FAIL: a cut-short bench.json (exit $rc)"; cat "$tmp/err"; exit 1; }
# Google Benchmark's NaN (the cv of a counter that is 0 in every repetition) is read.
python3 "$here/bench_json.py" "$n/2024-03-05/bench.json" --seed 4 --scale BM_B=1.2
python3 - "$n/2024-03-05/bench.json" <<'PY'
import sys
p = sys.argv[1]
t = open(p).read().replace('"run_type": "aggregate"', '"run_type": "aggregate", "max_diff_vs_rk4": NaN', 1)
assert "NaN" in t, "the synthetic file has no aggregate row to put a NaN in"
open(p, "w").write(t)
PY
"$bin" report --index "$n" --out "$tmp/nan.html" --quiet
grep -qF "The benchmarks of" "$tmp/nan.html" && { echo "FAIL: a NaN counter made a night's benchmarks missing"; exit 1; }
# A bad file older than the nights shown is never read.
rm "$n/2024-03-05/bench.json"
echo '{' > "$n/2024-03-01/bench.json"
"$bin" report --index "$n" --bench-nights 1 --out "$tmp/old.html" --quiet
grep -qF "The benchmarks of 2024-03-01" "$tmp/old.html" && { echo "FAIL: a night not shown was read"; exit 1; }
echo "ok: damaged bench.json files cost their night's benchmarks and name the file and the key; NaN counters are read"
