#!/usr/bin/env bash
# The report and the nightly index as a browser shows them: headless Chromium renders
# each page (with a probe script that records whether every figure was drawn), and
# report_page_check.py checks the rendered DOM: finite, sensible axis ranges in every
# figure (angles, rates, torques against the actuator limit, benchmark times) and no broken links,
# anchors or images. A page doctored to hold a broken figure and a dead link must fail
# the same check. A screenshot of each page is kept when SWINGUP_SCREENSHOTS names a
# directory.
#   report_browser.sh SWINGUP CONFIGS CHROMIUM
set -eu
bin=$1 configs=$2 chromium=$3
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
limit=300
# Every pipeline, numeric level order that string order would break (2 < 10), both
# scenarios, and a case with an actuator limit next to one without.
printf 'include = "%s"\n[case]\nname = "case2-unlimited"\n[actuator]\ntorque_limit = 0.0\n' \
  "$configs/case2.toml" > "$tmp/unlimited.toml"
printf 'include = "%s"\n[case]\nname = "case2-limited"\n[actuator]\ntorque_limit = %s\n' \
  "$configs/case2.toml" "$limit" > "$tmp/limited.toml"
cat > "$tmp/sweep.toml" <<TOML
[sweep]
name = "browser"
cases = ["unlimited.toml", "limited.toml"]
pipelines = ["nftsmc", "smc", "tvlqr"]
levels = [0, 2, 10]
trials = 3
mode = "joint"
distribution = "uniform"
[perturbations]
mass = 1.0
inertia = 1.0
initial_error = 0.05
[[scenario]]
name = "none"
[[scenario]]
name = "step"
[[scenario.step]]
joint = 1
amplitude = [0.4, 0.6]
onset = [0.8, 1.2]
duration = [0.8, 1.2]
TOML
nights=$tmp/nightly
mkdir -p "$nights"
"$bin" sweep --config "$tmp/sweep.toml" --out "$nights/2024-01-01" --threads 2 --quiet
"$bin" roa --config "$configs/case2.toml" --samples 10 --threads 2 --out "$nights/2024-01-01/roa.json" --quiet
# Synthetic benchmarks: the report's trend has one night, the index's two, the second slower.
python3 "$here/bench_json.py" "$nights/2024-01-01/bench.json" --seed 1
"$bin" report "$nights/2024-01-01" --out "$nights/2024-01-01/report.html" --quiet
# A second night (same results, another date) and an unfinished third, for the index.
mkdir -p "$nights/2024-01-02" "$nights/2024-01-03"
cp "$nights/2024-01-01/summary.json" "$nights/2024-01-02/"
python3 "$here/bench_json.py" "$nights/2024-01-02/bench.json" --seed 2 --scale BM_B=1.3
"$bin" report --index "$nights" --out "$nights/index.html" --quiet

# Chromium runs the probe in a copy of the page, then prints the DOM it ended with.
render() {  # page -> dom file
  local page=$1 dom=$2 probe=${1%.html}.probe.html
  python3 -c 'import sys; p = open(sys.argv[1]).read(); js = open(sys.argv[2]).read()
open(sys.argv[3], "w").write(p.replace("</body>", "<script>" + js + "</script></body>"))' "$page" "$here/report_probe.js" "$probe"
  "$chromium" --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/profile" --virtual-time-budget=5000 \
    --dump-dom "file://$probe" > "$dom" 2> "$tmp/chromium.log" || { cat "$tmp/chromium.log" >&2; return 1; }
  if [ -n "${SWINGUP_SCREENSHOTS:-}" ]; then
    mkdir -p "$SWINGUP_SCREENSHOTS"
    "$chromium" --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/profile" --hide-scrollbars \
      --window-size=1400,4000 --screenshot="$SWINGUP_SCREENSHOTS/$(basename "${page%.html}").png" "file://$page" \
      2>> "$tmp/chromium.log" >/dev/null
  fi
}
render "$nights/2024-01-01/report.html" "$tmp/report.dom"
python3 "$here/report_page_check.py" "$tmp/report.dom" "$nights/2024-01-01" --limit "$limit" --min-figures 20
render "$nights/index.html" "$tmp/index.dom"
python3 "$here/report_page_check.py" "$tmp/index.dom" "$nights" --min-figures 4
grep -q "2024-01-02/report.html" "$tmp/index.dom" && { echo "index links a report that does not exist" >&2; exit 1; }
grep -q "2024-01-01/report.html" "$tmp/index.dom"

# The check must catch what it is for: an angle axis running to 9e27 (the terminal
# correction drawn past t_s) and a link to a file that is not there.
python3 - "$nights/2024-01-01/report.html" "$tmp/broken.html" <<'PY'
import re, sys
h = open(sys.argv[1]).read()
at = h.index("data-y='angle'")
tick = re.compile(r"(text-anchor=\"end\"[^>]*>\s*<text><tspan[^>]*>)\s*[-0-9.e+]+(</tspan>)")
m = tick.search(h, at)
assert m, "no y tick label found after the first angle figure"
h = h[:m.start()] + m.group(1) + "9e+27" + m.group(2) + h[m.end():]
h = h.replace("</body>", "<p><a href='missing.html'>x</a></p></body>")
open(sys.argv[2], "w").write(h)
PY
render "$tmp/broken.html" "$tmp/broken.dom"
if python3 "$here/report_page_check.py" "$tmp/broken.dom" "$tmp" > "$tmp/broken.out"; then
  echo "the check passed a page with a broken figure and a dead link" >&2; exit 1
fi
grep -q "angle axis runs to 9e+27" "$tmp/broken.out"
grep -q "missing file missing.html" "$tmp/broken.out"
echo "ok: report and index render in Chromium with sensible axes and no broken references"
