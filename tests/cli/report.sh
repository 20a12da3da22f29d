#!/usr/bin/env bash
# swingup report: one self-contained HTML file holding every section, with inline SVG
# figures from gnuplot and no external references; the trend section flags a cell
# whose success rate moved beyond its interval.
set -eu
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/a" --threads 2 --quiet
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/b" --threads 2 --seed 3 --quiet
# A baseline in which one cell that failed tonight succeeded every time: the report
# must flag it (and only it) as worse.
python3 - "$tmp/a/summary.json" "$tmp/b/summary.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); p = sys.argv[2]; s = json.load(open(p))
i = next(k for k, c in enumerate(a["cells"]) if c["successes"] == 0)
c = s["cells"][i]; c["successes"] = c["trials"]; c["success_rate"] = 1.0; c["ci95"] = [0.51, 1.0]
json.dump(s, open(p, "w"))
PY
"$bin" roa --config "$configs/case2.toml" --samples 10 --threads 2 --out "$tmp/a/roa.json" --quiet
"$bin" report "$tmp/a" --baseline "$tmp/b" --out "$tmp/r.html" --quiet
python3 - "$tmp/r.html" <<'PY'
import re, sys
h = open(sys.argv[1]).read()
for sec in ("about", "trend", "success", "distributions", "roa", "smc-vs-nftsmc", "examples", "cells", "config"):
    assert f"<h2 id='{sec}'" in h, f"missing section {sec}"
svgs = re.findall(r"<svg", h)
assert len(svgs) >= 10, f"only {len(svgs)} figures"
assert "gnuplot_canvas" in h, "figures not from gnuplot"
assert not re.search(r"(src|href)=['\"]https?:", h), "external reference"
assert "<script" not in h
assert "<h2 id='sensing'" not in h, "a sensing section without sensing"
assert h.count("class='moved'") == 1, "the moved cell is not flagged exactly once"
assert "WORSE" in h
assert "Recovered with 95 % confidence up to" in h, "no region-of-attraction estimate"
assert "git revision" in h and "seed" in h and "machine" in h
print(f"ok: report with {len(svgs)} figures, {len(h)} bytes")
PY
