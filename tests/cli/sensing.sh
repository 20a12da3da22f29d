#!/usr/bin/env bash
# swingup sweep with sensors and estimators on: 1 and 2 threads give identical files,
# the rows carry the estimation error, and a bad [[sensing]] entry fails before any trial.
set -u
bin=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
"$bin" sweep --config "$data/sensing-sweep.toml" --out "$tmp/t1" --threads 1 --seed 3 --quiet || { echo "FAIL sweep 1 thread"; exit 1; }
"$bin" sweep --config "$data/sensing-sweep.toml" --out "$tmp/t2" --threads 2 --seed 3 --quiet || { echo "FAIL sweep 2 threads"; exit 1; }
for f in trials.jsonl.gz summary.json; do cmp -s "$tmp/t1/$f" "$tmp/t2/$f" || { echo "FAIL 1 vs 2 threads: $f differs"; fail=1; }; done
n=$(zgrep -c '"estimation_error_rms"' "$tmp/t1/trials.jsonl.gz")
[ "$n" -eq 24 ] || { echo "FAIL expected 24 rows with the estimation error, got $n"; fail=1; }
grep -q '"case2-limited@ekf-4096-d1"' "$tmp/t1/manifest.json" || { echo "FAIL the manifest does not name the expanded case"; fail=1; }
# The report has a sensing section with every cell and draws the estimate in the example runs.
"$bin" report "$tmp/t1" --out "$tmp/t1/report.html" >/dev/null 2>&1 || { echo "FAIL report"; fail=1; }
grep -q "<h2 id='sensing'" "$tmp/t1/report.html" || { echo "FAIL report: no sensing section"; fail=1; }
rows=$(sed -n "/<h2 id='sensing'/,/<\/table>/p" "$tmp/t1/report.html" | grep -c "<tr><td>case2-limited</td>")
[ "$rows" -eq 6 ] || { echo "FAIL report: $rows sensing rows, expected 6 (3 entries x 2 levels)"; fail=1; }
grep -q "as the controllers estimated them" "$tmp/t1/report.html" || { echo "FAIL report: no estimated velocities"; fail=1; }
# Success against resolution (delay 1: ekf 4096, differences 1024) and against delay
# (4096: ekf 1, observer 2), one pair per level.
for axis in "against resolution, 1 sample(s) of delay" "against delay, 4096 counts/rev"; do
  n=$(grep -c "case2-limited | tvlqr | [05] % | none: $axis" "$tmp/t1/report.html")
  [ "$n" -eq 2 ] || { echo "FAIL report: $n figures '$axis', expected 2 (one per level)"; fail=1; }
done
# A case name with '@' prints as written in the figures (not as gnuplot's enhanced-text markup).
grep -q ">case2-limited@ekf-4096-d1, 0 %<" "$tmp/t1/report.html" || { echo "FAIL report: a panel title lost its '@'"; fail=1; }
# A bad entry: exit 2, the file and the key named, no output.
sed -e 's/^counts_per_rev = \[1024, 1024, 1024\]/counts_per_rev = [1024, 8, 1024]/' \
    -e "s|\"../../configs/|\"$data/../../configs/|" "$data/sensing-sweep.toml" > "$tmp/bad.toml"
"$bin" sweep --config "$tmp/bad.toml" --out "$tmp/bad" --quiet 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || { echo "FAIL bad entry: exit $rc, expected 2"; fail=1; }
grep -q "sensing\[1\].counts_per_rev\[1\]" "$tmp/err" || { echo "FAIL bad entry: message does not name the key: $(cat "$tmp/err")"; fail=1; }
[ ! -e "$tmp/bad" ] || { echo "FAIL bad entry: wrote $tmp/bad"; fail=1; }
[ $fail -eq 0 ] && echo "sensing: ok"
exit $fail
