#!/usr/bin/env bash
# The least torque limit per case (docs/collocation.md, 'The least limit'): starting
# from the minimum-effort nominal (configs/nominals/effort/), lower the limit by 10 %
# per step and re-solve from the last verified solution (a continuation), until a step
# no longer verifies.
#   scripts/least-limit.sh CASE OUT
# Writes OUT/limit-<L>.json for each verified step, OUT/least.json (the last) and
# OUT/table.md (limit, peak torque, effort, solve time, re-integrated defect).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
case_id=${1:?case 1, 2 or 3}
out=$(mkdir -p "${2:?output folder}" && cd "$2" && pwd)
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
from="$root/configs/nominals/effort/case$case_id.json"
peak=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['check']['max_torque'])" "$from")
limit=$(python3 -c "print(f'{0.9 * $peak:.2f}')")
echo "| limit [N m] | peak [N m] | effort [N^2 m^2 s] | solve [s] | defect |" > "$out/table.md"
echo "|---|---|---|---|---|" >> "$out/table.md"
while "$bin" collocate --config "$root/configs/case$case_id.toml" --from "$from" --torque-limit "$limit" \
    --smoothness 0.01 --out "$out/limit-$limit.json" --summary "$out/limit-$limit.summary.json" --max-seconds 300 --quiet; do
  python3 - "$out/limit-$limit.summary.json" "$limit" >> "$out/table.md" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {s['check']['max_torque']:.2f} | {s['objective']['effort']:.0f} | {s['solver']['seconds']:.1f} | {s['check']['max_defect']:.2g} |")
PY
  cp "$out/limit-$limit.json" "$out/least.json"
  from="$out/limit-$limit.json"
  limit=$(python3 -c "print(f'{0.9 * $limit:.2f}')")
done
echo "| $limit | no verified solution | | | |" >> "$out/table.md"
cat "$out/table.md"
