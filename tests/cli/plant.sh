#!/usr/bin/env bash
# swingup plant on every shipped plant file: the model-1.1 plants and the APP balance
# (exit 0), the JSON is the documented one, the same seed gives the same numbers and
# another seed another start, bad flags and bad plant files are exit 2 naming the key.
set -eu
bin=$1 plants=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in app acrobot-ideal pendubot-ideal; do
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
echo "ok: bad flags and plant files are exit 2"
