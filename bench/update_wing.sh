#!/bin/sh
# Benchmark and study (not a test): model updating of the default Duke wing
# (examples/wing/hale-wing.toml, default mesh) to the measured 2.55 / 13.8 / 26.2 Hz (1B / 1C / 1T,
# examples/update/hale-wing-measured.toml). Free parameters and their ranges: docs/updating.md
# ("The Duke wing"), each with a prior of about a quarter of its range (5 parameters, 3 frequencies).
# Then the flutter speed of the updated wing: examples/flutter/hale_wing_fe.toml (ONERA, 10 strips,
# 200 speeds) with its [structure] model replaced by the updated.toml written here, against the
# measured 33.5 m/s (the default wing gives 47.9 m/s, docs/beam-props.md).
# Prints the wall time of each step, the FE solves and the timing block of update.json.
# Usage: bench/update_wing.sh [path/to/halewing] [OUTDIR]   (defaults build/bin/halewing, out/update-wing)
set -e
BIN=${1:-build/bin/halewing}
OUT=${2:-out/update-wing}
mkdir -p "$OUT"
START=$(date +%s.%N)
"$BIN" update examples/wing/hale-wing.toml --measured examples/update/hale-wing-measured.toml \
  --param balsa.E=1.5e9:6.0e9 --param ribs.thickness=0.79e-3:2.38e-3 --param spar.thickness=1.14e-3:1.40e-3 \
  --param spar.notch_length=6.35e-3:25.4e-3 --param store.inertia_torsion=0.78e-4:1.17e-4 \
  --prior balsa.E=1.1e9 --prior ribs.thickness=0.4e-3 --prior spar.thickness=0.065e-3 \
  --prior spar.notch_length=4.8e-3 --prior store.inertia_torsion=0.1e-4 --max-iterations 4 \
  --out "$OUT/update" || echo "update exit status $?"
END=$(date +%s.%N)
echo "update wall $(echo "$END - $START" | bc) s"
grep -E '"(solves|seconds|solve_seconds|mean_solve_seconds|sensitivity_seconds|sensitivity_solves|sensitivity_cost_over_p_solves|analytic_sensitivity_seconds|converged|iterations)"' "$OUT/update/update.json"
[ -f "$OUT/update/updated.toml" ] || exit 1
sed 's|^model = "../wing/hale-wing.toml"|model = "update/updated.toml"|' examples/flutter/hale_wing_fe.toml > "$OUT/flutter.toml"
grep -q '^model = "update/updated.toml"' "$OUT/flutter.toml"
START=$(date +%s.%N)
"$BIN" flutter "$OUT/flutter.toml" --out "$OUT/flutter"
END=$(date +%s.%N)
echo "flutter wall $(echo "$END - $START" | bc) s"
grep -E '"(flutter_speed_m_s|flutter_frequency_hz|flutter_mode|fe_solve_s)"' -A3 "$OUT/flutter/flutter.json" | head -20
