#!/usr/bin/env bash
# Builds the libFuzzer targets (clang 14, AddressSanitizer + UBSan, fuzz/README.md) in
# build-fuzz and runs each for a few seconds on a copy of its seed corpus (CTest label "fuzz").
# Any crash, timeout, leak or allocation over the limits fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DANISOMETRIC_FUZZ=ON -DANISOMETRIC_BUILD_ADAPT=OFF -DANISOMETRIC_BUILD_PLUGIN=OFF -DANISOMETRIC_BUILD_TESTS=OFF
cmake --build build-fuzz -j "$(nproc)" --target fuzz_msh fuzz_vtu fuzz_medit fuzz_expression fuzz_metric
ctest --test-dir build-fuzz -L fuzz --output-on-failure
