#!/usr/bin/env bash
# MPI: `mpirun -np 2 --oversubscribe` (loopback) gives the files of a one-process run;
# a resume under MPI from a partial journal too; a config error under MPI exits 2
# on every rank instead of hanging.
set -u
mpiexec=$1 bin=$2 configs=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1   # CI runs as root
export OMPI_MCA_btl=self,vader,tcp OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
"$bin" sweep --config "$configs/smoke.toml" --out "$tmp/one" --seed 21 --threads 2 --quiet
timeout 300 "$mpiexec" -np 2 --oversubscribe "$bin" sweep --config "$configs/smoke.toml" --out "$tmp/mpi" --seed 21 --threads 1 --quiet \
  || { echo "FAIL: mpirun sweep"; fail=1; }
for f in trials.jsonl.gz summary.json manifest.json; do
  cmp -s "$tmp/one/$f" "$tmp/mpi/$f" || { echo "FAIL: mpirun -np 2: $f differs"; fail=1; }
done
mkdir -p "$tmp/res"; cp "$tmp/one/manifest.json" "$tmp/res/"
zcat "$tmp/one/trials.jsonl.gz" | awk 'NR % 3 == 0' > "$tmp/res/journal.jsonl"
timeout 300 "$mpiexec" -np 2 --oversubscribe "$bin" sweep --config "$configs/smoke.toml" --out "$tmp/res" --seed 21 --threads 1 --quiet \
  || { echo "FAIL: mpirun resume"; fail=1; }
cmp -s "$tmp/one/trials.jsonl.gz" "$tmp/res/trials.jsonl.gz" || { echo "FAIL: resume under MPI differs"; fail=1; }
timeout 120 "$mpiexec" -np 2 --oversubscribe "$bin" sweep --config "$configs/../tests/data/bad_sweeps/zero_trials.toml" \
  --out "$tmp/bad" --quiet >/dev/null 2>&1; rc=$?
[ $rc -ne 0 ] && [ $rc -ne 124 ] || { echo "FAIL: bad config under MPI: exit $rc (124 = hung)"; fail=1; }
[ $fail -eq 0 ] && echo "ok: mpirun -np 2 equals one process, resume under MPI, errors do not hang"
exit $fail
