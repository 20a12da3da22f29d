#!/usr/bin/env bash
# The small version of the fast path's accuracy guard: one trial per cell of the nightly
# sweep (324 trials, every pipeline, case, level and scenario) on the reference and on
# the fast path at the cases' steps per sample; at least 99.5 % must classify alike.
# The full study (2,592 trials) is scripts/fast-vs-reference.sh; docs/performance.md.
set -euo pipefail
bin=$1 root=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
SWINGUP_BIN=$bin bash "$root/scripts/fast-vs-reference.sh" --trials 1 --steps "" --no-floor --threads 2 --out "$tmp" --require 99.5
python3 - "$tmp/agreement.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
assert a["trials"] == 324, a["trials"]
assert set(a["variants"]) == {"fixed-default"}, a["variants"].keys()
print("fast path agreement:", a["variants"]["fixed-default"]["agreement_percent"], "%")
PY
