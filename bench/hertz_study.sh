#!/usr/bin/env bash
# The Hertz study (the paper's example 1; BENCHMARKS.md), run on demand: N2..N4 and L1..L4
# (Lagrange converted from the same refined NURBS at the same contact surface resolution,
# `matched` along the slave surface) on two graded meshes, against the exact solution. Prints a
# Markdown table (dofs, Newton iterations, run time, peak pressure error, contact radius error, L2
# error of p, minimum pressure), keeps each run's outputs in out/hertz_study/NAME/
# (NAME_profile.csv: p/p0 against r/a) and plots the profiles of each level
# (bench/hertz_study_plot.py: bench/results/hertz_study_LEVEL_{nurbs,lagrange}.svg).
# Usage: bench/hertz_study.sh [mortise] [repetitions]   (needs python3 for the summary table)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mortise=${1:-"$root/build/cli/mortise"}
repetitions=${2:-3}
out="$root/out/hertz_study"
mkdir -p "$out"
base="$root/samples/hertz/hertz.json"
# mesh levels: u (inclination) and w (radial) graded 75% in 10%, v (azimuth) uniform
declare -A levels=([coarse]='"u=max:20:0.75:0.1", "w=max:6:0.75:0.1"|v=3'
                   [base]='"u=max:40:0.75:0.1", "w=max:12:0.75:0.1"|v=6')
echo "| mesh | discretization | dofs | slave points | Newton iterations | seconds (median of $repetitions) | peak error | radius error | L2 error | min p / p0 |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for level in ${LEVELS:-coarse base}; do
  IFS='|' read -r grade split <<< "${levels[$level]}"
  for variant in N2 N3 N4 L1 L2 L3 L4; do
    name="${level}_${variant}"
    scene="$out/$name.json"
    p=${variant:1}
    refine="\"grade\": [$grade], \"h\": [\"$split\"]"
    discretization=''
    case $variant in
      N2) ;;
      N*) refine="$refine, \"elevate\": [\"u=$((p - 2))\", \"v=$((p - 2))\"]" ;;
      L*) discretization=", \"discretization\": {\"type\": \"lagrange\", \"order\": $p, \"matched\": \"outer\"}" ;;
    esac
    sed -e "s#\"refine\": {[^}]*}#\"refine\": {$refine}$discretization#" \
        -e "s#\"../geometry/#\"$root/samples/geometry/#" "$base" > "$scene"
    times=()
    for ((k = 0; k < repetitions; ++k)); do
      start=$(date +%s.%N)
      "$mortise" analyze "$scene" -q -o "$out/$name" > "$out/$name.log" 2>&1 || true
      times+=("$(echo "$(date +%s.%N) - $start" | bc)")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
    python3 - "$out/$name/summary.json" "$level" "$variant" "$median" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
if s["status"] != "converged":
    print("| %s | %s | %d | | failed: %s | | | | | |" % (sys.argv[2], sys.argv[3], s["dofs"], s.get("failure", {}).get("reason", "")))
    sys.exit()
c = s["contact"][0]
h = c["profile"]["hertz"]
print("| %s | %s | %d | %d | %d | %.1f | %+.1f%% | %+.1f%% | %.1f%% | %.3f |" % (
    sys.argv[2], sys.argv[3], s["dofs"], c["slave_points"], s["steps"][0]["iterations"],
    float(sys.argv[4]), 100 * h["peak_error"], 100 * h["radius_error"], 100 * h["l2_error"],
    h["min_pressure_over_p0"]))
PY
  done
done
for level in ${LEVELS:-coarse base}; do
  python3 "$root/bench/hertz_study_plot.py" "$out" "$level" --svg "$root/bench/results/hertz_study"
done
