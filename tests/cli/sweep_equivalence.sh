# Sourced by the sweep tests: sweep_equivalence BIN CONFIG DIR SEED SHARDS KILL_AFTER [MPIEXEC]
# runs CONFIG into DIR/one (1 thread) and checks that 2 threads, a kill after KILL_AFTER
# seconds and its resume, SHARDS shards merged (in reverse order) and, with MPIEXEC, 2 MPI
# ranks write the same trials.jsonl.gz, summary.json and manifest.json. Sets fail=1 on a
# difference; returns 1 when the first sweep fails.
same() {  # what, dir a, dir b
  for f in trials.jsonl.gz summary.json manifest.json; do
    cmp -s "$2/$f" "$3/$f" || { echo "FAIL: $1: $f differs"; fail=1; }
  done
}
sweep_equivalence() {
  local bin=$1 cfg=$2 dir=$3 seed=$4 shards=$5 kill_after=$6 mpiexec=${7:-} pid k
  "$bin" sweep --config "$cfg" --out "$dir/one" --seed "$seed" --threads 1 --quiet || { echo "FAIL: the sweep (1 thread)"; return 1; }
  "$bin" sweep --config "$cfg" --out "$dir/two" --seed "$seed" --threads 2 --quiet || { echo "FAIL: the sweep (2 threads)"; return 1; }
  same "1 against 2 threads" "$dir/one" "$dir/two"
  # A kill mid-sweep, then the resume: nothing lost, nothing repeated.
  "$bin" sweep --config "$cfg" --out "$dir/killed" --seed "$seed" --threads 1 --quiet & pid=$!
  sleep "$kill_after"; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  [ -e "$dir/killed/summary.json" ] && echo "note: the sweep ended before the kill"
  "$bin" sweep --config "$cfg" --out "$dir/killed" --seed "$seed" --threads 2 --quiet || { echo "FAIL: the resume"; fail=1; }
  same "killed and resumed" "$dir/one" "$dir/killed"
  local parts=()
  for k in $(seq "$shards" -1 1); do
    "$bin" sweep --config "$cfg" --out "$dir/s$k" --shard "$k/$shards" --seed "$seed" --threads 1 --quiet
    parts+=("$dir/s$k")
  done
  "$bin" merge "${parts[@]}" --out "$dir/merged" --quiet || { echo "FAIL: merge"; fail=1; }
  same "$shards shards merged" "$dir/one" "$dir/merged"
  if [ -n "$mpiexec" ]; then
    "$mpiexec" --allow-run-as-root --oversubscribe -n 2 "$bin" sweep --config "$cfg" --out "$dir/mpi" --seed "$seed" --threads 1 --quiet ||
      { echo "FAIL: the sweep under MPI"; fail=1; }
    same "2 MPI ranks" "$dir/one" "$dir/mpi"
  fi
  return 0
}
