#!/usr/bin/env bash
# swingup plant on every shipped plant file: the model-1.1 plants and the APP balance
# (exit 0), the JSON is the documented one, the same seed gives the same numbers and
# another seed another start, bad flags and bad plant files are exit 2 naming the key.
set -eu
bin=$1 plants=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in app acrobot-ideal pendubot-ideal cart-pole; do
  "$bin" plant --config "$plants/$p.toml" --out "$tmp/$p.json" --quiet
  "$bin" plant --config "$plants/$p.toml" --out "$tmp/$p.again.json" --quiet
  cmp "$tmp/$p.json" "$tmp/$p.again.json"
  "$bin" plant --config "$plants/$p.toml" --out "$tmp/$p.seed2.json" --quiet --seed 2
  python3 - "$tmp/$p.json" "$tmp/$p.seed2.json" <<'PY'
import json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
n = a["links"]
assert a["balance"]["success"] is True, a["balance"]
assert len(a["balance"]["start"]) == 2 * n and len(a["lqr"]["K"]) == len(a["actuated"]) == 1
assert all(re < 0 for re, im in a["lqr"]["closed_loop_eigenvalues"]), a["lqr"]
assert max(re for re, im in a["lqr"]["open_loop_eigenvalues"]) > 0  # the upright is unstable
assert a["lqr"]["riccati_relative_residual"] < 1e-9
assert abs(a["energy_start"] + a["energy_goal"]) < 1e-9 * abs(a["energy_goal"])  # hanging and upright mirror
assert a["balance"]["max_torque"] <= a["balance"]["torque_limit"] + 1e-12
assert a["balance"]["start"] != b["balance"]["start"], "another seed, another start"
print(f"ok {a['plant']}: balanced, final angle error {a['balance']['final_angle_error']:.3g} rad")
PY
done
# The identified model 1.0 (Coulomb friction on both joints) defeats the plain LQR:
# exit 1, a result, not a crash.
set +e
"$bin" plant --config "$plants/acrobot.toml" --out "$tmp/acrobot.json" --quiet; rc=$?
set -e
[ $rc = 1 ] || { echo "acrobot model 1.0: exit $rc, expected 1"; exit 1; }
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['balance']['success'] is False" "$tmp/acrobot.json"
expect2() {  # expect2 PATTERN ARGS...: exit 2 and PATTERN in stderr, no output written
  local pattern=$1; shift
  set +e; "$bin" plant "$@" --out "$tmp/bad.json" --quiet 2>"$tmp/err"; local rc=$?; set -e
  [ $rc = 2 ] || { echo "exit $rc for $*"; cat "$tmp/err"; exit 1; }
  grep -q -- "$pattern" "$tmp/err" || { echo "no '$pattern' in: $(cat "$tmp/err")"; exit 1; }
  [ ! -e "$tmp/bad.json" ] || { echo "output written for $*"; exit 1; }
}
expect2 "ChainBalanceOptions.offset" --config "$plants/app.toml" --offset nan
expect2 "ChainBalanceOptions.step" --config "$plants/app.toml" --step 0
expect2 "ChainLqrWeights.input" --config "$plants/app.toml" --r -1
sed 's/^actuated = \[2\]/actuated = [3]/' "$plants/acrobot.toml" > "$tmp/three.toml"
expect2 "plant.actuated" --config "$tmp/three.toml"
sed 's/^com = .*/com = [0.2, 0.31]/' "$plants/acrobot.toml" > "$tmp/com.toml"
expect2 "plant.com\[1\]" --config "$tmp/com.toml"
# Another kind's keys and ranges (model/cart_pole.hpp), and a kind that is not one.
sed 's/^pole_com = .*/pole_com = 0.7/' "$plants/cart-pole.toml" > "$tmp/pole.toml"
expect2 "plant.pole_com" --config "$tmp/pole.toml"
sed 's/^kind = .*/kind = "cartpole"/' "$plants/cart-pole.toml" > "$tmp/kind.toml"
expect2 "plant.kind" --config "$tmp/kind.toml"
sed 's/^actuated = .*/actuated = [3]/' "$plants/cart-pole.toml" > "$tmp/act.toml"
expect2 "plant.actuated" --config "$tmp/act.toml"
echo "ok: bad flags and plant files are exit 2"
# collocate on a plant file: a verified 6 N m swing-up of the pendubot, as JSON.
"$bin" collocate --config "$plants/pendubot-ideal.toml" --out "$tmp/nominal.json" --seed 2 --quiet
python3 - "$tmp/nominal.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
x, u = d["samples"]["x"], d["samples"]["u"]
assert d["kind"] == "chain-nominal" and d["plant"] == "pendubot-ideal" and d["links"] == 2
assert len(u) == round(d["T"] * d["rate_hz"]) and len(x) == len(u) + 1 and all(len(s) == 4 for s in x)
assert d["check"]["max_defect"] <= 1e-6 and max(abs(v) for v in u) <= 6.0 + 1e-9
assert max(abs(a - b) for a, b in zip(x[0], [0, 0, 0, 0])) < 1e-12
assert max(abs(a - b) for a, b in zip(x[-1], [math.pi, 0, 0, 0])) < 1e-8
assert not d["plant_file"].startswith("/"), d["plant_file"]
print(f"ok collocate pendubot-ideal: {len(u)} samples, defect {d['check']['max_defect']:.2g}, {d['solver']['seconds']:.1f} s")
PY
set +e
"$bin" collocate --config "$plants/pendubot-ideal.toml" --out "$tmp/n2.json" --refine-only --quiet 2>"$tmp/err"; rc=$?
set -e
[ $rc = 2 ] && grep -q -- "--refine-only" "$tmp/err" || { echo "collocate --refine-only on a plant file: exit $rc"; cat "$tmp/err"; exit 1; }
set +e
"$bin" collocate --config "$plants/pendubot-ideal.toml" --out "$tmp/n3.json" --rate 100000 --quiet 2>"$tmp/err"; rc=$?
set -e
[ $rc = 2 ] && grep -q "rate_hz" "$tmp/err" && [ ! -e "$tmp/n3.json" ] || { echo "collocate --rate 100000: exit $rc"; cat "$tmp/err"; exit 1; }
# --coarse is a plant file's: a case config's collocate refuses it.
set +e
"$bin" collocate --config "$plants/../case2.toml" --out "$tmp/n4.json" --coarse 2 --quiet 2>"$tmp/err"; rc=$?
set -e
[ $rc = 2 ] && grep -q -- "--coarse" "$tmp/err" && [ ! -e "$tmp/n4.json" ] || { echo "collocate --coarse on a case config: exit $rc"; cat "$tmp/err"; exit 1; }
echo "ok: collocate on a plant file, and its refusals"
# The TVLQR flies that nominal: on the nominal plant it ends at the goal; with no spread
# every trial is the nominal plant; the trials do not depend on the thread count.
"$bin" plant --config "$plants/pendubot-ideal.toml" --nominal "$tmp/nominal.json" --trials 40 --threads 1 --out "$tmp/t1.json" --quiet
"$bin" plant --config "$plants/pendubot-ideal.toml" --nominal "$tmp/nominal.json" --trials 40 --threads 2 --out "$tmp/t2.json" --quiet
cmp "$tmp/t1.json" "$tmp/t2.json"
"$bin" plant --config "$plants/pendubot-ideal.toml" --nominal "$tmp/nominal.json" --trials 5 --spread 0 --out "$tmp/t0.json" --quiet
python3 - "$tmp/t1.json" "$tmp/t0.json" <<'PY'
import json, sys
t, t0 = (json.load(open(p))["tvlqr"] for p in sys.argv[1:3])
assert t["nominal_plant"]["success"] and t["nominal_plant"]["final_angle_error"] < 0.01, t["nominal_plant"]
assert t["nominal_plant"]["max_torque"] <= 6.0 + 1e-12
assert 0 <= t["successes"] <= t["trials"] == 40 and t["ci95"][0] <= t["success_rate"] <= t["ci95"][1]
assert t0["successes"] == t0["trials"] == 5, t0  # no spread: five copies of the nominal plant
print(f"ok TVLQR: nominal plant {t['nominal_plant']['final_angle_error']:.2g} rad; +-10 %: {t['successes']}/40")
PY
sed 's/"plant": "pendubot-ideal"/"plant": "acrobot-ideal"/' "$tmp/nominal.json" > "$tmp/other.json"
set +e
"$bin" plant --config "$plants/pendubot-ideal.toml" --nominal "$tmp/other.json" --quiet 2>"$tmp/err"; rc=$?
set -e
[ $rc = 2 ] && grep -q "key 'plant'" "$tmp/err" || { echo "a nominal of another plant: exit $rc"; cat "$tmp/err"; exit 1; }
python3 - "$tmp/nominal.json" "$tmp/moved.json" "$tmp/over.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["samples"]["x"][0][0] += 0.01  # no longer starts at case.start
json.dump(d, open(sys.argv[2], "w"))
d = json.load(open(sys.argv[1]))
d["samples"]["u"][5] = 6.5  # beyond case.torque_limit
json.dump(d, open(sys.argv[3], "w"))
PY
for bad in moved:samples.x over:samples.u; do
  set +e
  "$bin" plant --config "$plants/pendubot-ideal.toml" --nominal "$tmp/${bad%%:*}.json" --quiet 2>"$tmp/err"; rc=$?
  set -e
  [ $rc = 2 ] && grep -q "${bad#*:}" "$tmp/err" || { echo "nominal $bad: exit $rc"; cat "$tmp/err"; exit 1; }
