#!/usr/bin/env bash
# The APP's golden outputs (docs/architecture.md, 'Golden outputs'): the figures a refactor
# must not move. Writes into OUT_DIR what the ctest `golden.app` compares with
# tests/golden/: evaluate on the three cases and on the three torque-limited cases (the
# shipped nominals' checks), the smoke sweep's summary and the rows of shard 1/20 of
# the nightly sweep.
#   scripts/golden.sh SWINGUP OUT_DIR           write the outputs
#   scripts/golden.sh SWINGUP --update          rewrite tests/golden/ (after a change
#                                               that is meant to move the numbers)
set -eu
bin=$1 out=$2
repo=$(cd "$(dirname "$0")/.." && pwd)
if [ "$out" = --update ]; then
  out=$(mktemp -d); trap 'rm -rf "$out"' EXIT; update=1
else
  update=0; mkdir -p "$out"
fi
cd "$repo"
for c in 1 2 3; do
  "$bin" evaluate --config configs/case$c.toml --out "$out/evaluate_case$c.json" --quiet
  "$bin" evaluate --config configs/limited/case$c.toml --out "$out/evaluate_limited_case$c.json" --quiet
done
"$bin" sweep --config configs/smoke.toml --out "$out/smoke" --threads 2 --quiet
cp "$out/smoke/summary.json" "$out/smoke_summary.json"
"$bin" sweep --config configs/nightly.toml --shard 1/20 --out "$out/nightly" --threads 2 --quiet
cp "$out/nightly/trials.jsonl.gz" "$out/nightly_shard1of20.jsonl.gz"
rm -rf "$out/smoke" "$out/nightly"
if [ $update = 1 ]; then
  cp "$out"/*.json "$out"/*.jsonl.gz tests/golden/
  echo "tests/golden/ rewritten at $(git rev-parse --short HEAD 2>/dev/null || echo "an unknown revision")"
fi
