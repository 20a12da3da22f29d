#!/usr/bin/env bash
# How a sweep's cost grows (docs/performance.md, 'How the cost grows'): wall time of
# `swingup sweep` against the number of trials (the smoke sweep at 4 sizes, 2 threads)
# and the thread count (1 and 2 on the largest size), and a 1/N shard of the nightly on
# the fast path and on the reference integrator (the nightly's wall time before and
# after the fast path, N x the shard's). Writes OUT/scaling.md and OUT/scaling.json.
#   scripts/cost-scaling.sh [--out DIR] [--shard-of N]      (default results/cost-scaling, N = 20)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/results/cost-scaling shard_of=20
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --shard-of) shard_of=$2; shift 2 ;;
    *) echo "cost-scaling.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
bin=${SWINGUP_BIN:-${SWINGUP_BUILD_DIR:-$root/build}/app/swingup}
mkdir -p "$out"
out=$(cd "$out" && pwd)
rm -rf "$out/runs"
mkdir -p "$out/runs"

# Seconds of one fresh sweep: config, threads, extra sweep arguments.
timed() {
  local cfg=$1 threads=$2 dir
  shift 2
  dir=$(mktemp -d "$out/runs/XXXXXX")
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" sweep --config "$cfg" --out "$dir" --threads "$threads" --seed 1 --quiet "$@"
  t1=$(date +%s.%N)
  python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.3f}')" "$t0" "$t1"
}
smoke() {  # a smoke sweep with TRIALS per cell, written into OUT
  printf 'include = "%s"\n[sweep]\ncases = ["%s"]\ntrials = %s\n' "$root/configs/smoke.toml" "$root/configs/case2.toml" "$1" \
    > "$out/runs/smoke-$1.toml"
  echo "$out/runs/smoke-$1.toml"
}
rows=()
for n in 25 50 100 200; do
  rows+=("trials $((8 * n)) 2 $(timed "$(smoke "$n")" 2)")
done
rows+=("trials 1600 1 $(timed "$(smoke 200)" 1)")
for integ in fixed reference; do
  printf 'include = "%s"\n[sweep]\ncases = [%s]\nintegrator = "%s"\n' "$root/configs/nightly.toml" \
    "$(python3 -c 'import sys, tomllib, os
c = tomllib.load(open(sys.argv[1], "rb"))["sweep"]["cases"]
print(", ".join(f"\"{os.path.join(os.path.dirname(sys.argv[1]), x)}\"" for x in c))' "$root/configs/nightly.toml")" "$integ" \
    > "$out/runs/nightly-$integ.toml"
  rows+=("nightly-$integ $((64800 / shard_of)) 2 $(timed "$out/runs/nightly-$integ.toml" 2 --shard "1/$shard_of")")
done

python3 - "$out" "$shard_of" "${rows[@]}" <<'PY'
import json, os, sys
out, shard_of, rows = sys.argv[1], int(sys.argv[2]), [r.split() for r in sys.argv[3:]]
runs = [{"what": w, "trials": int(n), "threads": int(t), "seconds": float(s)} for w, n, t, s in rows]
sweep = [r for r in runs if r["what"] == "trials"]
two = {r["trials"]: r for r in sweep if r["threads"] == 2}
one = [r for r in sweep if r["threads"] == 1][0]
lines = ["| sweep | trials | threads | seconds | trials/s |", "|---|---|---|---|---|"]
for r in runs:
    lines.append(f"| {r['what']} | {r['trials']} | {r['threads']} | {r['seconds']:.2f} | {r['trials'] / r['seconds']:.0f} |")
speedup = one["seconds"] / two[one["trials"]]["seconds"]
nf = [r for r in runs if r["what"] == "nightly-fixed"][0]
nr = [r for r in runs if r["what"] == "nightly-reference"][0]
summary = {"runs": runs, "threads_1_to_2": speedup,
           "nightly_seconds_fixed": nf["seconds"] * shard_of, "nightly_seconds_reference": nr["seconds"] * shard_of}
text = ("\n".join(lines) + f"\n\n1 -> 2 threads ({one['trials']} trials): {speedup:.2f}x. Nightly (64,800 trials), "
        f"{shard_of} x the 1/{shard_of} shard: fast path {nf['seconds'] * shard_of:.0f} s, reference "
        f"{nr['seconds'] * shard_of:.0f} s ({nr['seconds'] / nf['seconds']:.1f}x).\n")
for name, body in (("scaling.json", json.dumps(summary, indent=1)), ("scaling.md", text)):
    with open(os.path.join(out, name + ".tmp"), "w") as f:
        f.write(body)
    os.replace(os.path.join(out, name + ".tmp"), os.path.join(out, name))
print(text, end="")
PY
