#!/usr/bin/env bash
# Torque limit against TVLQR success (docs/collocation.md, 'The least limit'): each
# verified nominal of scripts/least-limit.sh, flown by the TVLQR on an arm whose actuator
# has exactly that limit, over TRIALS plants at +-5 % and +-10 % mass and inertia.
#   scripts/limit-tradeoff.sh CASE DIR [TRIALS]
# DIR: the output folder of scripts/least-limit.sh; writes DIR/tradeoff.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/scripts/lib/mass_inertia_sweep.sh"
case_id=${1:?case 1, 2 or 3}
dir=$(cd "${2:?least-limit output folder}" && pwd)
trials=${3:-100}
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
mkdir -p "$dir/tradeoff"
cases=()
for f in "$dir"/limit-*.json; do  # the verified nominals (a failed step leaves only its summary)
  [[ $f == *.summary.json ]] && continue
  limit=$(basename "$f" .json); limit=${limit#limit-}
  printf 'include = "%s"\n[case]\nname = "case%s-L%s"\n[trajectory]\nnominal = "%s"\n[actuator]\ntorque_limit = %s\n' \
    "$root/configs/limited/case$case_id.toml" "$case_id" "$limit" "$dir/limit-$limit.json" "$limit" > "$dir/tradeoff/L$limit.toml"
  cases+=("tradeoff/L$limit.toml")
done
write_mass_inertia_sweep "tradeoff-case$case_id" "$trials" "$dir/tradeoff.toml" "${cases[@]}"
"$bin" sweep --config "$dir/tradeoff.toml" --out "$dir/tradeoff-sweep" --quiet
python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
cells = json.load(open(f"{d}/tradeoff-sweep/summary.json"))["cells"]
rows = {}
for c in cells:
    L = float(c["case"].split("-L")[1])
    rows.setdefault(L, {})[c["level"]] = (c["successes"], c["trials"], c["ci95"])
with open(f"{d}/tradeoff.md", "w") as f:
    f.write("| torque limit = actuator [N m] | TVLQR +-5 % | TVLQR +-10 % |\n|---|---|---|\n")
    for L in sorted(rows, reverse=True):
        r = rows[L]
        cell = lambda lv: f"{r[lv][0]}/{r[lv][1]} [{r[lv][2][0]:.2f}, {r[lv][2][1]:.2f}]"
        f.write(f"| {L:g} | {cell(5.0)} | {cell(10.0)} |\n")
print(open(f"{d}/tradeoff.md").read())
PY
