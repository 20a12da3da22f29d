#!/usr/bin/env bash
# swingup collocate refuses what it cannot stand behind: an infeasible torque limit
# (exit 1, Ipopt's status, no file) and a solution whose re-integrated defect exceeds
# --max-defect (exit 1 with the figure, no file unless --keep-failed, which records it).
set -u
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
"$bin" collocate --config "$configs/case2.toml" --out "$tmp/inf.json" --torque-limit 1 --intervals 50 --quiet 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || { echo "FAIL infeasible: exit $rc"; fail=1; }
grep -q "Ipopt .*infeasib" "$tmp/err" || { echo "FAIL infeasible: no Ipopt status: $(cat "$tmp/err")"; fail=1; }
[ -e "$tmp/inf.json" ] && { echo "FAIL infeasible: wrote a nominal"; fail=1; }
# 50 intervals of 60 ms cannot follow the passive links' 30-40 rad/s: Ipopt converges
# on the transcription, the independent re-integration does not agree.
"$bin" collocate --config "$configs/case2.toml" --out "$tmp/coarse.json" --intervals 50 --quiet 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || { echo "FAIL coarse: exit $rc"; fail=1; }
grep -q "exceeds --max-defect" "$tmp/err" || { echo "FAIL coarse: $(cat "$tmp/err")"; fail=1; }
[ -e "$tmp/coarse.json" ] && { echo "FAIL coarse: wrote a nominal"; fail=1; }
"$bin" collocate --config "$configs/case2.toml" --out "$tmp/kept.json" --intervals 50 --quiet --keep-failed 2>/dev/null
python3 - "$tmp/kept.json" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
n = j["intervals"]
assert j["scheme"] == "hermite-simpson" and j["solver"]["success"], j["solver"]
assert len(j["t"]) == n + 1 and len(j["x"]) == n + 1 and len(j["tau"]) == n + 1 and len(j["tau_mid"]) == n
assert all(abs(u) <= j["torque_limit"] + 1e-9 for u in j["tau"] + j["tau_mid"]), "torque bound violated"
assert j["check"]["max_defect"] > 1e-6, j["check"]
assert 2.5 <= j["ts"] <= 3.0, j["ts"]
print("ok kept nominal: ts", j["ts"], "max |tau|", j["check"]["max_torque"], "defect", j["check"]["max_defect"])
PY
exit $fail
