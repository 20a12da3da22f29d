#!/usr/bin/env bash
# The fast path's accuracy guard (docs/performance.md, 'Accuracy of the fast path'): the
# same sweep trials, drawn like the nightly's, on the reference integrator (ARKODE's
# adaptive pair at the cases' rtol), on the reference at a 100x tighter tolerance (how
# much the reference itself decides, the floor), and on the fast path at each number
# of RK4 steps per sample (S, or S/B: S before the switch, B after). Prints, per variant, how many trials it classifies as the
# reference does (success / failure), overall and per pipeline, and, where both succeed,
# how far its state at t_s and its final |q - q*|_1 are from the reference's, and writes
# OUT/agreement.json and OUT/agreement.md. The fast path runs its trials in lanes (sweep
# --lanes 4, the default; docs/performance.md, 'Trials in lanes'); its rows are also run one
# at a time (--lanes 1) and must be the same bytes, or the script fails.
#   scripts/fast-vs-reference.sh [--config SWEEP] [--trials N] [--steps "1 2 4/1"]
#                                [--seed S] [--threads T] [--out DIR] [--require PCT] [--no-floor]
# --trials is per cell (default 8: 2,592 trials on the nightly's 324 cells); --require
# makes the exit status 1 when the fast path at the cases' own steps per sample agrees
# in fewer than PCT % of the trials, and --no-floor skips the tight reference (the
# ctest's small version uses both).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=$root/configs/nightly.toml trials=8 steps="1 2 4 2/1 4/1 4/2" seed=1 threads=0 out=$root/results/fast-vs-reference require= floor=1
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --require) require=$2; shift 2 ;;
    --no-floor) floor=; shift ;;
    *) echo "fast-vs-reference.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
bin=${SWINGUP_BIN:-${SWINGUP_BUILD_DIR:-$root/build}/app/swingup}
mkdir -p "$out"
out=$(cd "$out" && pwd)

# One sweep config per variant: the given sweep with its cases made absolute (the
# variant lives in OUT) and the integrator keys of [sweep] overriding the cases'.
variant() {  # name, extra [sweep] lines
  python3 - "$config" "$out/$1.toml" "$1" "$trials" "$2" <<'PY'
import os, sys, tomllib
src, dst, name, trials, extra = sys.argv[1:]
cfg = tomllib.load(open(src, "rb"))
base = os.path.dirname(src)
cases = [c if c.startswith("/") else os.path.join(base, c) for c in cfg["sweep"]["cases"]]
with open(dst, "w") as f:
    f.write(f'include = "{src}"\n[sweep]\nname = "{name}"\ntrials = {trials}\n')
    f.write("cases = [" + ", ".join(f'"{c}"' for c in cases) + "]\n" + extra.replace(";", "\n") + "\n")
PY
  "$bin" sweep --config "$out/$1.toml" --out "$out/$1" --seed "$seed" --threads "$threads" --quiet
}
variant reference 'integrator = "reference"'
names=()
if [ -n "$floor" ]; then
  variant reference-tight "integrator = \"reference\";rtol = 1e-10;atol = 1e-10"
  names+=(reference-tight)
