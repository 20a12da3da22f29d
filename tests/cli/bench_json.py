#!/usr/bin/env python3
"""Writes synthetic Google Benchmark JSON (as scripts/bench.sh writes it: every
repetition, then the aggregates) for the benchmark tests, so that they never run a
real benchmark.
  bench_json.py OUT.json [--seed S] [--reps N] [--noise F] [--scale NAME=FACTOR ...]
Benchmarks BM_A (100 ns), BM_B (50 us) and BM_C (12 ms); each repetition is
base * factor * (1 + uniform(-noise, noise))."""
import argparse, json, random, statistics

BASE = (("BM_A", 100.0, "ns"), ("BM_B", 50.0, "us"), ("BM_C", 12.0, "ms"))


def run(seed, reps, noise, scales):
    rnd = random.Random(seed)
    rows = []
    for name, base, unit in BASE:
        times = []
        for r in range(reps):
            t = base * scales.get(name, 1.0) * (1 + rnd.uniform(-noise, noise))
            times.append(t)
            rows.append({"name": name, "family_index": 0, "per_family_instance_index": 0, "run_name": name,
                         "run_type": "iteration", "repetitions": reps, "repetition_index": r, "threads": 1,
                         "iterations": 1000, "real_time": t, "cpu_time": t, "time_unit": unit})
        for agg, f in (("mean", statistics.mean), ("median", statistics.median)):
            rows.append({"name": f"{name}_{agg}", "run_name": name, "run_type": "aggregate", "repetitions": reps,
                         "threads": 1, "aggregate_name": agg, "iterations": reps, "real_time": f(times),
                         "cpu_time": f(times), "time_unit": unit})
    return {"context": {"date": "2024-01-01T03:00:00+00:00", "host_name": "x", "executable": "swingup_bench",
                        "num_cpus": 2, "mhz_per_cpu": 1, "cpu_scaling_enabled": False, "caches": [],
                        "library_build_type": "release"},
            "benchmarks": rows}


def write(path, seed=1, reps=9, noise=0.02, scales=None):
    json.dump(run(seed, reps, noise, scales or {}), open(path, "w"), indent=1)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--reps", type=int, default=9)
    ap.add_argument("--noise", type=float, default=0.02)
    ap.add_argument("--scale", action="append", default=[])
    a = ap.parse_args()
    write(a.out, a.seed, a.reps, a.noise, {k: float(v) for k, v in (s.split("=") for s in a.scale)})
