#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the packages, builds mortise, and runs the
# Hertz benchmark (the paper's first example): a sphere on a rigid plane, N2 on the graded mesh,
# mortar augmented Lagrangian contact. Writes out/hertz/: sphere.pvd (the deformed sphere with
# stresses), sphere-plane.pvd (the contact surface with pressure, weighted gap, active flag),
# sphere-plane_profile.csv (p/p0 against r/a beside the Hertz curve) and summary.json.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh" "$root/build"
mortise="$root/build/cli/mortise"
"$mortise" analyze "$root/samples/hertz/hertz.json" -o "$root/out/hertz"
echo "Open out/hertz/sphere.pvd and out/hertz/sphere-plane.pvd in ParaView; plot"
echo "out/hertz/sphere-plane_profile.csv (p/p0 and p_hertz/p0 against r/a)."
