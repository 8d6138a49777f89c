#!/usr/bin/env bash
# hfc_sim end to end: output files and their schema, exit codes, error messages.
set -u
sim=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A short run writes both files with the documented schema.
"$sim" --config "$src/config/paper.yaml" --duration 2 --out "$tmp/run" > "$tmp/out.txt" 2>&1 || fail "short run exited $?: $(cat "$tmp/out.txt")"
[ -s "$tmp/run/timeseries.csv" ] || fail "no timeseries.csv"
[ -s "$tmp/run/summary.json" ] || fail "no summary.json"
[ -s "$tmp/run/config.yaml" ] || fail "no config.yaml"
rows=$(($(wc -l < "$tmp/run/timeseries.csv") - 1))
[ "$rows" -eq 200 ] || fail "expected 200 rows (2 s at 10 ms), got $rows"
head -1 "$tmp/run/timeseries.csv" | grep -q '^t,uav1_x,' || fail "bad header"
/usr/bin/python3 - "$tmp/run/summary.json" <<'PY' || fail "summary.json"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["schema"] == 2 and s["steps"] == 2000 and s["diverged"] is False, s
for k in ["max_roll_deg", "max_pitch_deg", "bounds", "settle_time_s", "tv_tau_0_4s", "tv_thrust_0_4s",
          "tv_tau_last_window", "tv_thrust_last_window", "motor_force_min", "motor_force_max", "wall_time_s"]:
    assert k in s, k
assert set(s["bounds"]) == {"delta_x_bar", "s_bar", "x_tilde", "s_tilde", "w_tilde", "delta_x_a", "delta_x_p",
                            "s_a", "s_p", "formation_error"}, s["bounds"]
assert set(s["settle_time_s"]) == {"0.1", "0.01"}
PY

# The files agree with each other: d(x)/dt against vx, roll against max_roll_deg, the stacked norms
# against the per-UAV columns (decimated rows here; every step below, where the maxima must be equal).
/usr/bin/python3 "$src/tests/integration/run_consistency.py" "$tmp/run" || fail "decimated run inconsistent"
printf 'extends: %s\nsimulation: {record_every: 0.001, duration: 3.0, bound_window: 1.0}\n' "$src/config/paper.yaml" > "$tmp/full.yaml"
"$sim" --config "$tmp/full.yaml" --out "$tmp/full" --quiet > "$tmp/full.txt" 2>&1 || fail "full-rate run: $(cat "$tmp/full.txt")"
/usr/bin/python3 "$src/tests/integration/run_consistency.py" "$tmp/full" || fail "full-rate run inconsistent"

# --threads: the files are byte for byte the same on 1 and 2 threads, faults included (sim/step_pool.hpp).
for t in 1 2; do
  "$sim" --config "$src/config/dropout_demo.yaml" --duration 12 --threads $t --out "$tmp/threads$t" --quiet > "$tmp/threads$t.txt" 2>&1 \
    || fail "--threads $t exited $?: $(cat "$tmp/threads$t.txt")"
done
cmp -s "$tmp/threads1/timeseries.csv" "$tmp/threads2/timeseries.csv" || fail "--threads 2 wrote another timeseries.csv than --threads 1"
cmp -s "$tmp/threads1/early_inputs.csv" "$tmp/threads2/early_inputs.csv" || fail "--threads 2 wrote another early_inputs.csv"
/usr/bin/python3 - "$tmp/threads1/summary.json" "$tmp/threads2/summary.json" <<'PY' || fail "--threads 2 wrote another summary.json"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for s in (a, b):
    del s["wall_time_s"], s["provenance"]
assert a == b and a["faults"], (a, b)
PY
"$sim" --config "$src/config/paper.yaml" --threads 65 --out "$tmp/t65" > "$tmp/t65.txt" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q -- "--threads" "$tmp/t65.txt" || fail "--threads 65 exited $rc: $(cat "$tmp/t65.txt")"

# A bad config exits 2 and names file, key and reason.
sed 's/mass: 2.08/mass: -1/' "$src/config/paper.yaml" > "$tmp/bad.yaml"
"$sim" --config "$tmp/bad.yaml" --out "$tmp/bad" > "$tmp/bad.txt" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "bad config exited $rc, expected 2"
grep -q "bad.yaml:uavs\[0\].mass: must be > 0" "$tmp/bad.txt" || fail "message: $(cat "$tmp/bad.txt")"
[ ! -e "$tmp/bad" ] || fail "a bad config must not create the output directory"

# A bad argument exits 2; --help exits 0.
"$sim" --config "$src/config/paper.yaml" --variant nope > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "bad --variant exited $rc"
"$sim" --help > /dev/null 2>&1 || fail "--help"

# A diverging loop stops cleanly with exit 3 and diverged: true (Algorithm 1 as printed, without the
# tilt limit, turns non-finite at 34.7 s).
sed -e 's/algorithm1: intent/algorithm1: literal/' -e 's/max_tilt_deg: 20/max_tilt_deg: 89/' \
  "$src/config/paper.yaml" > "$tmp/literal.yaml"
"$sim" --config "$tmp/literal.yaml" --duration 60 --out "$tmp/lit" > "$tmp/lit.txt" 2>&1; rc=$?
[ $rc -eq 3 ] || fail "diverging run exited $rc, expected 3"
grep -q '"diverged": true' "$tmp/lit/summary.json" || fail "diverged flag"
grep -q "diverged:" "$tmp/lit.txt" || fail "divergence message"
echo "hfc_sim CLI: ok"
