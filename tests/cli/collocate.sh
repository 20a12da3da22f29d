#!/usr/bin/env bash
# swingup collocate refuses what it cannot stand behind, and a nominal file is read
# back exactly or refused by name:
#  - an infeasible torque limit: exit 1, Ipopt's status and its constraint violation, no file;
#  - a grid too coarse for the dynamics (10 ms samples, one RK4 step each): Ipopt converges
#    on its transcription, the independent re-integration does not agree: exit 1 with the
#    figure, no file unless --keep-failed, which records it (started from the shipped
#    nominal: from the default guess Ipopt's path on this grid is long, and whether it
#    ends inside 3,000 iterations moves with the last bits of the model);
#  - the ensemble solve writes the feedback its members flew;
#  - --refine-only makes a nudged nominal's open-loop flight arrive again;
#  - the shipped nominals verify (evaluate re-integrates them) within the torque limit;
#  - a missing or corrupt nominal file: exit 2 naming the file and the field.
set -u
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
coarse=(--rate 100 --steps 1 --segment 2 --quiet)
"$bin" collocate --config "$configs/case2.toml" --out "$tmp/inf.json" --torque-limit 1 "${coarse[@]}" --max-seconds 3 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || { echo "FAIL infeasible: exit $rc"; fail=1; }
grep -q "collocation failed: Ipopt .*constraint violation" "$tmp/err" || { echo "FAIL infeasible: $(cat "$tmp/err")"; fail=1; }
[ -e "$tmp/inf.json" ] && { echo "FAIL infeasible: wrote a nominal"; fail=1; }
from_effort=(--from "$configs/nominals/effort/case2.json")
"$bin" collocate --config "$configs/case2.toml" --out "$tmp/coarse.json" "${coarse[@]}" "${from_effort[@]}" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || { echo "FAIL coarse: exit $rc"; fail=1; }
grep -q "exceeds --max-defect" "$tmp/err" || { echo "FAIL coarse: $(cat "$tmp/err")"; fail=1; }
[ -e "$tmp/coarse.json" ] && { echo "FAIL coarse: wrote a nominal"; fail=1; }
"$bin" collocate --config "$configs/case2.toml" --out "$tmp/kept.json" "${coarse[@]}" "${from_effort[@]}" --keep-failed 2>/dev/null
python3 - "$tmp/kept.json" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
n = j["samples"]
assert j["kind"] == "swingup nominal" and j["solver"]["success"], j["solver"]
assert len(j["x"]) == n + 1 and len(j["tau"]) == n, "sizes"
assert abs(j["sample_period"] - 0.01) < 1e-12 and abs(j["ts"] - n * 0.01) < 1e-9, "not on the 100 Hz grid"
assert all(abs(u) <= j["torque_limit"] + 1e-9 for u in j["tau"]), "torque bound violated"
assert j["check"]["max_defect"] > 1e-6, j["check"]
assert 2.5 <= j["ts"] <= 3.0, j["ts"]
print("ok kept nominal: ts", j["ts"], "max |tau|", j["check"]["max_torque"], "defect", j["check"]["max_defect"])
PY
# The ensemble (robust) solve: one that Ipopt cannot finish in its time is refused like a
# plain one (exit 1, Ipopt's status, no file); the shipped ensemble nominal carries the
# feedback its members flew (one gain per sample) and the rounds' record. (It starts from
# the shipped minimum-effort nominal: the TVLQR its members fly needs a nominal that
# verifies, which the coarse grid's is not.)
"$bin" collocate --config "$configs/case2.toml" --from "$configs/nominals/effort/case2.json" --out "$tmp/robust.json" \
  --quiet --robust-members 2 --robust-rounds 1 --max-seconds 2 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] && grep -q "collocation failed: Ipopt maximum time exceeded" "$tmp/err" \
  || { echo "FAIL ensemble time limit: exit $rc $(cat "$tmp/err")"; fail=1; }
[ -e "$tmp/robust.json" ] && { echo "FAIL ensemble time limit: wrote a nominal"; fail=1; }
# --robust-hessian reaches the ensemble's solve and its record; a name it does not know is exit 2.
"$bin" collocate --config "$configs/case2.toml" --from "$configs/nominals/effort/case2.json" --out "$tmp/robust.json" \
  --summary "$tmp/robust.summary.json" --quiet --robust-members 2 --robust-rounds 1 --robust-hessian exact \
  --max-seconds 2 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] && python3 -c 'import json,sys; r = json.load(open(sys.argv[1]))["robust"]; assert r["hessian"] == "exact", r' \
  "$tmp/robust.summary.json" || { echo "FAIL --robust-hessian exact: exit $rc $(cat "$tmp/err")"; fail=1; }
"$bin" collocate --config "$configs/case2.toml" --from "$configs/nominals/effort/case2.json" --out "$tmp/robust.json" \
  --quiet --robust-members 2 --robust-hessian newton 2>"$tmp/err"
