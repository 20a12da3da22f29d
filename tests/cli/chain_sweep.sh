#!/usr/bin/env bash
# Chain sweeps through the program (docs/plants.md, 'Sweeps'): 1 and 2 threads, a resume
# after a kill, and shards merged all give the same bytes; the report draws one angle panel
# per joint per case and pipeline, and leaves out what is the APP's alone (the region of
# attraction, SMC against NFTSMC); bad input is exit 2 and writes nothing; under MPI (when
# built with it) the files equal a one-process run's.
set -u
bin=$1 data=$2 mpiexec=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
cfg=$data/chain_sweep.toml
. "$(dirname "$0")/sweep_equivalence.sh"
sweep_equivalence "$bin" "$cfg" "$tmp" 3 2 0.5 "$mpiexec" || exit 1
python3 - "$tmp/one" <<'PY' || fail=1
import gzip, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert s["config"]["kind"] == "chain"
cells = {c["id"]: c for c in s["cells"]}
rows = [json.loads(l) for l in gzip.open(d + "/trials.jsonl.gz", "rt")]
assert len(rows) == 6 * len(cells), (len(rows), len(cells))
for plant in ("acrobot-ideal", "pendubot-ideal"):
    for p in ("tvlqr", "feedforward"):
        assert cells[p + "/" + plant + "/mass/0/none"]["success_rate"] == 1.0, (p, plant)
# Feedback earns its keep: over every perturbed cell the TVLQR stabilises more trials.
ok = {p: sum(c["successes"] for c in s["cells"] if c["pipeline"] == p and c["level"] > 0) for p in ("tvlqr", "feedforward")}
assert ok["tvlqr"] > ok["feedforward"], ok
print("ok   summary: %d cells; perturbed successes tvlqr %d, feedforward %d" % (len(cells), ok["tvlqr"], ok["feedforward"]))
PY
"$bin" report "$tmp/one" --out "$tmp/one/report.html" --quiet || { echo "FAIL: the report"; fail=1; }
python3 - "$tmp/one/report.html" <<'PY' || fail=1
import re, sys
t = open(sys.argv[1]).read()
ids = re.findall(r"<h2 id='([a-z-]+)'", t)
assert "examples" in ids and "pipelines-side-by-side" in ids, ids
assert "roa" not in ids and "smc-vs-nftsmc" not in ids, ids
ex = t[t.index("<h2 id='examples'"):t.index("<h2 id='cells'")]
angles = ex.count("data-y='angle'")
assert angles == 2 * 2 * 2, angles  # 2 cases x 2 pipelines x 2 joints
assert "class='warning'" not in t, "the report warns"
print("ok   report: sections %s; %d angle panels" % (", ".join(ids), angles))
PY
# [[sensing]] entries and the rate limit: thread-independent, and the EKF's estimation
# errors reach the summary and the report.
scfg=$data/chain_sensing.toml
"$bin" sweep --config "$scfg" --out "$tmp/sense1" --seed 3 --threads 1 --quiet || { echo "FAIL: the sensing sweep"; fail=1; }
"$bin" sweep --config "$scfg" --out "$tmp/sense2" --seed 3 --threads 2 --quiet || { echo "FAIL: the sensing sweep (2 threads)"; fail=1; }
same "sensing, 1 against 2 threads" "$tmp/sense1" "$tmp/sense2"
"$bin" report "$tmp/sense1" --out "$tmp/sense1/report.html" --quiet || { echo "FAIL: the sensing sweep's report"; fail=1; }
python3 - "$tmp/sense1" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
cells = {c["id"]: c for c in s["cells"]}
for plant in ("acrobot-ideal", "pendubot-ideal"):
    ideal, ekf = cells["tvlqr/%s@ideal/mass/0/none" % plant], cells["tvlqr/%s@ekf/mass/0/none" % plant]
    assert ideal["metrics"]["estimation_error_max_dq"]["n"] == 0, plant  # no sensing, no estimate
    e = ekf["metrics"]["estimation_error_max_dq"]
    assert e["n"] == 6 and 0 < e["p50"] < 1.0, (plant, e)
    assert ekf["success_rate"] == 1.0, plant
r = open(sys.argv[1] + "/report.html").read()
assert "acrobot-ideal@ekf" in r and "class='warning'" not in r
print("ok   sensing: 4 cases; EKF velocity errors reach the summary and the report")
PY
# Bad input: exit 2, the file and the key named, no directory written.
printf '[sweep]\ntrials = 2\nlevels = [0, 10]\n[[case]]\nplant = "%s"\nnominal = "%s"\n[perturbations]\ncom = 0.5\n' \
  "$data/../../configs/plants/pendubot-ideal.toml" "$data/../../configs/nominals/pendubot-ideal.json" > "$tmp/bad.toml"
"$bin" sweep --config "$tmp/bad.toml" --out "$tmp/bad" --quiet 2>"$tmp/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "perturbations.com" "$tmp/err" && [ ! -e "$tmp/bad" ]; then echo "ok   refused: $(cat "$tmp/err")"
else echo "FAIL: a com beyond its link: exit $rc, $(cat "$tmp/err")"; fail=1; fi
[ $fail -eq 0 ] && echo "ok: chain sweeps are thread-, resume-, shard- and rank-independent; the report is the chain's"
exit $fail
