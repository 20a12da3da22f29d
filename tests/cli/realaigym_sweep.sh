#!/usr/bin/env bash
# The RealAIGym protocol as a sweep (docs/realaigym.md, 'As a sweep'), on a coarse grid of
# the acrobot's EKF config: its rows are `swingup realaigym`'s runs, run for run; 1 and 2
# threads, a resume after a kill, shards merged and (when built with it) MPI give the same
# bytes; the report shows the scores of `swingup realaigym` beside the leaderboard.
set -u
bin=$1 cfgs=$2 mpiexec=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
cfg=$tmp/coarse.toml
# Five values per grid, four repetitions, eight pulse runs: 108 runs; paths made absolute.
sed "s/, 21\]/, 5]/; s/^repetitions = .*/repetitions = 4/; s/^runs = .*/runs = 8/; s|\"\.\./|\"$cfgs/../|; s|\"leaderboards/|\"$cfgs/leaderboards/|" \
  "$cfgs/acrobot-v2-ekf.toml" > "$cfg"
. "$(dirname "$0")/sweep_equivalence.sh"
sweep_equivalence "$bin" "$cfg" "$tmp" 5 3 0.15 "$mpiexec" || exit 1
"$bin" realaigym --config "$cfg" --out "$tmp/protocol.json" --seed 5 --threads 2 --quiet || { echo "FAIL: swingup realaigym"; fail=1; }
"$bin" report "$tmp/one" --out "$tmp/one/report.html" --quiet || { echo "FAIL: the report"; fail=1; }
python3 - "$tmp/one" "$tmp/protocol.json" <<'PY' || fail=1
import gzip, json, re, sys
d, protocol = sys.argv[1], json.load(open(sys.argv[2]))
m = json.load(open(d + "/manifest.json"))
order = {c["id"]: i for i, c in enumerate(m["cells"])}
rows = sorted((json.loads(l) for l in gzip.open(d + "/trials.jsonl.gz", "rt")), key=lambda r: (order[r["cell"]], r["trial"]))
runs = [ok for cat in ("model", "velocity_noise", "torque_noise", "response", "delay", "perturbation")
        for level in protocol["successes"][cat] for ok in level]
assert len(rows) == len(runs) == 108, (len(rows), len(runs))
assert [r["success"] for r in rows] == runs, "the sweep's rows are not the protocol's runs"
trials = {c["id"]: c.get("trials") for c in m["cells"]}
assert trials["perturbation"] == 8 and trials["velocity_noise/0"] == 4 and trials["model/m2/4"] == 1, trials
assert 0 < sum(runs) < len(runs), "every run alike: the check could not fail"
t = open(d + "/report.html").read()
ids = re.findall(r"<h2 id='([a-z-]+)'", t)
assert ids[:2] == ["scores", "grids"], ids
ours = re.search(r"swingup: [^<]*</td>((?:<td>[^<]*</td>){7})", t)
cells = re.findall(r"<td>([^<]*)</td>", ours.group(1))
assert abs(float(cells[-1]) - protocol["scores"]["overall"]) < 5e-4, (cells, protocol["scores"])
assert "History SAC" in t and "class='warning'" not in t
print("ok   %d rows = the protocol's runs (%d successes); report overall %s" % (len(rows), sum(runs), cells[-1]))
PY
[ $fail -eq 0 ] && echo "ok: the RealAIGym protocol as a sweep: threads, resume, shards$([ -n "$mpiexec" ] && echo ", MPI") and its report agree"
exit $fail