rc=$?
[ "$rc" -eq 2 ] && grep -q -- "--robust-hessian" "$tmp/err" || { echo "FAIL --robust-hessian newton: exit $rc $(cat "$tmp/err")"; fail=1; }
python3 - "$configs/nominals/case2.json" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
r = j["robust"]
assert r["members"] >= 2 and len(r["rounds"]) >= 1, r
assert all(x["status"].startswith("solved") for x in r["rounds"]), r["rounds"]
assert len(j["feedback"]) == j["samples"] and all(len(k) == 6 for k in j["feedback"]), "feedback rows"
last = r["rounds"][-1]
assert last["member_error_after"] < last["member_error_before"], last
print("ok ensemble nominal: members' error", last["member_error_before"], "->", last["member_error_after"])
PY
# --refine-only: no --from is refused by name; a nominal whose torques were nudged (1e-6
# N m on ten samples: its open-loop flight misses the target) is refined until ARKODE's
# open-loop run arrives again, and its record kept.
"$bin" collocate --config "$configs/limited/case2.toml" --refine-only --out "$tmp/r.json" --quiet 2>"$tmp/err"
rc=$?
[ "$rc" -eq 2 ] && grep -q -- "--from" "$tmp/err" || { echo "FAIL --refine-only without --from: exit $rc $(cat "$tmp/err")"; fail=1; }
python3 - "$configs/nominals/effort/case2.json" "$tmp/nudged.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for k in range(1000, 1010): j["tau"][k] += 1e-6
json.dump(j, open(sys.argv[2], "w"))
PY
"$bin" collocate --config "$configs/limited/effort/case2.toml" --from "$tmp/nudged.json" --refine-only \
  --out "$tmp/refined.json" --quiet || { echo "FAIL --refine-only"; fail=1; }
python3 - "$tmp/refined.json" "$configs/nominals/effort/case2.json" "$configs/limited/effort/case2.toml" <<'PY' || fail=1
import json, os, sys
j, src = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
# The record names its config relative to the nominal file, never by an absolute path.
assert not os.path.isabs(j["config"]), j["config"]
assert os.path.samefile(os.path.join(os.path.dirname(sys.argv[1]), j["config"]), sys.argv[3]), j["config"]
r, c = j["refinement"], j["check"]
assert r["applied"] and r["terminal_error_before"] > 1e-4, r
assert c["terminal_error_l1"] < 1e-6 and c["max_defect"] < 1e-8, c
assert max(c["terminal_error_extended_l1"]) < 1e-8, c  # flown in long double at 8, 16, 32 steps
assert "long double" in r["flight"], r
assert j["objective"] == src["objective"] and j["solver"] == src["solver"], "the record is kept"
print("ok refined: terminal error", r["terminal_error_before"], "->", c["terminal_error_l1"], "(ARKODE)")
PY
# --refine-only on a nominal its check refuses: exit 1 and no file, unless --keep-failed.
for keep in "" --keep-failed; do
  rm -f "$tmp/strict.json"
  "$bin" collocate --config "$configs/limited/effort/case2.toml" --from "$configs/nominals/effort/case2.json" --refine-only \
    --refine-iterations 0 --max-defect 1e-20 $keep --out "$tmp/strict.json" --quiet 2>/dev/null
  rc=$?
  want=$([ -n "$keep" ] && echo yes || echo no)
  have=$([ -e "$tmp/strict.json" ] && echo yes || echo no)
  [ "$rc" -eq 1 ] && [ "$have" = "$want" ] || { echo "FAIL --refine-only ${keep:-without --keep-failed}: exit $rc, file written: $have"; fail=1; }
done
for c in 1 2 3; do
  "$bin" evaluate --config "$configs/limited/case$c.toml" --out "$tmp/ev$c.json" --quiet || { echo "FAIL evaluate case $c"; fail=1; }
  python3 - "$tmp/ev$c.json" "$configs/nominals/case$c.json" <<'PY' || fail=1
import json, sys
n = json.load(open(sys.argv[1]))["nominal"]
limit = json.load(open(sys.argv[2]))["torque_limit"]
assert n["max_defect"] <= 1e-6, n
assert n["max_torque"] <= limit, (n, limit)
print("ok", sys.argv[2], "defect", n["max_defect"], "max |tau|", n["max_torque"])
PY
done
# --params cannot steer a case that follows a nominal file: refused, not ignored.
"$bin" simulate --config "$configs/limited/case2.toml" --params "$tmp/ev2.json" --quiet 2>"$tmp/err"
rc=$?
[ "$rc" -eq 2 ] && grep -q "trajectory.nominal" "$tmp/err" || { echo "FAIL --params on a nominal case: exit $rc $(cat "$tmp/err")"; fail=1; }
# Corrupt nominals: each is refused with exit 2, the file and the field named.
python3 - "$configs/nominals/case2.json" "$tmp" <<'PY'
import json, sys
src, tmp = sys.argv[1], sys.argv[2]
good = json.load(open(src))
def write(name, j):
    open(f"{tmp}/{name}.json", "w").write(j if isinstance(j, str) else json.dumps(j))
write("truncated", open(src).read()[:5000])
j = dict(good); j["x"] = good["x"][:-1]; write("short-x", j)
j = dict(good); j["tau"] = good["tau"][:10] + ["a"] + good["tau"][11:]; write("string-tau", j)
j = dict(good); j["x"] = [[0, 0, 0, 0, 0, 0]] + good["x"][1:]; write("wrong-start", j)
j = dict(good); del j["sample_period"]; write("no-period", j)
j = dict(good); j["kind"] = "something else"; write("kind", j)
PY
check_bad() {  # name, expected field
  printf 'include = "%s"\n[trajectory]\nnominal = "%s"\n' "$configs/limited/case2.toml" "$tmp/$1.json" > "$tmp/$1.toml"
  "$bin" simulate --config "$tmp/$1.toml" --quiet 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || { echo "FAIL $1: exit $rc"; fail=1; }
  grep -q "$tmp/$1.json" "$tmp/err" && grep -q "$2" "$tmp/err" || { echo "FAIL $1: $(cat "$tmp/err")"; fail=1; }
}
check_bad missing "trajectory.nominal.*cannot be opened"
check_bad truncated "cannot parse JSON"
check_bad short-x "'x'"
check_bad string-tau "tau\[10\]"
check_bad wrong-start "x\[0\]"
check_bad no-period "sample_period"
check_bad kind "kind"
exit $fail
