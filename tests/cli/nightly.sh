#!/usr/bin/env bash
# scripts/nightly.sh end to end on a small sweep (tests/data/nightly_small.toml): the
# sweep, the region of attraction, the real benchmark binary with repetitions (a fast
# filter that keeps BM_Stepper_ArkodeFixed, whose zero counter's coefficient of variation
# Google Benchmark writes as NaN), the night's report and the index, exit 0. Then a
# second night against the first (the first renamed to an earlier date): its report
# opens on what changed, cells and benchmarks.
#   nightly.sh REPO BUILD_DIR
set -eu
repo=$1
export SWINGUP_BUILD_DIR=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
nights=$tmp/nightly
night() {
  bash "$repo/scripts/nightly.sh" --no-build --config "$repo/tests/data/nightly_small.toml" --nights "$nights" \
    --threads 2 --roa-samples 10 --bench-repetitions 2 --bench-min-time 0.01 \
    --bench-filter 'BM_Stepper_ArkodeFixed/1$|BM_Stepper_Rk4/1$' >"$tmp/out" 2>&1 || {
    echo "FAIL: scripts/nightly.sh exit $?"; cat "$tmp/out"; exit 1; }
}
night
today=$(date -u +%Y-%m-%d)
for f in summary.json roa.json bench.json report.html; do
  [ -s "$nights/$today/$f" ] || { echo "FAIL: the night has no $f"; cat "$tmp/out"; exit 1; }
done
[ -s "$nights/index.html" ] || { echo "FAIL: no index.html"; exit 1; }
grep -q 'NaN' "$nights/$today/bench.json" ||
  { echo "FAIL: this Google Benchmark wrote no NaN: the test no longer covers the NaN of a zero counter"; exit 1; }
for page in "$nights/$today/report.html" "$nights/index.html"; do
  grep -q "are missing from this section" "$page" && { echo "FAIL: $page lost the benchmarks"; exit 1; }
  grep -q "<code>BM_Stepper_ArkodeFixed/1</code>" "$page" || { echo "FAIL: $page has no benchmark rows"; exit 1; }
done
# A second night: the first becomes an earlier date, today's is run afresh against it.
mv "$nights/$today" "$nights/2000-01-01"
night
python3 - "$nights/$today/report.html" <<'PY'
import sys
h = open(sys.argv[1]).read()
glance = h[h.index("<h2 id='glance'"):h.index("<h2", h.index("<h2 id='glance'") + 5)]
assert h.index("<h2 id='glance'") < h.index("<h2 id='about'"), "the first section is not 'At a glance'"
assert "/2000-01-01</code>: 0 cells moved beyond their 95 % intervals" in glance, "no comparison with the previous night"
assert "against 2000-01-01:" in glance and "slowed" in glance, "no benchmark comparison at a glance"
print("ok: the second night's report opens on what changed")
PY
echo "ok: scripts/nightly.sh ends in a report and an index, twice"
