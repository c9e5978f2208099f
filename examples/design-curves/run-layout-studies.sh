#!/usr/bin/env bash
# The layout studies of docs/design-curves.md ("Section 2.2 statement by statement", issue 26): every
# one a `halewing sweep`, so each comes with its sweep.csv / sweep.json and f_over_fub figure.
# Usage: examples/design-curves/run-layout-studies.sh [OUT_DIR]
#   HALEWING=path/to/halewing (default build/bin/halewing). About 15 minutes on 2 loaded cores.
#  1. notch layout: the spar of Fig. 2.3 over d_N x notched fraction (notch_length 12.7 ... 45.08 mm,
#     28 ... 100 % of the span), and 4 notches per bay at 75 %;
#  2. balsa segments and bonds: the Fig. 2.5 wing (solid spar, isotropic balsa, coarse study mesh) as one
#     block or cut at the rib stations, for every bond and corner bonds at 0 (edges), 1, 2, 4 points;
#  3. the combined wing with store (examples/design/hale-wing-study.toml) at 28, 75 and 100 % notched,
#     against the measured frequencies.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${HALEWING:-$root/build/bin/halewing}"
out="${1:-$root/out/layout-studies}"
mkdir -p "$out/models"

# 1. Notch layout.
"$bin" sweep "$here/notch-layout-spar.toml" --set spar.step_depth=0:0.3:0.9 \
  --set spar.notch_length=0.0127,0.02254,0.03381,0.04508 --out "$out/notch-layout" --title "spar: d_N x notch length"
"$bin" sweep "$here/notch-layout-spar.toml" --set spar.step_depth=0.3,0.6,0.9 --set spar.notches_per_bay=4 \
  --set spar.notch_length=0.0084525 --out "$out/notch-layout-4-per-bay" --title "spar: 4 notches per bay, 75 %"
"$bin" sweep "$here/notch-layout-spar.toml" --set spar.step_depth=0.6,0.9 --set spar.notch_length=0.04508 \
  --modes 16 --out "$out/notch-layout-whole-span" --title "spar: whole span notched (torsion)"

# 2. Balsa segments and bonds (model variants of bond-study-spar-balsa.toml).
variant() {  # segments bond -> path of the edited model
  local f="$out/models/$1-$2.toml"
  sed -e "s/^bond = \"corners\"/bond = \"$2\"/" -e "s/^segments = \"block\"/segments = \"$1\"/" \
    "$here/bond-study-spar-balsa.toml" > "$f"
  [ "$2" = corners ] || sed -i -e "/^corner_points/d" "$f"
  echo "$f"
}
for seg in block bays; do
  "$bin" sweep "$(variant $seg corners)" --set balsa.corner_points=0,1,2,4 --out "$out/$seg-corners"
  for b in perfect slip-thin-edges slip-wide-faces; do
    "$bin" sweep "$(variant $seg $b)" --set spar.step_depth=0.5 --out "$out/$seg-$b"
  done
  "$bin" sweep "$(variant $seg perfect)" --set spar.step_depth=0,0.9 --out "$out/fig2.5-$seg" --title "Fig. 2.5, $seg"
done
sed -e 's/^components = \["spar", "balsa"\]/components = ["spar"]/' "$here/bond-study-spar-balsa.toml" \
  | sed -e "/^corner_points/d" -e "/^segments/d" > "$out/models/spar-solid.toml"
"$bin" sweep "$out/models/spar-solid.toml" --set spar.step_depth=0,0.5,0.9 --out "$out/spar-solid"

# 3. The combined wing with store at three notched fractions.
"$bin" sweep "$root/examples/design/hale-wing-study.toml" --set spar.notch_length=0.0127,0.03381,0.04508 \
  --modes 8 --out "$out/combined-notch" --title "combined wing with store: notch length"
echo "layout studies in $out"
