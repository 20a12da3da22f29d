#!/usr/bin/env bash
# Hardening, round 3 (docs/architecture.md, 'Rules the code keeps'): one section per class
# of hostile input, each failing on the code before it. Names are data (no command runs
# on a name's behalf, in a config or in a sweep directory's files); JSON nested beyond the
# bound is exit 2 wherever it is read; no temporary or lock is written through a planted
# link; a device, a FIFO or an oversized file is refused before it is read; no numeric
# flag accepts NaN or infinity; work is bounded before it starts; a nominal is checked
# against its case wherever it is read or written; the nightly index and the report stand
# link loops, nights centuries apart and metrics near the largest double.
set -u
bin=$1 configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # what, expected exit code, words the message must hold, -- command...
  local what=$1 code=$2; shift 2
  local words=()
  while [ "$1" != "--" ]; do words+=("$1"); shift; done
  shift
  timeout 60 "$@" >/dev/null 2>"$tmp/err"; local rc=$?
  if [ $rc -ne "$code" ]; then echo "FAIL $what: exit $rc, expected $code: $(head -c 300 "$tmp/err")"; fail=1; return; fi
  for w in "${words[@]}"; do
    grep -qF -- "$w" "$tmp/err" || { echo "FAIL $what: message lacks '$w': $(head -c 300 "$tmp/err")"; fail=1; return; }
  done
  echo "ok   $what: $(head -c 160 "$tmp/err" | tr '\n' ' ')"
}
plants=$configs/plants
nominal=$configs/nominals/acrobot-ideal.json

# 1. Names are data. A name that would end gnuplot's string and run a command is refused
# in a config, and in a sweep directory's summary (report, nightly index); no file appears.
sed "s|^name = .*|name = \"x'; system('touch $tmp/PWNED')\"|; s|\"\.\./|\"$configs/|" "$configs/sweeps/cart-pole.toml" > "$tmp/name.toml"
expect "1. a sweep name with a quote" 2 "sweep.name" "names are data" -- "$bin" sweep --config "$tmp/name.toml" --out "$tmp/n" --quiet
sed "s|\"\.\./|\"$configs/|" "$configs/sweeps/cart-pole.toml" > "$tmp/ok.toml"
"$bin" sweep --config "$tmp/ok.toml" --out "$tmp/cp" --threads 2 --quiet || { echo "FAIL: the cart-pole sweep"; fail=1; }
mkdir -p "$tmp/nights/2026-12-01"
python3 - "$tmp/cp/summary.json" "$tmp/PWNED" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["config"]["pipelines"][0] = "tvlqr'\nsystem('touch %s')\n#" % sys.argv[2]
s["cells"][0]["scenario"] = "none`touch %s`" % sys.argv[2]
json.dump(s, open(sys.argv[1], "w"))
PY
cp -r "$tmp/cp/." "$tmp/nights/2026-12-01/"
expect "1. a pipeline name with a line break, in summary.json" 2 "config.pipelines[0]" "is not a name" -- "$bin" report "$tmp/cp" --out "$tmp/r.html"
expect "1. the same in a night of the nightly index" 2 "config.pipelines[0]" -- "$bin" report --index "$tmp/nights" --out "$tmp/i.html"
cp -r "$tmp/cp" "$tmp/unit" && python3 - "$tmp/unit/summary.json" "$tmp/PWNED" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["config"]["pipelines"][0] = "tvlqr"; s["cells"][0]["scenario"] = "none"
s["config"]["cases"][0]["input_unit"] = "N m'; system('touch %s'); #" % sys.argv[2]  # reaches the axes' labels
json.dump(s, open(sys.argv[1], "w"))
PY
expect "1. an input unit with a quote, in summary.json" 2 "input_unit" "allowed: \"N m\" or \"N\"" -- "$bin" report "$tmp/unit" --out "$tmp/r.html"
[ -e "$tmp/PWNED" ] && { echo "FAIL 1: a command ran on a name's behalf"; fail=1; }
[ -e "$tmp/r.html" ] || [ -e "$tmp/i.html" ] && { echo "FAIL 1: a page was written"; fail=1; }

