#!/usr/bin/env bash
# scripts/bench-compare.sh flags a significant slow-down (exit 1) and passes noise
# (exit 0), on synthetic Google Benchmark JSON with 9 repetitions; bad input is exit 2.
#   bench_compare.sh ROOT SWINGUP
set -u
root=$1
export SWINGUP_BIN=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$here/bench_json.py" "$tmp/old.json" --seed 4
python3 "$here/bench_json.py" "$tmp/same.json" --seed 5
python3 "$here/bench_json.py" "$tmp/slow.json" --seed 6 --scale BM_B=1.25
python3 "$here/bench_json.py" "$tmp/few.json" --seed 7 --scale BM_B=1.25 --reps 5
fail=0
"$root/scripts/bench-compare.sh" "$tmp/old.json" "$tmp/same.json" > "$tmp/out1" 2>&1; rc=$?
[ $rc -eq 0 ] || { echo "FAIL: noise flagged (exit $rc)"; cat "$tmp/out1"; fail=1; }
"$root/scripts/bench-compare.sh" "$tmp/old.json" "$tmp/slow.json" > "$tmp/out2" 2>&1; rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a 25 % slow-down not flagged (exit $rc)"; cat "$tmp/out2"; fail=1; }
grep -q "REGRESSION BM_B" "$tmp/out2" || { echo "FAIL: BM_B not named"; fail=1; }
grep -q "REGRESSION BM_A" "$tmp/out2" && { echo "FAIL: BM_A flagged"; fail=1; }
# Five repetitions: the U test is not trusted, nothing is flagged, and it says so.
"$root/scripts/bench-compare.sh" "$tmp/old.json" "$tmp/few.json" > "$tmp/out3" 2>&1; rc=$?
[ $rc -eq 0 ] || { echo "FAIL: flagged on 5 repetitions (exit $rc)"; cat "$tmp/out3"; fail=1; }
grep -q "fewer than 9 repetitions" "$tmp/out3" || { echo "FAIL: no note on too few repetitions"; fail=1; }
printf '{"benchmarks": [{"name": "BM_A", "run_type": "iteration", "time_unit": "ns", "real_time": "fast", "cpu_time": 1}]}' > "$tmp/bad.json"
"$root/scripts/bench-compare.sh" "$tmp/old.json" "$tmp/bad.json" > "$tmp/out4" 2>&1; rc=$?
[ $rc -eq 2 ] || { echo "FAIL: bad input gave exit $rc, not 2"; fail=1; }
grep -q "bad.json: key 'benchmarks\[0\].real_time'" "$tmp/out4" || { echo "FAIL: the bad key is not named"; cat "$tmp/out4"; fail=1; }
[ $fail -eq 0 ] && echo "ok: noise passes, the 25 % slow-down of BM_B is flagged, 5 repetitions are not judged, bad input is exit 2"
exit $fail
