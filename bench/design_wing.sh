#!/bin/sh
# Benchmark and study (not a test): inverse design of the Duke wing on the study mesh
# (examples/design/hale-wing-study.toml, the default wing on a mesh twice as coarse; docs/design.md).
#  1. three frequency targets moved from the default wing's 2.232 / 14.20 / 19.00 Hz (1B / 1C / 1T) by
#     -15 / -20 / +20 %: 1.90, 11.4, 22.8 Hz, with the step depth, store mass and store torsional
#     inertia free; checked by an independent `halewing modes` of the written designed.toml;
#  2. (stage "flutter") the same three parameters for 1B and 1C as above and a flutter speed of 42 m/s
#     (from 48.69 m/s, -14 %; FLUTTER_TARGET overrides) instead of 1T,
#     the aerodynamics of examples/design/hale-wing-study-flutter.toml; checked by an independent
#     `halewing flutter` of the written designed_aero.toml.
# Prints the wall time, the FE solves and the achieved values of each run, and the load (uptime).
# Usage: bench/design_wing.sh [path/to/halewing] [OUTDIR] [STAGES]
#        (defaults build/bin/halewing, out/design-wing, "frequencies flutter")
# MODEL and FREQ_TARGETS override the model and the frequency stage's targets, e.g. the default mesh:
#   MODEL=examples/wing/hale-wing.toml FREQ_TARGETS="--target 1B=1.885 --target 1C=11.22 --target 1T=22.51" \
#     bench/design_wing.sh build/bin/halewing out/design-wing-default frequencies
# (the default mesh's 2.218 / 14.02 / 18.76 Hz moved by -15 / -20 / +20 %, docs/design-curves.md Table 2.1).
set -e
BIN=${1:-build/bin/halewing}
OUT=${2:-out/design-wing}
STAGES=${3:-"frequencies flutter"}
MODEL=${MODEL:-examples/design/hale-wing-study.toml}
FREQ_TARGETS=${FREQ_TARGETS:-"--target 1B=1.90 --target 1C=11.4 --target 1T=22.8"}
PARAMS="--param spar.step_depth=0:0.9 --param store.mass=0.01:0.1 --param store.inertia_torsion=0.2e-4:3e-4"
mkdir -p "$OUT"
now() { date +%s.%N; }
summary() {  # design.json: targets, parameters, solves
  python3 - "$1" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print("reached", j["reached"], "|", j["message"])
for t in j["targets"]:
    print("  target %-10s %10.5g %-4s achieved %10.6g (%+.3f %%)" % (t["name"], t["target"], t["unit"], t["achieved"], t["error_percent"]))
for p in j["parameters"]:
    print("  param  %-24s %.6g -> %.6g%s" % (p["key"], p["start"], p["value"], " (at a bound)" if p["at_bound"] else ""))
print("  solves", j["solves"], "engine seconds %.1f" % j["seconds"], "evaluations", len(j["history"]), "method", j.get("method"))
PY
}
for stage in $STAGES; do
  echo "== $stage: load $(uptime | sed 's/.*load average: //')"
  START=$(now)
  case $stage in
    frequencies)
      "$BIN" design $MODEL $FREQ_TARGETS $PARAMS --out "$OUT/frequencies" ;;
    flutter)
      "$BIN" design $MODEL --aero examples/design/hale-wing-study-flutter.toml \
        --target 1B=1.90 --target 1C=11.4 --target flutter=${FLUTTER_TARGET:-42} $PARAMS --out "$OUT/flutter" ;;
  esac
  END=$(now)
  echo "$stage: design wall $(echo "$END - $START" | bc) s, load after $(uptime | sed 's/.*load average: //')"
  summary "$OUT/$stage/design.json"
  case $stage in
    frequencies)
      "$BIN" modes "$OUT/frequencies/designed.toml" --out "$OUT/frequencies/check-modes" > /dev/null
      python3 - "$OUT/frequencies" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/design.json"))
m = {x["label"]: x["frequency_hz"] for x in json.load(open(sys.argv[1] + "/check-modes/modes.json"))["modes"]}
for t in d["targets"]:
    print("  independent halewing modes: %s %.6g Hz (target %.5g, %+.3f %%)" % (t["name"], m[t["name"]], t["target"], 100 * (m[t["name"]] / t["target"] - 1)))
PY
      ;;
    flutter)
      "$BIN" flutter "$OUT/flutter/designed_aero.toml" --out "$OUT/flutter/check-flutter" > /dev/null
      python3 - "$OUT/flutter" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/design.json"))
f = json.load(open(sys.argv[1] + "/check-flutter/flutter.json"))
t = [x for x in d["targets"] if x["name"] == "flutter"][0]
print("  independent halewing flutter: %.6g m/s, %.5g Hz, %s (target %.5g m/s, %+.3f %%; design said %.6g)" % (
    f["flutter_speed_m_s"], f["flutter_frequency_hz"], "/".join(f["flutter_mode"]), t["target"],
    100 * (f["flutter_speed_m_s"] / t["target"] - 1), t["achieved"]))
PY
      ;;
  esac
done
