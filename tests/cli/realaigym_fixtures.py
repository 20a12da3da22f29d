#!/usr/bin/env python3
"""The RealAIGym fixtures (tests/data/realaigym/, scripts/realaigym_fixtures.py; docs/plants.md,
'RealAIGym's published results'): each names its source, holds the v2 protocol's run counts,
and its published category scores follow from its per-run successes by their rule: the
fraction of successful runs, a level with repetitions counting as a success when more than
half of them succeed."""
import glob
import json
import sys

root = sys.argv[1]
files = sorted(glob.glob(root + "/tests/data/realaigym/*-v2.json"))
fail = 0
if len(files) < 2:
    print("FAIL: expected the acrobot's and the pendubot's fixtures, found", files)
    sys.exit(1)
for f in files:
    d = json.load(open(f))
    src, R, s = d["source"], d["results"], d["scores"]
    assert src["repository"].endswith("real_ai_gym_leaderboard") and len(src["commit"]) == 40, f
    model = [x for p in R["model_robustness"].values() for x in p["successes"]]
    noise = R["meas_noise_robustness"]["None"]["successes"]
    unoise = R["u_noise_robustness"]["successes"]
    majority = lambda levels: sum(1 for runs in levels if sum(runs) > len(runs) / 2) / len(levels)
    fraction = lambda runs: sum(runs) / len(runs)
    counts = {"model": len(model), "measurement_noise": sum(map(len, noise)), "u_noise": sum(map(len, unoise)),
              "u_responsiveness": len(R["u_responsiveness_robustness"]["successes"]),
              "delay": len(R["delay_robustness"]["successes"]), "perturbation": len(R["perturbation_robustness"]["successes"])}
    want = {"model": 210, "measurement_noise": 210, "u_noise": 210, "u_responsiveness": 21, "delay": 21, "perturbation": 50}
    score = {"model": fraction(model), "measurement_noise": majority(noise), "u_noise": majority(unoise),
             "u_responsiveness": fraction(R["u_responsiveness_robustness"]["successes"]),
             "delay": fraction(R["delay_robustness"]["successes"]), "perturbation": fraction(R["perturbation_robustness"]["successes"])}
    for k in want:
        if counts[k] != want[k]:
            print(f"FAIL: {f}: {k} has {counts[k]} runs, the v2 protocol {want[k]}")
            fail = 1
        if abs(score[k] - s[k]) > 1e-12:
            print(f"FAIL: {f}: {k} scores {score[k]} from its runs, published {s[k]}")
            fail = 1
    overall = sum(s.values()) / len(s)
    print(f"ok   {d['robot']} {d['controller']}: {sum(counts.values())} runs, the six scores recomputed, overall {overall:.3f}")
sys.exit(fail)
