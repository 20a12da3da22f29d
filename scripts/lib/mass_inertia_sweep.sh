# Sourced by select-nominal.sh and limit-tradeoff.sh: writes a sweep config that flies
# the TVLQR over uniform +-5 % and +-10 % mass and inertia errors on the given cases.
#   write_mass_inertia_sweep NAME TRIALS OUT.toml CASE.toml...   (cases relative to OUT's folder)
write_mass_inertia_sweep() {
  local name=$1 trials=$2 out=$3
  shift 3
  local cases
  cases=$(printf '"%s", ' "$@")
  cat > "$out" <<TOML
[sweep]
name = "$name"
cases = [${cases%, }]
pipelines = ["tvlqr"]
levels = [5, 10]
trials = $trials
mode = "joint"
distribution = "uniform"
[perturbations]
mass = 1.0
inertia = 1.0
[[scenario]]
name = "none"
TOML
}