fi
for s in $steps; do  # S (before and after the switch) or S/B (B after it)
  b=${s#*/} s=${s%/*}
  variant "fixed-$s-$b" "integrator = \"fixed\";steps_per_sample = $s;balance_steps_per_sample = $b"
  names+=("fixed-$s-$b")
done
variant fixed-default 'integrator = "fixed"'  # each case's own steps_per_sample
names+=(fixed-default)
# The same sweep in 4 lanes and one trial at a time: the lanes change no byte of a row.
for w in 1 4; do
  rm -rf "$out/fixed-default-lanes$w"
  "$bin" sweep --config "$out/fixed-default.toml" --out "$out/fixed-default-lanes$w" --seed "$seed" --threads "$threads" --quiet --lanes $w
done
if ! cmp -s "$out/fixed-default-lanes1/trials.jsonl.gz" "$out/fixed-default-lanes4/trials.jsonl.gz"; then
  echo "fast-vs-reference: the fast path's rows in lanes differ from its rows one at a time" >&2
  exit 1
fi
echo "fast path in 4 lanes and one at a time: the same rows, byte for byte ($(zcat "$out/fixed-default-lanes4/trials.jsonl.gz" | wc -l) trials)"

python3 - "$out" "${require:-0}" "${names[@]}" <<'PY'
import gzip, json, os, sys
out, require, names = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
def rows(name):
    r = {}
    for line in gzip.open(os.path.join(out, name, "trials.jsonl.gz"), "rt"):
        j = json.loads(line)
        m = j["metrics"]
        r[(j["cell"], j["trial"])] = (j["success"], m["state_error_at_switch"], m["final_error_l1"])
    return r
ref_rows = rows("reference")
ref = {k: v[0] for k, v in ref_rows.items()}
def apart(v):  # where both succeed: how far the state at t_s and the final |q - q*|_1 are from the reference's
    both = [k for k in ref_rows if ref_rows[k][0] and v[k][0]]
    at_switch = sorted(max(abs(a - b) for a, b in zip(v[k][1], ref_rows[k][1])) for k in both)
    final = sorted(abs(v[k][2] - ref_rows[k][2]) for k in both)
    if not both:
        return {"trials": 0}
    return {"trials": len(both), "state_at_switch_median": at_switch[len(both) // 2], "final_error_l1_median": final[len(both) // 2],
            "final_error_l1_max": final[-1], "final_within_1e-6_percent": 100.0 * sum(f <= 1e-6 for f in final) / len(both)}
def close_cells(a):  # the table's two both-succeed columns ("-" where no trial succeeds on both sides)
    if not a["trials"]:
        return "- | -"
    return f"{a['final_within_1e-6_percent']:.2f} % | {a['state_at_switch_median']:.1e} / {a['final_error_l1_median']:.1e}"
result = {"trials": len(ref), "reference_successes": sum(ref.values()), "variants": {}}
lines = ["| variant | agree | disagree | agreement | successes | both succeed: final error within 1e-6 | median apart at t_s / at the end | per pipeline (agreement) |",
         "|---|---|---|---|---|---|---|---|"]
for n in names:
    full = rows(n)
    assert full.keys() == ref.keys(), f"{n}: not the same trials as the reference"
    near = apart(full)
    v = {k: x[0] for k, x in full.items()}
    dis = [k for k in ref if v[k] != ref[k]]
    per = {}
    for k in ref:
        p = k[0].split("/")[0]
        a = per.setdefault(p, [0, 0])
        a[0] += v[k] == ref[k]
        a[1] += 1
    pct = 100.0 * (len(ref) - len(dis)) / len(ref)
    result["variants"][n] = {"agreement_percent": pct, "disagreements": len(dis), "successes": sum(v.values()),
                             "disagreeing_trials": [f"{c}#{t}" for c, t in sorted(dis)],
                             "both_succeed": near,
                             "per_pipeline": {p: 100.0 * a[0] / a[1] for p, a in per.items()}}
    pp = ", ".join(f"{p} {100.0 * a[0] / a[1]:.2f} %" for p, a in sorted(per.items()))
    lines.append(f"| {n} | {len(ref) - len(dis)} | {len(dis)} | {pct:.2f} % | {sum(v.values())} | {close_cells(near)} | {pp} |")
text = f"{len(ref)} trials; the reference (ARKODE, the cases' rtol) succeeds in {sum(ref.values())}.\n\n" + "\n".join(lines) + "\n"
for name, body in (("agreement.json", json.dumps(result, indent=1)), ("agreement.md", text)):
    with open(os.path.join(out, name + ".tmp"), "w") as f:
        f.write(body)
    os.replace(os.path.join(out, name + ".tmp"), os.path.join(out, name))
print(text, end="")
got = result["variants"]["fixed-default"]["agreement_percent"]
if got < require:
    print(f"fast-vs-reference: the fast path agrees in {got:.2f} % of the trials; required {require} %", file=sys.stderr)
    sys.exit(1)
PY
