#!/usr/bin/env bash
# swingup bench-compare (the criterion of scripts/bench-compare.sh and of the nightly
# pages) against compare.py itself: on random pairs of synthetic runs (9 to 20
# repetitions, unequal counts, ties, slow-downs of 0-30 % in noise of 0.5-5 %) the U
# test p-values and the median changes equal compare.py's, and so do the flags that
# bench-compare.sh's python decided by before it called swingup.
#   bench_criterion_vs_compare_py.sh SWINGUP
set -eu
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 - "$tmp" "$bin" "$here" <<'PY'
import json, statistics, subprocess, sys
d, swingup = sys.argv[1], sys.argv[2]
sys.path[:0] = [sys.argv[3], "/usr/share/benchmark"]
import bench_json
from gbench import report

def pair(k):
    noise, slow = 0.005 + 0.045 * ((k * 37) % 10) / 9, 1 + 0.3 * ((k * 13) % 7) / 6
    old, new = f"{d}/old{k}.json", f"{d}/new{k}.json"
    bench_json.write(old, 2 * k + 1, 9 + k % 4, noise)
    bench_json.write(new, 2 * k + 2, 9 + (k * 7) % 12, noise, {"BM_B": slow, "BM_C": slow})
    if k % 5 == 0:  # ties: times rounded to a coarse grid
        for f in (old, new):
            j = json.load(open(f))
            for b in j["benchmarks"]:
                b["real_time"], b["cpu_time"] = round(b["real_time"]), round(b["cpu_time"])
            json.dump(j, open(f, "w"))
    rc = subprocess.run([swingup, "bench-compare", old, new, "--json", f"{d}/ours{k}.json"], stdout=subprocess.DEVNULL).returncode
    assert rc in (0, 1), f"swingup bench-compare exit {rc} on pair {k}"
    return json.load(open(old)), json.load(open(new)), {r["name"]: r for r in json.load(open(f"{d}/ours{k}.json"))}

bad, flagged, compared, pairs = [], 0, 0, 40
for k in range(pairs):
    old, new, ours = pair(k)
    for b in report.get_difference_report(old, new, utest=True):
        if b.get("run_type") != "iteration":
            continue
        u, r = b["utest"], ours.get(b["name"])
        if r is None:
            bad.append(f"pair {k} {b['name']}: not compared by swingup"); continue
        change = statistics.median(m["time"] for m in b["measurements"])
        theirs = u["have_optimal_repetitions"] and u["time_pvalue"] < 0.05 and change > 0.05
        compared += 1; flagged += theirs
        if abs(u["time_pvalue"] - r["time_pvalue"]) > 1e-12 * max(1e-3, u["time_pvalue"]):
            bad.append(f"pair {k} {b['name']}: p {r['time_pvalue']!r} vs compare.py {u['time_pvalue']!r}")
        if abs(change - r["change"]) > 1e-12:
            bad.append(f"pair {k} {b['name']}: change {r['change']!r} vs compare.py {change!r}")
        if theirs != r["slowdown"] or u["have_optimal_repetitions"] != r["trusted"]:
            bad.append(f"pair {k} {b['name']}: flagged {r['slowdown']} vs compare.py {theirs}")
print("\n".join(bad[:20]))
assert compared == 3 * pairs, f"{compared} comparisons, expected {3 * pairs}"
assert 0.2 * compared < flagged < 0.9 * compared, f"{flagged} of {compared} flagged: the cases do not exercise both verdicts"
assert not bad, f"{len(bad)} disagreements"
print(f"ok: {compared} comparisons agree with compare.py ({flagged} slow-downs flagged)")
PY
