#!/usr/bin/env bash
# Installs every Debian package that micpdem's build, tests and tools need. Idempotent; run as root
# (or through sudo) on Debian 12.
set -euo pipefail
packages=(
  g++ cmake ninja-build git python3
  libeigen3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # unit cell (src/unitcell): mesher, sparse direct solvers with a fast BLAS, reference solver, plots
  libgmsh-dev libsuitesparse-dev libopenblas0-pthread calculix-ccx gnuplot-nox
  # calibration (src/calibration): derivative-free optimisers; the report's test renders in Chromium
  libnlopt-cxx-dev chromium
  # the Python module (python/, docs/python.md), its tests and examples
  pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  # Any gnuplot will do for the plots (docs/plots.md): an installed gnuplot-qt or -x11 counts.
  if [ "$p" = gnuplot-nox ] && command -v gnuplot >/dev/null; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
