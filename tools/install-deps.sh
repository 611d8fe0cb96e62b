#!/usr/bin/env bash
# Installs the Debian 12 packages anisometric builds and tests with (needs root or sudo).
set -euo pipefail
packages=(
  cmake g++ ninja-build pkg-config
  libeigen3-dev libfmt-dev doctest-dev           # core: linear algebra, formatting, tests
  libginac-dev                                   # core: expression parsing (symbolic tree -> jets)
  libgmsh-dev libvtk9-dev libcairo2-dev zlib1g-dev  # adapt: BAMG remeshing, VTK output, PNG pictures, .vtu input
  libcli11-dev nlohmann-json3-dev                # adapt: command line, JSON summaries
  libsuitesparse-dev                             # fem: UMFPACK / CHOLMOD sparse direct solvers
  freefem++ libfreefem++-dev                     # plugin: FreeFem++ headers, and the peer MetricPk
  freefem++-doc                                  # plugin tests: MetricPk's shipped APk-*.edp examples
  python3                                        # examples: the reference-experiment driver
  python3-dev pybind11-dev python3-numpy         # python/: the anisometric module
  python3-pytest python3-meshio                  # python/tests
  python3-dolfinx                                # examples/python/dolfinx_poisson.py (DOLFINx 0.5)
  time                                           # bench/scale: GNU time, the peak memory of each run
  clang-14 libclang-rt-14-dev                    # fuzz/: libFuzzer targets (tools/fuzz-smoke.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
