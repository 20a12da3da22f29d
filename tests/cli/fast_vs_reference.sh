#!/usr/bin/env bash
# The small version of the fast path's accuracy guard: one trial per cell of the nightly
# sweep (324 trials, every pipeline, case, level and scenario) on the reference and on
# the fast path at the cases' steps per sample; at least 99.5 % must classify alike.
# The full study (2,592 trials) is scripts/fast-vs-reference.sh; docs/performance.md.
# Also: simulate records which integrator ran, and a sweep is not resumed on another one.
set -euo pipefail
bin=$1 root=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
SWINGUP_BIN=$bin bash "$root/scripts/fast-vs-reference.sh" --trials 1 --steps "" --no-floor --threads 2 --out "$tmp" --require 99.5
python3 - "$tmp/agreement.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
assert a["trials"] == 324, a["trials"]
assert set(a["variants"]) == {"fixed-default"}, a["variants"].keys()
v = a["variants"]["fixed-default"]
print("fast path agreement:", v["agreement_percent"], "%")
# Where both succeed, the typical trial ends where the reference's does: the median final
# |q - q*|_1 within 1e-6 of the reference's (about 1e-8 measured; docs/performance.md).
b = v["both_succeed"]
assert b["trials"] > 20, b
assert b["final_error_l1_median"] < 1e-6 and b["state_at_switch_median"] < 1e-4, b
print("where both succeed:", b)
PY

# simulate says which integrator ran; a case's [simulation] integrator picks it.
"$bin" simulate --config "$root/configs/balance.toml" --out "$tmp/fixed.json" >/dev/null
printf 'include = "%s"\n[simulation]\nintegrator = "reference"\n' "$root/configs/balance.toml" > "$tmp/reference.toml"
"$bin" simulate --config "$tmp/reference.toml" --out "$tmp/reference.json" >/dev/null
python3 - "$tmp/fixed.json" "$tmp/reference.json" <<'PY'
import json, sys
f, r = (json.load(open(p)) for p in sys.argv[1:])
assert f["integrator"] == {"kind": "fixed", "method": "rk4", "steps_per_sample": 4, "balance_steps_per_sample": 1}, f["integrator"]
assert r["integrator"]["kind"] == "reference" and r["integrator"]["rtol"] == 1e-8, r["integrator"]
assert f["metrics"]["success"] and r["metrics"]["success"]
assert abs(f["metrics"]["final_error_l1"] - r["metrics"]["final_error_l1"]) < 1e-6
PY
# A sweep directory keeps its integrator: resuming it on the other one is refused.
printf 'include = "%s"\n[sweep]\ncases = ["%s"]\ntrials = 1\n' "$root/configs/smoke.toml" "$root/configs/balance.toml" > "$tmp/small.toml"
printf 'include = "%s"\n[sweep]\nintegrator = "reference"\n' "$tmp/small.toml" > "$tmp/small-reference.toml"
"$bin" sweep --config "$tmp/small.toml" --out "$tmp/sweep" --quiet
set +e
"$bin" sweep --config "$tmp/small-reference.toml" --out "$tmp/sweep" --quiet 2>"$tmp/err"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "FAIL: resuming on the other integrator gave exit $rc, expected 2"; exit 1; }
grep -q "manifest.json differs" "$tmp/err" || { echo "FAIL: $(cat "$tmp/err")"; exit 1; }
echo "ok: simulate records its integrator; a sweep is not resumed on another one"
