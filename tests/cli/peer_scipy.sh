#!/usr/bin/env bash
# swingup evaluate against the independent Python model of the objective
# (bench/peers/objective_scipy.py: its own M, H and eq. 6 derivatives, scipy's solve_ivp)
# on the three shipped cases' [trajectory] (eq. 6 plus the terminal correction): f and
# the state at t_s agree to 1e-6.
# Tolerance: both sides integrate eq. (10) at rtol = atol = 1e-12 (swingup: ARKODE
# Dormand-Prince 5(4); the peer: DOP853, a different pair), so each is within about
# 1e-12 x (the growth of errors over the swing, below 1e4 on these passive motions) of
# the exact solution: ~1e-8 apart at most. 1e-6 leaves that margin and is still six
# orders below any modelling difference (a wrong coupling term moves f by O(1)).
# usage: peer_scipy.sh PYTHON SWINGUP CONFIGS_DIR PEER_SCRIPT
set -eu
py=$1 bin=$2 configs=$3 peer=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for c in 1 2 3; do
  # The case at tight tolerances: only the [integrator] rtol and atol lines change.
  sed -E 's/^(rtol|atol)( *)= *[0-9.eE+-]+/\1\2= 1e-12/' "$configs/case$c.toml" > "$tmp/case$c.toml"
  grep -qE '^rtol *= 1e-12' "$tmp/case$c.toml"
  grep -qE '^atol *= 1e-12' "$tmp/case$c.toml"
  "$bin" evaluate --config "$tmp/case$c.toml" --out "$tmp/sw$c.json" --quiet
  target=$("$py" - "$configs/case$c.toml" <<'PY'
import math, re, sys, tomllib
def angle(v):  # numbers, or strings like "-pi", "2pi", "-10pi" (the config's angle syntax)
    if isinstance(v, str):
        m = re.fullmatch(r"\s*([+-]?[0-9.]*)\s*\*?\s*pi\s*", v)
        k = m.group(1)
        return (float(k) if k not in ("", "+", "-") else float(k + "1")) * math.pi
    return float(v)
print(" ".join(repr(angle(v)) for v in tomllib.load(open(sys.argv[1], "rb"))["case"]["target_q"]))
PY
)
  # shellcheck disable=SC2086
  "$py" "$peer" "$tmp/sw$c.json" --rtol 1e-12 --atol 1e-12 --method DOP853 --repeat 1 --target $target > "$tmp/py$c.json"
  "$py" - "$tmp/sw$c.json" "$tmp/py$c.json" "case$c" <<'PY'
import json, sys
sw, py = (json.load(open(p)) for p in sys.argv[1:3])
name = sys.argv[3]
assert sw["params"].get("correction"), f"{name}: expected the shipped terminal correction"
df = abs(sw["f"] - py["f"])
dx = max(abs(a - b) for a, b in zip(sw["state_at_ts"], py["state_at_ts"]))
print(f"{name}: f swingup {sw['f']:.12g}, peer {py['f']:.12g} (|df| {df:.2g}); max |dx(t_s)| {dx:.2g}")
assert len(sw["state_at_ts"]) == len(py["state_at_ts"]) == 6
assert df <= 1e-6, f"{name}: f differs by {df}"
assert dx <= 1e-6, f"{name}: state at t_s differs by {dx}"
PY
done