# 2. Nested JSON: a million levels, as a nominal, a resumed manifest and a report's summary.
python3 -c "print('[' * 1000000 + ']' * 1000000)" > "$tmp/deep.json"
expect "2. a nominal nested 1e6 deep" 2 "nests arrays and objects more than 100 deep" -- "$bin" plant --config "$plants/acrobot-ideal.toml" --nominal "$tmp/deep.json" --quiet
cp -r "$tmp/cp" "$tmp/deepdir"; cp "$tmp/deep.json" "$tmp/deepdir/manifest.json"
expect "2. a manifest nested 1e6 deep, on resume" 2 "manifest.json" "more than 100 deep" -- "$bin" sweep --config "$tmp/ok.toml" --out "$tmp/deepdir" --quiet
cp "$tmp/deep.json" "$tmp/deepdir/summary.json"
expect "2. a summary nested 1e6 deep, in the report" 2 "summary.json" "more than 100 deep" -- "$bin" report "$tmp/deepdir" --out "$tmp/deep.html"

# 3. Planted links. The temporary of an output and the lock are never written through one.
echo "precious" > "$tmp/victim"
sh -c 'ln -s "$1" "$2.tmp.$$"; exec "$3" plant --config "$4" --out "$2" --quiet' sh "$tmp/victim" "$tmp/plant.json" "$bin" "$plants/acrobot-ideal.toml"
[ "$(cat "$tmp/victim")" = "precious" ] && [ -s "$tmp/plant.json" ] && [ ! -L "$tmp/plant.json" ] && echo "ok   3. a link at the output's old temporary name: the victim is intact, the output written" ||
  { echo "FAIL 3: a planted link at the temporary clobbered its target or stopped the write"; fail=1; }
mkdir -p "$tmp/locked"; ln -s "$tmp/victim" "$tmp/locked/.lock"
expect "3. a link as the lock" 2 ".lock" "is a symbolic link" -- "$bin" sweep --config "$tmp/ok.toml" --out "$tmp/locked" --quiet
[ "$(cat "$tmp/victim")" = "precious" ] || { echo "FAIL 3: the lock's link target changed"; fail=1; }

# 4. Inputs read without bound: a device, a FIFO with no writer, a sparse 3 GB file.
mkfifo "$tmp/fifo"; truncate -s 3G "$tmp/sparse.json"
expect "4. /dev/zero as a nominal" 2 "/dev/zero" "it is a device" -- "$bin" plant --config "$plants/acrobot-ideal.toml" --nominal /dev/zero --quiet
expect "4. a FIFO as a params file" 2 "it is a FIFO" -- "$bin" evaluate --config "$configs/case1.toml" --params "$tmp/fifo" --quiet
expect "4. /dev/zero as a config" 2 "/dev/zero" "allowed: a regular file" -- "$bin" sweep --config /dev/zero --out "$tmp/z" --quiet
expect "4. a sparse 3 GB nominal" 2 "3221225472 bytes" "at most 256 MiB" -- "$bin" plant --config "$plants/acrobot-ideal.toml" --nominal "$tmp/sparse.json" --quiet
expect "4. /dev/zero as a bench JSON" 2 "/dev/zero" -- "$bin" bench-compare /dev/zero /dev/zero
expect "4. a directory as a log" 2 "not a regular file" -- "$bin" replay --config "$plants/acrobot.toml" --log "$tmp" --quiet

# 6. NaN and infinity on the command line, every numeric flag through one range check.
for a in "simulate --config $configs/case1.toml --rate nan" "simulate --config $configs/case1.toml --torque-limit nan" \
         "optimize --config $configs/case1.toml --out $tmp/o.json --target nan" "bench-compare a b --alpha nan" \
         "bench-compare a b --threshold nan" "collocate --config $configs/case1.toml --out $tmp/c.json --max-defect nan" \
         "collocate --config $configs/case1.toml --out $tmp/c.json --rate inf" "replay --config $plants/acrobot.toml --log x --every nan"; do
  # shellcheck disable=SC2086
  expect "6. $a" 2 "${a##* }" "not in range" -- "$bin" $a --quiet
