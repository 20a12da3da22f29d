#!/usr/bin/env python3
"""The torque pulses of DFKI's published v2 perturbation runs, from the fixtures that
scripts/realaigym_fixtures.py converted (tests/data/realaigym/ROBOT-tvlqr-v2.json), as the
pulse files `swingup realaigym` replays (configs/realaigym/pulses/; docs/realaigym.md,
'Their TVLQR').  Usage: python3 scripts/realaigym_pulses.py [REPO_ROOT]"""
import json
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
for robot in ("acrobot", "pendubot"):
    fixture = json.load(open(os.path.join(root, "tests", "data", "realaigym", f"{robot}-tvlqr-v2.json")))
    p = fixture["results"]["perturbation_robustness"]
    runs = [{"mu": m, "sigma": s, "amplitude": a} for m, s, a in zip(p["mu_list"], p["sigma_list"], p["amplitudes_list"])]
    out = {"kind": "realaigym-pulses", "robot": robot, "source": fixture["source"],
           "note": "per run and joint (rows: joint 1, joint 2): a exp(-(t - mu)^2 / (2 sigma^2)) [N m]", "runs": runs}
    path = os.path.join(root, "configs", "realaigym", "pulses", f"{robot}-v2-published.json")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)
    print(f"{path}: {len(runs)} runs")
