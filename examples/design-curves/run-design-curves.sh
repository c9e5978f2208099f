#!/usr/bin/env bash
# Regenerates every design-curve figure of the dissertation's section 2.2 (figures 2.3-2.10):
# one `halewing sweep` per configuration over d_N = 0:0.1:0.9, then `halewing sweep-plot` overlays.
# Usage: examples/design-curves/run-design-curves.sh [OUT_DIR] [D_N_LIST]
#   HALEWING=path/to/halewing (default build/bin/halewing), D_N_LIST default 0:0.1:0.9.
# Cost: the solid/balsa models are the heavy ones (minutes per point on 2 cores).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${HALEWING:-$root/build/bin/halewing}"
out="${1:-$root/out/design-curves}"
dn="${2:-0:0.1:0.9}"
mkdir -p "$out"

sweep() {  # config figure-title
  "$bin" sweep "$here/$1.toml" --set "spar.step_depth=$dn" --out "$out/$1" --title "$2"
}
sweep spar "Fig. 2.3: spar alone"
sweep spar-ribs-2d "Fig. 2.4: spar with ribs (2-D)"
sweep spar-ribs-3d "Fig. 2.4: spar with ribs (3-D)"
sweep spar-balsa "Fig. 2.5: 3-D spar with balsa fairings"
sweep spar-store "Fig. 2.6: 3-D spar with tip store"
sweep spar-ribs-balsa "spar, ribs and balsa"
sweep spar-ribs-balsa-store "spar, ribs, balsa and store"

# Figures 2.3, 2.5, 2.6 are the sweeps' own f_over_fub plots; copy them under the figure names.
for f in png svg; do
  cp "$out/spar/f_over_fub.$f" "$out/fig2.3.$f"
  cp "$out/spar-balsa/f_over_fub.$f" "$out/fig2.5.$f"
  cp "$out/spar-store/f_over_fub.$f" "$out/fig2.6.$f"
done
# Figure 2.4: 2-D and 3-D rib models together (each curve its own colour, dash pattern and marker).
"$bin" sweep-plot --curve "2-D=$out/spar-ribs-2d" --curve "3-D=$out/spar-ribs-3d" \
  --mode 1B --mode 2B --mode 1C --mode 1T --title "Fig. 2.4: spar with ribs, 2-D vs 3-D" --out "$out/fig2.4"
# Figures 2.7-2.10: combined effects, one mode each.
n=7
for m in 1B 2B 1C 1T; do
  "$bin" sweep-plot --curve "spar alone=$out/spar" --curve "with ribs=$out/spar-ribs-3d" \
    --curve "with ribs and balsa=$out/spar-ribs-balsa" --curve "with ribs, balsa and store=$out/spar-ribs-balsa-store" \
    --mode "$m" --title "Fig. 2.$n: combined effects on f$m" --out "$out/fig2.$n"
  n=$((n + 1))
done
echo "design curves in $out (fig2.3 ... fig2.10 .png/.svg; sweep.csv/json per configuration)"
