#!/usr/bin/env bash
# Installs every Debian 12 package mortise needs, skipping those already installed.
# Usage: scripts/setup.sh        (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev            # geometry, analysis: dense and sparse linear algebra
  libcli11-dev             # cli: command line
  nlohmann-json3-dev       # native geometry and scene files
  libpugixml-dev           # G+Smo XML reader and writer
  libvtk9-dev              # .vtu output (Bezier and Lagrange cells)
  libgmsh-dev              # .msh, STEP, BREP exchange
  libsuitesparse-dev       # CHOLMOD, UMFPACK
  libopenblas0-pthread     # optimized BLAS behind SuiteSparse and MUMPS
  libmumps-seq-dev         # LDL^T of the contact saddle point (sequential MUMPS)
  libgtest-dev libgmock-dev
  libbenchmark-dev         # bench/
  python3-meshio           # tests only: the Lagrange .vtu and .msh outputs read by meshio
  chromium                 # tests only: report.html rendered by a real browser (headless)
  clang libclang-rt-14-dev libomp-14-dev  # fuzz/: libFuzzer targets (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
