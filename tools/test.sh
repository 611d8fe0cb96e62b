#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds everything (Release, -Wall -Wextra -Werror) and
# runs the whole test suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
# Debian's python3 (the one python3-numpy/-meshio/-pytest/-dolfinx belong to), even when a
# pyenv or venv python3 comes first on PATH: the module is built for it and CTest runs pytest with it
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DANISOMETRIC_WERROR=ON -DPython_EXECUTABLE=/usr/bin/python3
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)"
