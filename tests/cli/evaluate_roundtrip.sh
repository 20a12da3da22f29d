#!/usr/bin/env bash
# evaluate --out writes the documented JSON; feeding it back through --params gives
# the same f to 1e-9.
set -eu
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for c in 1 2 3; do
  "$bin" evaluate --config "$configs/case$c.toml" --out "$tmp/a.json" --quiet
  "$bin" evaluate --config "$configs/case$c.toml" --params "$tmp/a.json" --out "$tmp/b.json" --quiet
  python3 - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for key in ("f", "f_wrapped", "ts", "state_at_ts", "params"):
    assert key in a, f"missing {key}"
eq6 = {"ts", "A1", "A2", "t1", "t2", "s1", "s2", "k"}
# The terminal correction (beyond the paper) comes as a pair of keys, or not at all.
assert set(a["params"]) in (eq6, eq6 | {"correction", "correction_power"}), a["params"]
assert a["params"] == b["params"], (a["params"], b["params"])
assert len(a["state_at_ts"]) == 6
assert math.isfinite(a["f"]) and a["f"] >= a["f_wrapped"] - 1e-12
assert abs(a["f"] - b["f"]) <= 1e-9, (a["f"], b["f"])
print(f"ok f = {a['f']:.9g}, f_wrapped = {a['f_wrapped']:.9g}")
PY
done
