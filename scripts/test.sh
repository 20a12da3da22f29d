#!/usr/bin/env bash
# Fresh machine to test results: installs what is missing, builds, runs every test.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" --with-bench-tools --with-mpi --with-browser   # the tests include the slow-down criterion against compare.py, MPI and the report in Chromium
"$root/scripts/build.sh"
cd "${SWINGUP_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "$(nproc)"
