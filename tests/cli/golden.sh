#!/usr/bin/env bash
# The APP does not move: today's outputs against tests/golden/ (docs/architecture.md,
# 'Golden outputs'), every number within 1e-12 relative.
set -eu
bin=$1 repo=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bash "$repo/scripts/golden.sh" "$bin" "$tmp/new"
python3 "$repo/tests/cli/golden_compare.py" "$repo/tests/golden" "$tmp/new"
# The comparison itself can fail: one number moved by 1e-9 relative is refused.
python3 - "$repo/tests/golden/evaluate_case1.json" "$tmp/planted" <<'PY'
import json, os, sys
d = json.load(open(sys.argv[1]))
d["f"] *= 1 + 1e-9
os.makedirs(sys.argv[2])
json.dump(d, open(os.path.join(sys.argv[2], "evaluate_case1.json"), "w"))
PY
mkdir -p "$tmp/one" && cp "$repo/tests/golden/evaluate_case1.json" "$tmp/one/"
if python3 "$repo/tests/cli/golden_compare.py" "$tmp/one" "$tmp/planted" >/dev/null; then
  echo "a planted difference of 1e-9 relative passed the comparison" >&2; exit 1
fi
echo "ok: golden outputs hold; a planted difference is caught"
