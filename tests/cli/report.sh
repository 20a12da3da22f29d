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
python3 - "$tmp/r.html" "$tmp/a/summary.json" <<'PY'
import json, re, sys
h = open(sys.argv[1]).read()
for sec in ("glance", "about", "trend", "success", "distributions", "roa", "smc-vs-nftsmc", "examples", "cells", "config"):
    assert f"<h2 id='{sec}'" in h, f"missing section {sec}"
svgs = re.findall(r"<svg", h)
assert len(svgs) >= 10, f"only {len(svgs)} figures"
assert "gnuplot_canvas" in h, "figures not from gnuplot"
assert not re.search(r"(src|href)=['\"]https?:", h), "external reference"
assert "<script" not in h
assert "<h2 id='sensing'" not in h, "a sensing section without sensing"
def section(sec):
    at = h.index(f"<h2 id='{sec}'")
    return h[at:h.index("<h2", at + 5)]
# The moved cell: at a glance, the first section, and in the trend section, once each.
assert h.index("<h2 id='glance'") < h.index("<h2 id='about'"), "the report does not open at a glance"
assert section("glance").count("class='moved'") == 1, "the moved cell is not at a glance exactly once"
assert ": 1 cell moved beyond its 95 % interval" in section("glance"), "the glance does not count it"
assert section("trend").count("class='moved'") == 1, "the moved cell is not flagged exactly once in the trend"
assert h.count("class='moved'") == 2
# Every case and pipeline at a glance, level by level, and the verdict on them.
glance = section("glance")
cells = json.load(open(sys.argv[2]))["cells"]
assert glance.count("<tr><td>") == len({(c["case"], c["pipeline"], c["scenario"]) for c in cells}), \
    "not one glance row per case, pipeline and scenario"
assert "Most robust: " in glance or "No case and pipeline stabilised 95 %" in glance, "no verdict at a glance"
assert "WORSE" in h
assert "Recovered with 95 % confidence up to" in h, "no region-of-attraction estimate"
assert "git revision" in h and "seed" in h and "machine" in h
print(f"ok: report with {len(svgs)} figures, {len(h)} bytes")
PY

# A sweep whose config was named relative to where it ran, reported from another
# directory: the report reloads the config by the absolute path run.json records (its
# example runs and sensing panels are there); without that record it cannot, and says so.
root=$(cd "$configs/.." && pwd)
(cd "$root" && "$bin" sweep --config tests/data/sensing-sweep.toml --out "$tmp/rel" --threads 2 --quiet)
(cd "$tmp" && "$bin" report rel --out "$tmp/rel.html" --quiet)
python3 - "$tmp/rel/run.json" > "$tmp/rel/run.stripped" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); del r["config_file"]; print(json.dumps(r))
PY
mv "$tmp/rel/run.stripped" "$tmp/rel/run.json"
(cd "$tmp" && "$bin" report rel --out "$tmp/rel-old.html" --quiet)
python3 - "$tmp/rel.html" "$tmp/rel-old.html" <<'PY'
import sys
h, old = (open(p).read() for p in sys.argv[1:3])
assert "could not be reloaded" not in h, "the config was not found by its recorded path"
assert "<h2 id='examples'" in h and "Example runs skipped" not in h, "no example runs"
assert h.count("<figure") > old.count("<figure"), "the reloaded config adds no figures"
assert "could not be reloaded" in old and "Example runs skipped" in old, "a config that cannot be reloaded goes unsaid"
print(f"ok: reloaded from elsewhere ({h.count('<figure')} figures; {old.count('<figure')} without the config)")
PY
