#!/usr/bin/python3
"""Converts DFKI's published RealAIGym robustness results (v2) into JSON test fixtures.

Run once by a developer, not by the build or the tests (which read the JSON):

    /usr/bin/python3 scripts/realaigym_fixtures.py GIT_DIR [COMMIT]

GIT_DIR is a clone of github.com/dfki-ric-underactuated-lab/real_ai_gym_leaderboard (a
bare one will do: files are read with `git show COMMIT:path`); COMMIT defaults to HEAD.
Debian's python3-numpy (to unpickle their arrays) and python3-yaml are what it needs.
Writes tests/data/realaigym/<robot>-<controller>-v2.json for the entries below: their
benchmark_results.pkl (per-run successes and costs of every category), scores.yml and
benchmark_parameters.yml, with the source repository, commit and paths recorded.
Data by the DFKI RIC Underactuated Robotics Lab (RealAIGym leaderboards), shipped with
attribution.
"""
import json
import os
import pickle
import subprocess
import sys

import numpy as np
import yaml

REPO = "github.com/dfki-ric-underactuated-lab/real_ai_gym_leaderboard"
ENTRIES = [("acrobot", "ilqr_tvlqr", "tvlqr"), ("pendubot", "ilqr_tvlqr_lqr", "tvlqr")]


def show(git_dir, commit, path):
    return subprocess.run(["git", "-C", git_dir, "show", f"{commit}:{path}"], check=True, capture_output=True).stdout


def plain(x):
    """numpy arrays and scalars as lists and numbers, recursively; keys as strings."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, (np.bool_,)):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating):
        return float(x)
    return x


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    git_dir = sys.argv[1]
    commit = subprocess.run(["git", "-C", git_dir, "rev-parse", sys.argv[2] if len(sys.argv) == 3 else "HEAD"],
                            check=True, capture_output=True, text=True).stdout.strip()
    out_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "realaigym")
    os.makedirs(out_dir, exist_ok=True)
    for robot, folder, name in ENTRIES:
        base = f"data/{robot}/robustness_v2/{folder}"
        doc = {
            "source": {"repository": REPO, "commit": commit, "folder": base,
                       "attribution": "DFKI RIC Underactuated Robotics Lab, RealAIGym leaderboards"},
            "robot": robot,
            "controller": folder,
            "scores": yaml.safe_load(show(git_dir, commit, base + "/scores.yml")),
            "parameters": yaml.safe_load(show(git_dir, commit, base + "/benchmark_parameters.yml")),
            "results": plain(pickle.loads(show(git_dir, commit, base + "/benchmark_results.pkl"))),
        }
        path = os.path.join(out_dir, f"{robot}-{name}-v2.json")
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(doc, f, indent=None, separators=(",", ":"), sort_keys=True)
            f.write("\n")
        os.replace(tmp, path)
        print(f"{path}: {os.path.getsize(path)} bytes")


if __name__ == "__main__":
    main()
