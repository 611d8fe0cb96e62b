#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds everything (Release, -Wall -Wextra -Werror) and
# runs the whole test suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DANISOMETRIC_WERROR=ON
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)"
