#!/usr/bin/env bash
# Builds the core and adapt test suites with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DANISOMETRIC_SANITIZE=ON; every UB report aborts) in build-asan and runs them with CTest.
# Leak checking is off: GiNaC/CLN and VTK keep allocations until exit by design.
# Warnings are not errors here: the instrumentation makes gcc 12's flow analysis report false
# -Wmaybe-uninitialized / -Warray-bounds (in libstdc++'s <regex>, for one), and gcc's manual
# advises against combining -Werror with sanitizers; the Release build (tools/test.sh) is -Werror.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DANISOMETRIC_SANITIZE=ON -DANISOMETRIC_WERROR=OFF \
  -DANISOMETRIC_BUILD_PLUGIN=OFF -DANISOMETRIC_BUILD_PYTHON=OFF
# doctest lists the test cases by running each test binary at build time: CLN's static
# initialisation keeps 26 bytes to exit, so leak checking is off for that step as well.
export ASAN_OPTIONS=detect_leaks=0
cmake --build build-asan -j "$(nproc)" --target test_core test_adapt anisometric
ctest --test-dir build-asan -L '^(core|adapt)$' --output-on-failure -j "$(nproc)"
