#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the packages, builds mortise, and refines the
# sample Hertz body (the spherical shell octant) to the paper's graded quadratic mesh, written as
# VTK for ParaView: out/hertz_shell.vtu (exact Bezier cells) and out/hertz_shell.net.vtu (control net).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh" "$root/build"
mkdir -p "$root/out"
mortise="$root/build/cli/mortise"
"$mortise" info "$root/samples/geometry/hertz_shell.json"
# N2 on the graded mesh: degree 2 on the contact surface, 75% of the elements within 10% of the
# parametric length next to the contact point (the pole, u = 1) and next to the outer surface (w = 1).
"$mortise" refine "$root/samples/geometry/hertz_shell.json" \
  --grade u=max:16:0.75:0.1 --grade w=max:8:0.75:0.1 --h v=8 \
  -o "$root/out/hertz_shell.vtu"
echo "Open out/hertz_shell.vtu in ParaView (Surface With Edges; raise 'Nonlinear Subdivision Level')."
