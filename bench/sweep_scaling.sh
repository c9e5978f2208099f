#!/usr/bin/env bash
# Time per point of `halewing sweep` at --jobs 1 and 2, and the cost exponent over three mesh sizes
# (docs/performance.md, "Sweeps scale"). The steel shell strip of bench/strip_shell.geo (quad8,
# clamped), meshed at three sizes; the sweep runs over a value key (material.steel.E, 4 points), so
# every point after the first reuses the symbolic factorization (modal::SymbolicReuse).
# Usage: bench/sweep_scaling.sh BIN [REPEAT] [WORK]   (default REPEAT 3, WORK /tmp/halewing-sweep-bench)
# Prints one line per (size, jobs): DOFs, the wall time of each repeat, the median, s per point.
set -euo pipefail
bin="$(realpath "$1")"
repeat="${2:-3}"
work="${3:-/tmp/halewing-sweep-bench}"
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$work"
if command -v gmsh > /dev/null; then mesher=gmsh; else
  [ -x "$work/geo2msh" ] || g++ -O1 -o "$work/geo2msh" "$here/geo2msh.cpp" -lgmsh
  mesher="$work/geo2msh"
fi
points=4
for size in 120x4 240x8 480x12; do
  nx=${size%x*}; ny=${size#*x}
  d="$work/strip_$size"; mkdir -p "$d"
  if [ ! -f "$d/strip.msh" ]; then
    if [ "$mesher" = gmsh ]; then
      gmsh "$here/strip_shell.geo" -2 -order 2 -format msh41 -setnumber nx "$nx" -setnumber ny "$ny" -o "$d/strip.msh" > /dev/null
    else
      "$mesher" "$here/strip_shell.geo" 2 2 "$d/strip.msh" -setnumber nx "$nx" -setnumber ny "$ny"
    fi
  fi
  cat > "$d/strip.toml" <<TOML
name = "strip_$size"
[mesh]
file = "strip.msh"
[[material]]
name = "steel"
E = 200e9
nu = 0.3
rho = 7850.0
[[section]]
group = "strip"
kind = "shell"
material = "steel"
thickness = 0.00127
[[fix]]
group = "root"
dofs = "all"
[solver]
modes = 10
TOML
  for jobs in 1 2; do
    times=()
    for r in $(seq "$repeat"); do
      t0=$(date +%s.%N)
      "$bin" sweep "$d/strip.toml" --set material.steel.E=170e9:20e9:230e9 --jobs "$jobs" --out "$d/out_j$jobs" > "$d/log_j$jobs" 2>&1
      t1=$(date +%s.%N)
      times+=("$(echo "$t1 - $t0" | bc)")
    done
    dofs=$(/usr/bin/python3 -c "import json,sys; j=json.load(open('$d/out_j$jobs/sweep.json')); print(j.get('dofs', ''))" 2>/dev/null || true)
    med=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
    echo "size $size jobs $jobs runs ${times[*]} median $med s per point $(echo "scale=3; $med / $points" | bc) load $(cut -d' ' -f1 /proc/loadavg)"
  done
done
