#!/usr/bin/env bash
# The paper's closed-loop studies (docs/results.md, 'Closed loop'), written to results/closed-loop/:
#   A. cases 1-3 with the configs' (optimised) vectors, NFTSMC and SMC + LQR;
#   B. Table 3: fluctuation after the switch, NFTSMC (eq. 35) vs SMC (eq. 36), case 2;
#   C. Fig. 8: 0.5 N m step on joint 1 for t in [1, 2] s (configs/studies/fig8-disturbance.toml);
#   D. the control rate: 1, 10, 100 kHz and continuous; time and state switch.
# Then results/closed-loop/tables.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin="${SWINGUP_BUILD_DIR:-$root/build}/app/swingup"
out="$root/results/closed-loop"
mkdir -p "$out"
# The paper's studies fly the shipped nominals' 132-396 N m: the actuator limit (186 N m,
# [actuator] of the case configs) is off here, as the paper's simulations had none.
sim() { local name=$1; shift; "$bin" simulate --quiet --torque-limit 0 --out "$out/$name.json" "$@"; }
for c in 1 2 3; do
  for law in nftsmc smc; do sim "A-case$c-$law" --config "$root/configs/case$c.toml" --controller "$law"; done
done
for law in nftsmc smc; do
  sim "B-case2-$law" --config "$root/configs/case2.toml" --controller "$law" --trace "$out/B-case2-$law.csv"
  sim "C-fig8-$law" --config "$root/configs/studies/fig8-disturbance.toml" --controller "$law" --trace "$out/C-fig8-$law.csv"
  for rate in 1000 10000 100000 0; do
    for sw in time state; do sim "D-case2-$law-$rate-$sw" --config "$root/configs/case2.toml" --controller "$law" --rate "$rate" --switch "$sw"; done
    sim "D-fig8-$law-$rate" --config "$root/configs/studies/fig8-disturbance.toml" --controller "$law" --rate "$rate"
  done
done
python3 "$root/scripts/closed_loop_tables.py" "$out" > "$out/tables.md.tmp"
mv "$out/tables.md.tmp" "$out/tables.md"
cat "$out/tables.md"
