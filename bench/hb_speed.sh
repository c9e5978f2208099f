#!/usr/bin/env bash
# Speed benchmark (not a test): the whole limit-cycle diagram of the Tang & Dowell wing by harmonic
# balance (examples/lco/hale_wing_lco_hb.toml: Hopf point, both branches, the fold, Floquet
# stability of every cycle) against today's time-marching up-and-down sweep over the same speeds
# (examples/lco/hale_wing_lco.toml, 30..40 m/s in 0.1 m/s, 200 s per speed, rk4 dt 2e-3, without
# the time series). Both runs on the same machine one after the other; prints both wall times and
# their ratio. Usage: bench/hb_speed.sh [BUILD_DIR] [harmonics]   (default build-hb, 5)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-hb}"
N="${2:-5}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
sed -e 's/time_series_speed = 35.0/time_series_speed = 0.0/' "$root/examples/lco/hale_wing_lco.toml" > "$work/TM.toml"
sed -e "s/^harmonics = .*/harmonics = $N/" "$root/examples/lco/hale_wing_lco_hb.toml" > "$work/HB.toml"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)  nproc: $(nproc)"
t0=$(date +%s.%N)
"$build/bin/halewing" lco "$work/HB.toml" --out "$work/hb" --quiet
t1=$(date +%s.%N)
"$build/bin/halewing" lco "$work/TM.toml" --out "$work/tm" --quiet
t2=$(date +%s.%N)
echo "load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$work" "$t0" "$t1" "$t2" <<'PY'
import json, sys
w, t0, t1, t2 = sys.argv[1], *map(float, sys.argv[2:])
hb, tm = json.load(open(w + "/hb/lco.json")), json.load(open(w + "/tm/lco.json"))
rows = open(w + "/tm/bifurcation.csv").read().strip().splitlines()[1:]
folds = ", ".join(f"{f['speed_m_s']:.3f}" for f in hb["folds"])
print(f"harmonic balance N={hb['harmonics']}: {hb['points']} cycles, Hopf {hb['hopf']['speed_m_s']:.3f} m/s, folds [{folds}] m/s, "
      f"process {t1 - t0:.2f} s (continuation {hb['wall_s']:.2f} s); end: {hb['end_reason']}")
print(f"time marching: {len(rows)} speeds, onset {tm['onset_speed_m_s']} m/s, lowest LCO down {tm['lowest_lco_speed_down_m_s']} m/s, "
      f"process {t2 - t1:.2f} s (sweep {tm['wall_s']:.2f} s)")
print(f"ratio time marching / harmonic balance (process wall): {(t2 - t1) / (t1 - t0):.1f}")
PY
