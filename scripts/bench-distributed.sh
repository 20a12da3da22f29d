#!/usr/bin/env bash
# Distributed sweeps, measured: trials/s of 1 rank x 2 threads against 2 ranks x 1
# thread (the nightly config, a subset of its trials via --shard), and the merge time of
# 100,000 trial rows in 2 shards. Writes results/distributed.md.
#   scripts/bench-distributed.sh [--shard K/N of the nightly to time (default 1/40)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
part=${2:-1/40}
"$root/scripts/setup.sh" --with-mpi
"$root/scripts/build.sh"
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader,tcp
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rate() { /usr/bin/python3 -c "import json,sys; print('%.1f' % json.load(open(sys.argv[1]))['trials_per_second'])" "$1/run.json"; }
"$bin" sweep --config "$root/configs/nightly.toml" --shard "$part" --out "$tmp/threads" --threads 2 --quiet
mpirun -np 2 --oversubscribe "$bin" sweep --config "$root/configs/nightly.toml" --shard "$part" --out "$tmp/ranks" --threads 1 --quiet
cmp -s "$tmp/threads/trials.jsonl.gz" "$tmp/ranks/trials.jsonl.gz" || { echo "rows differ between the two runs" >&2; exit 1; }
r1=$(rate "$tmp/threads") r2=$(rate "$tmp/ranks")
# 100,000 rows: a manifest of a 100,000-trial sweep (written before any trial runs), and
# rows cloned from a real one.
sed 's/^trials = .*/trials = 100000/; s/^cases = .*/cases = ["case2.toml"]/; s/^pipelines = .*/pipelines = ["nftsmc"]/; s/^levels = .*/levels = [0]/' \
  "$root/configs/smoke.toml" | sed '/^\[\[scenario\]\]/,$d' > "$root/configs/.merge-bench.toml"
for k in 1 2; do
  timeout --foreground -s KILL 2 "$bin" sweep --config "$root/configs/.merge-bench.toml" --shard "$k/2" --out "$tmp/m$k" --threads 1 --quiet || true
  rm -f "$tmp/m$k/journal.jsonl"
done
rm -f "$root/configs/.merge-bench.toml"
/usr/bin/python3 - "$tmp" "$tmp/threads/trials.jsonl.gz" <<'PY'
import gzip, json, sys
d, template = sys.argv[1], json.loads(gzip.open(sys.argv[2], "rt").readline())
cell = json.load(open(f"{d}/m1/manifest.json"))["cells"][0]["id"]
for k in (1, 2):
    with gzip.open(f"{d}/m{k}/trials.jsonl.gz", "wt", compresslevel=1) as out:
        for t in range(k - 1, 100000, 2):
            template["cell"], template["trial"] = cell, t
            out.write(json.dumps(template, separators=(",", ":")) + "\n")
PY
merge_s=$(/usr/bin/python3 -c "
import subprocess, sys, time
t = time.perf_counter(); subprocess.run(sys.argv[1:], check=True); print('%.2f' % (time.perf_counter() - t))" \
  "$bin" merge "$tmp/m1" "$tmp/m2" --out "$tmp/merged" --quiet)
rows=$(zcat "$tmp/merged/trials.jsonl.gz" | wc -l)
{
  echo "| measurement | value |"
  echo "|---|---|"
  echo "| nightly shard $part, 1 rank x 2 threads | $r1 trials/s |"
  echo "| nightly shard $part, 2 ranks x 1 thread (mpirun, loopback) | $r2 trials/s |"
  echo "| merge of $rows rows in 2 shards | $merge_s s |"
} | tee "$root/results/distributed.md"
