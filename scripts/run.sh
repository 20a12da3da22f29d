#!/usr/bin/env bash
# Fresh machine to the main job: installs what is missing, builds, then runs the
# pipeline on the default config (case 2). Extra arguments go to the config choice:
#   scripts/run.sh [configs/caseN.toml]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=${1:-$root/configs/case2.toml}
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
mkdir -p "$root/results"
"$bin" evaluate --config "$config" --out "$root/results/evaluate.json"
echo "wrote $root/results/evaluate.json"