done
ls "$tmp"/o.json "$tmp"/c.json 2>/dev/null && { echo "FAIL 6: a result was written"; fail=1; }
# An integer flag is checked as CLI11 converts it: "010" is 8, below --samples' 10.
expect "6. roa --samples 010 (octal 8)" 2 "--samples" "not in range" -- "$bin" roa --config "$configs/case1.toml" --samples 010 --out "$tmp/roa.json" --quiet
# 5. Work bounded before it starts, on the paths that reach it.
expect "5. the APP's collocation at 1e5 Hz (250,000 samples)" 2 "rate_hz" "20000 samples" -- "$bin" collocate --config "$configs/case1.toml" --out "$tmp/c5.json" --rate 100000 --quiet
expect "5. 1e7 IDE generations (5e8 evaluations of f)" 2 "gmax" "1e8 objective evaluations" -- "$bin" optimize --config "$configs/case1.toml" --out "$tmp/o5.json" --generations 10000000 --quiet
[ -e "$tmp/c5.json" ] || [ -e "$tmp/o5.json" ] && { echo "FAIL 5: a result was written"; fail=1; }

# 7. A nominal is checked against its case wherever it is read or written.
nom=$configs/nominals/case1.json
python3 - "$nom" "$tmp/over.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["tau"][10] = 1.5 * j["torque_limit"]
json.dump(j, open(sys.argv[2], "w"))
PY
sed "s|^nominal = .*|nominal = \"$tmp/over.json\"|; s|^include = \"\(.*\)\"|include = \"$configs/limited/\1\"|" "$configs/limited/case1.toml" > "$tmp/over.toml"
expect "7. a nominal above its own torque limit" 2 "over.json" "tau[10]" "exceeds its own torque_limit" -- "$bin" simulate --config "$tmp/over.toml" --quiet
expect "7. collocate --refine-only on another case's nominal" 2 "case1.json" "is not the case's target" -- "$bin" collocate --config "$configs/case2.toml" --from "$nom" --refine-only --out "$tmp/r7.json" --quiet
[ -e "$tmp/r7.json" ] && { echo "FAIL 7: another case's nominal was written"; fail=1; }

# 8. Rows tied to their run: rows of another seed in a directory without a manifest, a
# merge stopped between its writes over an older result, and its rerun.
"$bin" sweep --config "$tmp/ok.toml" --out "$tmp/foreign" --seed 1 --threads 2 --quiet
rm -f "$tmp/foreign/manifest.json" "$tmp/foreign/summary.json"
expect "8. a resume over another seed's rows, no manifest" 2 "key 'run'" "not of this run" -- "$bin" sweep --config "$tmp/ok.toml" --out "$tmp/foreign" --seed 2 --quiet
for k in 1 2; do
  "$bin" sweep --config "$tmp/ok.toml" --out "$tmp/a$k" --shard "$k/2" --seed 3 --threads 2 --quiet
  "$bin" sweep --config "$tmp/ok.toml" --out "$tmp/b$k" --shard "$k/2" --seed 4 --threads 2 --quiet
done
"$bin" merge "$tmp/a1" "$tmp/a2" --out "$tmp/merged" --quiet
python3 - "$tmp/b1/manifest.json" "$tmp/merged/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m.pop("shard", None)  # the seed-4 merge's manifest, its renames stopped there
json.dump(m, open(sys.argv[2], "w"), indent=2)
PY
expect "8. the report of a merge stopped between its writes" 2 "manifest.json" "is not summary.json's run" -- "$bin" report "$tmp/merged" --out "$tmp/merged/r.html"
expect "8. a resume of it keeps none of the older rows" 2 "not of this run" -- "$bin" sweep --config "$tmp/ok.toml" --out "$tmp/merged" --seed 4 --quiet
expect "8. the merge rerun finishes it" 0 -- "$bin" merge "$tmp/b1" "$tmp/b2" --out "$tmp/merged" --quiet
"$bin" merge "$tmp/b2" "$tmp/b1" --out "$tmp/fresh" --quiet
cmp -s "$tmp/merged/trials.jsonl.gz" "$tmp/fresh/trials.jsonl.gz" && cmp -s "$tmp/merged/summary.json" "$tmp/fresh/summary.json" &&
  echo "ok   8. the rerun merge equals an uninterrupted one" || { echo "FAIL 8: the rerun merge differs from an uninterrupted one"; fail=1; }
