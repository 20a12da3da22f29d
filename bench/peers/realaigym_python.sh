#!/usr/bin/env bash
# Peer: DFKI's own Python benchmark code against swingup realaigym, on this machine, in one
# session (docs/realaigym.md, 'Speed'). Times RUNS of their 10-s TVLQR runs (their
# leaderboard/ROBOT/robustness_v2 setup: their plant, simulator, TVLQR + LQR) in CPU seconds,
# then swingup's whole v2 protocol with the port of that controller, and prints both and
# the ratio of CPU per protocol. Not a test.
# usage: bench/peers/realaigym_python.sh DOUBLE_PENDULUM_GIT_DIR [ROBOT] [RUNS]
#   DOUBLE_PENDULUM_GIT_DIR: a clone of github.com/dfki-ric-underactuated-lab/double_pendulum
#   (its .git) or a bare mirror; needs python3-numpy, -scipy, -sympy, -pandas, -matplotlib,
#   -yaml (scripts/setup.sh --with-peers) and a built build/app/swingup.
set -euo pipefail
git_dir=$1 robot=${2:-acrobot} runs=${3:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Their sources, the robot's leaderboard folder, the trajectory and the parameters only.
git --git-dir="$git_dir" ls-tree -r --name-only HEAD |
  grep -E "^(src/python/.*\.py|leaderboard/$robot/robustness_v2/.*\.py|data/trajectories/design_C.1/model_1.1/$robot/ilqr_1/trajectory.csv|data/system_identification/identified_parameters/design_C.1/model_1.0/model_parameters.yml)$" |
  while read -r f; do mkdir -p "$tmp/$(dirname "$f")"; git --git-dir="$git_dir" show "HEAD:$f" > "$tmp/$f"; done
con=$([ "$robot" = acrobot ] && echo con_ilqr_tvlqr || echo con_ilqr_tvlqr_lqr)
their=$(cd "$tmp/leaderboard/$robot/robustness_v2" && PYTHONPATH="$tmp/src/python" MPLBACKEND=Agg /usr/bin/python3 - "$con" "$runs" <<'PY'
import importlib, sys, time
controller = importlib.import_module(sys.argv[1]).controller
from sim_parameters import mpar, dt, t_final, x0, integrator
from double_pendulum.model.plant import DoublePendulumPlant
from double_pendulum.simulation.simulation import Simulator
sim = Simulator(plant=DoublePendulumPlant(model_pars=mpar))
cpu = []
for _ in range(int(sys.argv[2])):
    controller.init()
    c0 = time.process_time()
    sim.simulate(t0=0.0, x0=x0, tf=t_final, dt=dt, controller=controller, integrator=integrator)
    cpu.append(time.process_time() - c0)
print(sorted(cpu)[len(cpu) // 2])
PY
)
"$root/build/app/swingup" realaigym --config "$root/configs/realaigym/$robot-v2-dfki-tvlqr.toml" --out "$tmp/ours.json" --threads 2 --quiet
python3 - "$their" "$tmp/ours.json" "$robot" <<'PY'
import json, sys
their, ours, robot = float(sys.argv[1]), json.load(open(sys.argv[2])), sys.argv[3]
runs = ours["runs"]
our_cpu = ours["seconds"] * ours["threads"]  # wall time on all threads: an upper bound on CPU
print(json.dumps({"robot": robot, "their_cpu_seconds_per_run": their, "their_cpu_seconds_protocol": their * runs,
                  "swingup_seconds_protocol": ours["seconds"], "swingup_threads": ours["threads"],
                  "cpu_ratio": their * runs / our_cpu, "runs": runs}, indent=1))
PY
