#!/usr/bin/env bash
# Compares two scripts/bench.sh outputs with Google Benchmark's compare.py (Debian's
# libbenchmark-tools) and flags regressions that are statistically significant: the
# two-sided Mann-Whitney U test of compare.py at p < ALPHA over at least 9 repetitions,
# and a median slow-down above THRESHOLD. Exit code 1 when one is flagged.
#   scripts/bench-compare.sh OLD.json NEW.json [--alpha 0.05] [--threshold 0.05]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 2 ] || { echo "usage: bench-compare.sh OLD.json NEW.json [--alpha A] [--threshold T]" >&2; exit 2; }
old=$1 new=$2; shift 2
alpha=0.05 threshold=0.05
while [ $# -gt 0 ]; do
  case "$1" in
    --alpha) alpha=$2; shift 2 ;;
    --threshold) threshold=$2; shift 2 ;;
    *) echo "bench-compare.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
for f in "$old" "$new"; do [ -r "$f" ] || { echo "bench-compare.sh: cannot read $f" >&2; exit 2; }; done
"$root/scripts/setup.sh" --with-bench-tools
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
# Debian's python3 has scipy; a pyenv python on PATH may not.
/usr/bin/python3 /usr/share/benchmark/compare.py --no-color -a --alpha "$alpha" --dump_to_json "$tmp" benchmarks "$old" "$new"
/usr/bin/python3 - "$tmp" "$alpha" "$threshold" <<'PY'
import json, statistics, sys
diff, alpha, threshold = json.load(open(sys.argv[1])), float(sys.argv[2]), float(sys.argv[3])
flagged = []
for b in diff:
    if b.get("run_type") != "iteration":
        continue
    u = b.get("utest") or {}
    if not u:
        print(f"note: {b['name']}: no U test (needs repetitions in both files)")
        continue
    change = statistics.median(m["time"] for m in b["measurements"])
    if not u.get("have_optimal_repetitions"):
        print(f"note: {b['name']}: fewer than 9 repetitions, the U test is not trusted")
        continue
    if u["time_pvalue"] < alpha and change > threshold:
        flagged.append((b["name"], change, u["time_pvalue"]))
for name, change, p in flagged:
    print(f"REGRESSION {name}: {100 * change:+.1f} % (U test p = {p:.4f})")
print(f"{len(flagged)} significant regression(s)")
sys.exit(1 if flagged else 0)
PY
