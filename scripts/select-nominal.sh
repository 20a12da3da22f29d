#!/usr/bin/env bash
# Robust nominals by selection (docs/collocation.md, 'Robust nominals'): collocate a
# case's swing-up from several deterministic starts, fly the TVLQR on each candidate
# over a small Monte Carlo of mass and inertia errors with the actuator limit on, and
# keep the candidate that succeeds most often at the larger error.
#   scripts/select-nominal.sh CASE OUT [TRIALS]
# CASE: 1, 2 or 3 (configs/caseN.toml); OUT: a folder for the candidates, their sweep,
# table.md and best.json (configs/nominals/effort/caseN.json is the one kept).
# Candidates: (smoothness 0 | 0.01 s^2) x (the eq. (6) start | seeded restarts 1, 2 with
# a 30 N m torque perturbation). Deterministic: the same CASE and build give the same table.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/scripts/lib/mass_inertia_sweep.sh"
case_id=${1:?case 1, 2 or 3}
out=$(mkdir -p "${2:?output folder}" && cd "$2" && pwd)
trials=${3:-100}
bin="${SWINGUP_BUILD_DIR:-$root/build}/app"
cfg="$root/configs/case$case_id.toml"
mkdir -p "$out/candidates"
names=()
for smooth in 0 0.01; do
  for seed in 0 1 2; do
    name="s${smooth}-r${seed}"
    noise=$([ "$seed" = 0 ] && echo 0 || echo 30)
    if [ ! -f "$out/candidates/$name.json" ]; then
      "$bin/swingup" collocate --config "$cfg" --out "$out/candidates/$name.json" --summary "$out/candidates/$name.summary.json" \
        --smoothness "$smooth" --seed "$((seed > 0 ? seed : 1))" --guess-noise "$noise" --max-seconds 300 \
        || { echo "candidate $name: no verified nominal (see above)"; continue; }
    fi
    printf 'include = "%s"\n[case]\nname = "case%s-%s"\n[trajectory]\nnominal = "%s.json"\n' \
      "$root/configs/limited/case$case_id.toml" "$case_id" "$name" "$name" \
      > "$out/candidates/$name.toml"
    names+=("$name")
  done
done
[ ${#names[@]} -gt 0 ] || { echo "no candidate verified" >&2; exit 1; }
cands=()
for n in "${names[@]}"; do cands+=("candidates/$n.toml"); done
write_mass_inertia_sweep "select-case$case_id" "$trials" "$out/sweep.toml" "${cands[@]}"
"$bin/swingup" sweep --config "$out/sweep.toml" --out "$out/sweep" --quiet
python3 - "$out" "${names[@]}" <<'PY'
import json, shutil, sys
out, names = sys.argv[1], sys.argv[2:]
cells = json.load(open(f"{out}/sweep/summary.json"))["cells"]
def rate(name, level):
    c = [c for c in cells if c["case"].endswith("-" + name)]
    c = [x for x in c if abs(x["level"] - level) < 1e-9]
    return c[0]["successes"], c[0]["trials"]
rows = []
for n in names:
    s = json.load(open(f"{out}/candidates/{n}.summary.json"))
    rows.append((n, s["check"]["max_torque"], s["objective"]["effort"], s["solver"]["seconds"], rate(n, 5), rate(n, 10)))
best = max(rows, key=lambda r: (r[5][0], r[4][0], -r[1]))
with open(f"{out}/table.md", "w") as f:
    f.write("| candidate | max torque [N m] | effort [N^2 m^2 s] | solve [s] | TVLQR +-5 % | TVLQR +-10 % |\n|---|---|---|---|---|---|\n")
    for r in rows:
        mark = " (kept)" if r is best else ""
        f.write(f"| {r[0]}{mark} | {r[1]:.1f} | {r[2]:.0f} | {r[3]:.1f} | {r[4][0]}/{r[4][1]} | {r[5][0]}/{r[5][1]} |\n")
shutil.copyfile(f"{out}/candidates/{best[0]}.json", f"{out}/best.json")
print(open(f"{out}/table.md").read())
PY
