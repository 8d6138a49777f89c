#!/usr/bin/env bash
# hfc_plot renders every figure from short TSC and TOC runs: valid, non-empty 1200x750 PNGs, a
# report.md with the claims table, and the --compare figure of Figs 7-8.
set -u
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$bin/hfc_sim" --config "$src/config/paper.yaml" --duration 6 --out "$tmp/tsc" --quiet > /dev/null || fail "hfc_sim tsc"
"$bin/hfc_sim" --config "$src/config/paper.yaml" --duration 6 --variant toc --out "$tmp/toc" --quiet > /dev/null || fail "hfc_sim toc"
/usr/bin/python3 "$bin/hfc_plot" "$tmp/tsc" --compare "$tmp/toc" > "$tmp/plot.txt" 2>&1 || fail "hfc_plot: $(cat "$tmp/plot.txt")"
expected="fig03_virtual_errors fig04_virtual_sliding fig05_observer fig06_low_level fig07_thrust fig08_torque
          fig07_08_compare_first_4s fig09_formation_error fig10_trajectories fig11_angles"
for f in $expected; do
  png="$tmp/tsc/$f.png"
  /usr/bin/python3 - "$png" <<'PY' || fail "$f.png"
import struct, sys
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
assert data[12:16] == b"IHDR", "no IHDR"
w, h = struct.unpack(">II", data[16:24])
assert (w, h) == (1200, 750), (w, h)
assert len(data) > 20000, "suspiciously small: %d bytes" % len(data)
PY
done
grep -q "| ‖w̃‖ | < 2.0e-03 (Fig 5) |" "$tmp/tsc/report.md" || fail "report.md has no claims table"
grep -q "TOC chatters more than TSC" "$tmp/tsc/report.md" || fail "report.md has no TOC/TSC row"
grep -q "!\[fig10_trajectories.png\](fig10_trajectories.png)" "$tmp/tsc/report.md" || fail "figures not embedded"
grep -q '```yaml' "$tmp/tsc/report.md" || fail "config not embedded"
# Bad input: a clear message and a non-zero exit.
/usr/bin/python3 "$bin/hfc_plot" "$tmp/nowhere" > "$tmp/bad.txt" 2>&1 && fail "a missing run must fail"
grep -q "timeseries.csv: missing" "$tmp/bad.txt" || fail "message: $(cat "$tmp/bad.txt")"
echo "hfc_plot: 10 figures, report.md: ok"
