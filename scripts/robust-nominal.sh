#!/usr/bin/env bash
# Robust nominals by the ensemble transcription (docs/collocation.md, 'Robust nominals:
# an ensemble transcription'): re-solve a case's minimum-effort nominal with perturbed
# plants that fly it under its TVLQR, then fly the TVLQR on the start and on the result
# over TRIALS plants at +-5 % and +-10 % mass and inertia, the actuator limit in the plant.
#   scripts/robust-nominal.sh CASE OUT [TRIALS [collocate options...]]
# CASE: 1, 2 or 3; OUT: a folder for robust.json (copy it to configs/nominals/caseN.json
# to ship it), its summary, the sweep and table.md. The start is
# configs/nominals/effort/caseN.json unless SWINGUP_FROM names another nominal file.
# Deterministic: the same arguments and build give the same nominal and table.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/scripts/lib/mass_inertia_sweep.sh"
case_id=${1:?case 1, 2 or 3}
out=$(mkdir -p "${2:?output folder}" && cd "$2" && pwd)
trials=${3:-400}
shift $(( $# < 3 ? $# : 3 ))
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
from=${SWINGUP_FROM:-$root/configs/nominals/effort/case$case_id.json}
cp "$from" "$out/start.json"
members=(--robust-members 6)  # the default ensemble, unless the options name one
for a in "$@"; do [ "$a" = --robust-members ] && members=(); done
if [ ! -f "$out/robust.json" ]; then
  "$bin" collocate --config "$root/configs/limited/case$case_id.toml" --from "$out/start.json" --out "$out/robust.json" \
    --summary "$out/robust.summary.json" "${members[@]}" "$@"
fi
for n in start robust; do
  printf 'include = "%s"\n[case]\nname = "case%s-%s"\n[trajectory]\nnominal = "%s.json"\n' \
    "$root/configs/limited/case$case_id.toml" "$case_id" "$n" "$n" > "$out/$n.toml"
done
write_mass_inertia_sweep "robust-case$case_id" "$trials" "$out/sweep.toml" start.toml robust.toml
rm -rf "$out/sweep"
"$bin" sweep --config "$out/sweep.toml" --out "$out/sweep" --quiet
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
cells = json.load(open(f"{out}/sweep/summary.json"))["cells"]
def cell(name, level):
    c = [c for c in cells if c["case"].endswith("-" + name) and abs(c["level"] - level) < 1e-9][0]
    return f"{c['successes']}/{c['trials']} [{c['ci95'][0]:.2f}, {c['ci95'][1]:.2f}]"
with open(f"{out}/table.md", "w") as f:
    f.write("| nominal | max torque [N m] | effort [N^2 m^2 s] | open-loop terminal error (L1) | solve [s] | TVLQR +-5 % | TVLQR +-10 % |\n")
    f.write("|---|---|---|---|---|---|---|\n")
    for name in ("start", "robust"):
        j = json.load(open(f"{out}/{name}.json"))
        seconds = sum(r["seconds"] for r in j["robust"]["rounds"]) if "robust" in j else j["solver"]["seconds"]
        label = "ensemble" if "robust" in j else "minimum effort"
        f.write(f"| {label} | {j['check']['max_torque']:.1f} | {j['objective']['effort']:.0f} | "
                f"{j['check']['terminal_error_l1']:.2g} | {seconds:.0f} | {cell(name, 5)} | {cell(name, 10)} |\n")
print(open(f"{out}/table.md").read())
PY
