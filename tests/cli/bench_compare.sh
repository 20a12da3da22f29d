#!/usr/bin/env bash
# scripts/bench-compare.sh flags a significant slow-down (exit 1) and passes noise
# (exit 0), on synthetic Google Benchmark JSON with 9 repetitions.
set -u
root=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$tmp" <<'PY'
import json, random, sys
d = sys.argv[1]
random.seed(4)
def run(scale_b):
    bs = []
    for name, base, scale in (("BM_A", 100.0, 1.0), ("BM_B", 50.0, scale_b)):
        for r in range(9):
            t = base * scale * (1 + random.uniform(-0.02, 0.02))
            bs.append({"name": name, "run_name": name, "run_type": "iteration", "repetitions": 9,
                       "repetition_index": r, "threads": 1, "iterations": 1000, "real_time": t,
                       "cpu_time": t, "time_unit": "ns"})
    return {"context": {"date": "x", "host_name": "x", "executable": "x", "num_cpus": 2, "mhz_per_cpu": 1,
                        "cpu_scaling_enabled": False, "caches": [], "library_build_type": "release"},
            "benchmarks": bs}
json.dump(run(1.0), open(f"{d}/old.json", "w"))
json.dump(run(1.0), open(f"{d}/same.json", "w"))
json.dump(run(1.25), open(f"{d}/slow.json", "w"))
PY
fail=0
"$root/scripts/bench-compare.sh" "$tmp/old.json" "$tmp/same.json" > "$tmp/out1" 2>&1; rc=$?
[ $rc -eq 0 ] || { echo "FAIL: noise flagged (exit $rc)"; cat "$tmp/out1"; fail=1; }
"$root/scripts/bench-compare.sh" "$tmp/old.json" "$tmp/slow.json" > "$tmp/out2" 2>&1; rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a 25 % slow-down not flagged (exit $rc)"; cat "$tmp/out2"; fail=1; }
grep -q "REGRESSION BM_B" "$tmp/out2" || { echo "FAIL: BM_B not named"; fail=1; }
grep -q "REGRESSION BM_A" "$tmp/out2" && { echo "FAIL: BM_A flagged"; fail=1; }
[ $fail -eq 0 ] && echo "ok: noise passes, the 25 % slow-down of BM_B is flagged"
exit $fail