expect "8. and its report renders" 0 -- "$bin" report "$tmp/merged" --out "$tmp/merged/r.html" --no-examples
python3 - "$tmp/merged/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); del s["run_id"]; json.dump(s, open(sys.argv[1], "w"))  # an earlier build's summary
PY
rm "$tmp/merged/manifest.json"
expect "8. a summary without a run beside rows of one" 2 "key 'run'" "summary.json has none" -- "$bin" report "$tmp/merged" --out "$tmp/merged/r2.html"
# A RealAIGym sweep's identity holds its input files' contents: another nominal is another run.
rg=$configs/realaigym
sed "s/, 21\]/, 2]/; s/^repetitions = .*/repetitions = 2/; s/^runs = .*/runs = 2/; s|\"\.\./nominals/acrobot-ideal-fast.json\"|\"$tmp/nominal.json\"|; s|\"\.\./|\"$rg/../|; s|\"leaderboards/|\"$rg/leaderboards/|" "$rg/acrobot-v2-ekf.toml" > "$tmp/rg.toml"
cp "$configs/nominals/acrobot-ideal-fast.json" "$tmp/nominal.json"
"$bin" sweep --config "$tmp/rg.toml" --out "$tmp/rgdir" --threads 2 --quiet
python3 - "$tmp/nominal.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j["samples"]["u"][5] += 1e-3; json.dump(j, open(sys.argv[1], "w"))
PY
expect "8. a RealAIGym resume after its nominal changed" 2 "manifest.json differs" -- "$bin" sweep --config "$tmp/rg.toml" --out "$tmp/rgdir" --quiet

# 9. The nightly index and the report: a link loop, nights centuries apart, huge metrics.
mkdir -p "$tmp/n9"
cp -r "$tmp/cp" "$tmp/n9/2026-12-01" && cp -r "$tmp/cp" "$tmp/n9/1200-01-01"
python3 - "$tmp/n9/2026-12-01/summary.json" "$tmp/n9/1200-01-01/summary.json" <<'PY'
import json, sys
for f in sys.argv[1:]:  # undo section 1's hostile names
    s = json.load(open(f)); s["config"]["pipelines"][0] = "tvlqr"; s["cells"][0]["scenario"] = "none"; json.dump(s, open(f, "w"))
PY
expect "9. nights 826 years apart" 0 -- "$bin" report --index "$tmp/n9" --out "$tmp/n9/index.html"
ln -s loop "$tmp/n9/2026-12-02"; ln -s "$tmp/n9/2026-12-02" "$tmp/n9/loop"
expect "9. a night that is a link loop" 2 "2026-12-02" "cannot be read" -- "$bin" report --index "$tmp/n9" --out "$tmp/n9/index2.html"
rm "$tmp/n9/2026-12-02" "$tmp/n9/loop"
python3 - "$tmp/n9/2026-12-01" <<'PY'
import gzip, json, sys
d = sys.argv[1]
rows = [json.loads(l) for l in gzip.open(d + "/trials.jsonl.gz", "rt")]
for r in rows:
    if r["metrics"]:
        for k, v in r["metrics"].items():
            if isinstance(v, float): r["metrics"][k] = 1.7e308
with gzip.open(d + "/trials.jsonl.gz", "wt") as f:
    f.writelines(json.dumps(r) + "\n" for r in rows)
PY
expect "9. metrics of 1.7e308" 0 -- "$bin" report "$tmp/n9/2026-12-01" --out "$tmp/n9/r.html"
[ -s "$tmp/n9/r.html" ] && [ -s "$tmp/n9/index.html" ] || { echo "FAIL 9: a page is missing"; fail=1; }
sed "s/^initial_dq = .*/initial_dq = [1e300, 0, 0]/" "$configs/case1.toml" > "$tmp/big.toml"
expect "9. 1e300 in a range message prints as itself" 2 "1e+300" -- "$bin" simulate --config "$tmp/big.toml" --quiet

[ $fail -eq 0 ] && echo "ok: hardening round 3"
exit $fail