done
echo "ok: TVLQR on the chain nominal; nominals of another plant, start or limit refused"
# The APP's stages refuse a plant file by name.
set +e
"$bin" evaluate --config "$plants/acrobot.toml" --quiet 2>"$tmp/err"; rc=$?
set -e
[ $rc = 2 ] && grep -q "is a plant file" "$tmp/err" || { echo "evaluate on a plant file: exit $rc"; cat "$tmp/err"; exit 1; }
echo "ok: evaluate refuses a plant file"
# The RealAIGym protocol (docs/realaigym.md): the whole v2 run writes its scores; a grid
# outside its range is exit 2 naming the key, with nothing written.
cfgs=$(dirname "$plants")/realaigym
"$bin" realaigym --config "$cfgs/pendubot-v2.toml" --out "$tmp/rg.json" --report "$tmp/rg.html" --threads 2 --quiet
python3 - "$tmp/rg.json" "$tmp/rg.html" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
page = open(sys.argv[2]).read()
assert "AR-EAPO" in page and "swingup: pendubot-v2" in page, "the page holds the leaderboard's rows and ours"
assert page.count("width:9px") == r["runs"], (page.count("width:9px"), r["runs"])  # a cell per run
assert r["runs"] == 722, r["runs"]
s = r["scores"]
assert set(s) == {"model", "velocity_noise", "torque_noise", "response", "delay", "perturbation", "overall"}, s
assert abs(s["overall"] - sum(v for k, v in s.items() if k != "overall") / 6) < 1e-12
assert len(r["successes"]["velocity_noise"]) == 21 and all(len(l) == 10 for l in r["successes"]["velocity_noise"])
print(f"ok realaigym pendubot: overall {s['overall']:.3f}")
PY
sed "s/^response = .*/response = [0.0, 2.0, 21]/; s|\"\.\./|\"$cfgs/../|; s|\"leaderboards/|\"$cfgs/leaderboards/|" "$cfgs/pendubot-v2.toml" > "$tmp/bad-rg.toml"
set +e; "$bin" realaigym --config "$tmp/bad-rg.toml" --out "$tmp/bad-rg.json" --quiet 2>"$tmp/err"; rc=$?; set -e
[ $rc = 2 ] && grep -q "actuator.response" "$tmp/err" && [ ! -e "$tmp/bad-rg.json" ] || { echo "bad realaigym grid: exit $rc: $(cat "$tmp/err")"; exit 1; }
echo "ok realaigym: a bad grid is refused"
# What the runs would meet is checked before them: a delay beyond a flight's ring (a
# descending grid too), a model value that is no plant, a design's own ranges, a plant
# other than their protocol's.
rg2() {  # rg2 KEY SED-EXPRESSION [CONFIG]: exit 2 naming KEY
  sed "$2; s|\"\.\./|\"$cfgs/../|; s|\"trajectories/|\"$cfgs/trajectories/|; s|\"pulses/|\"$cfgs/pulses/|; s|\"leaderboards/|\"$cfgs/leaderboards/|" "$cfgs/${3:-pendubot-v2-dfki-tvlqr}.toml" > "$tmp/rg2.toml"
  set +e; "$bin" realaigym --config "$tmp/rg2.toml" --quiet 2>"$tmp/err"; local rc=$?; set -e
  [ $rc = 2 ] && grep -q -- "$1" "$tmp/err" || { echo "realaigym $2: exit $rc, not naming $1: $(cat "$tmp/err")"; exit 1; }
}
rg2 "actuator.delay" 's/^delay = .*/delay = [0.2, 0.0, 21]/'
rg2 "model.m2" 's/^m2 = .*/m2 = [-1.0, 1.0, 3]/'
rg2 "dfki_tvlqr.segments" 's/^segments = .*/segments = 5000/'
rg2 "dfki_tvlqr.switch_eps" 's/^switch_eps = .*/switch_eps = [1e7, 0.1, 0.1, 0.1]/'
rg2 "realaigym.plant" 's|^plant = .*|plant = "../plants/app.toml"|'
rg2 "realaigym.t_final" 's/^dt = .*/dt = 1e-5/; s/^t_final = .*/t_final = 600/'
rg2 "sensing.estimator" 's/^\[dfki_tvlqr\]/[sensing]\nestimator = "ekf"\n\n[dfki_tvlqr]/'
rg2 "sensing.counts_per_rev" 's/^estimator = "ekf"/estimator = "ekf"\ncounts_per_rev = [4096, 4096]/' pendubot-v2-ekf
rg2 "balance.r" 's/^r = 30.0/r = 0/' pendubot-v2-ekf
echo "ok realaigym: what the runs would meet is refused before them"
# The real machine's logs (docs/realaigym.md, 'The real machine'): the identified model
# predicts the acrobot's log better than the model without its motor and friction terms,
# at every horizon, and errors grow with the horizon.
logs=$(dirname "$plants")/../tests/data/realaigym/hardware
"$bin" replay --config "$plants/acrobot.toml" --log "$logs/acrobot-ilqr_tvlqr_lqr-experiment01.csv.gz" --out "$tmp/replay.json" --plots "$tmp/plots" --quiet
python3 - "$tmp/replay.json" "$tmp/plots" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[1]))
(log, v), = r["logs"].items()
full, none = v["as given"], v["none of them"]
hs = sorted(full, key=float)
assert len(hs) == 4 and all(full[h]["starts"] > 100 for h in hs), full
assert all(full[h]["median"] < none[h]["median"] for h in hs), (full, none)
assert all(full[a]["median"] < full[b]["median"] for a, b in zip(hs, hs[1:])), full
assert len([f for f in os.listdir(sys.argv[2]) if f.endswith(".svg")]) == 4
print(f"ok replay: median error at 0.1 s {full['0.1']['median']:.4f} rad identified, {none['0.1']['median']:.4f} without motor and friction")
PY
