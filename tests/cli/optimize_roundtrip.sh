#!/usr/bin/env bash
# A short case-2 optimisation improves f, writes the documented JSON, and its output
# round-trips through `evaluate --params`: the same f_verified (evaluate's headline f) and
# the same working f within 1e-9.
set -eu
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" optimize --config "$configs/case2.toml" --out "$tmp/opt.json" --mode paper --generations 25 --seed 3 --threads 2 --quiet
"$bin" evaluate --config "$configs/case2.toml" --params "$tmp/opt.json" --out "$tmp/ev.json" --quiet
python3 - "$tmp/opt.json" "$tmp/ev.json" <<'PY'
import json, sys
o, e = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("params", "f", "f_wrapped", "f_verified", "mode", "seed", "threads", "generations",
          "evaluations", "seconds", "history"):
    assert k in o, f"missing {k}"
h = o["history"]
assert len(h) == o["generations"] + 1, (len(h), o["generations"])
assert all(b <= a for a, b in zip(h, h[1:])), "history must not increase"
assert h[-1] < h[0], f"no improvement: {h[0]} -> {h[-1]}"
assert o["mode"] == "paper" and o["seed"] == 3 and o["threads"] == 2
# evaluate's headline f is the converged one, optimize's f_verified; its working f is optimize's f.
assert abs(o["f_verified"] - e["f"]) <= 1e-12 * max(1.0, abs(e["f"])), (o["f_verified"], e["f"])
assert abs(o["f"] - e["f_working"]) <= 1e-9, (o["f"], e["f_working"])
assert abs(o["f"] - h[-1]) <= 1e-9, (o["f"], h[-1])
print(f"ok: f {h[0]:.4f} -> {h[-1]:.4f}, evaluate --params gives {e['f']:.12g}")
PY
# Same seed, 1 thread: the same numbers.
# Not quiet: the summary line's headline f is the converged one, f_verified.
"$bin" optimize --config "$configs/case2.toml" --out "$tmp/opt1.json" --mode paper --generations 25 --seed 3 --threads 1 > "$tmp/stdout"
python3 -c "import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:3]); assert a['history']==b['history'] and a['params']==b['params'], 'threads changed the result'; print('ok: 1 and 2 threads identical')" "$tmp/opt.json" "$tmp/opt1.json"
python3 - "$tmp/opt1.json" "$tmp/stdout" <<'PY'
import json, re, sys
o, line = json.load(open(sys.argv[1])), open(sys.argv[2]).read()
m = re.search(r": f = (\S+) \(verify tolerance; working tolerance (\S+),", line)
assert m, line
assert float(m.group(1)) == float(f"{o['f_verified']:.6g}"), (m.group(1), o["f_verified"])
assert float(m.group(2)) == float(f"{o['f']:.6g}"), (m.group(2), o["f"])
print("ok: the summary leads with f_verified", m.group(1))
PY
