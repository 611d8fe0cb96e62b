#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds anisometric (Release) and runs the main demo:
# the thesis' reference experiment (four metrics at 2000 triangles on
# f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2), printing the 4x4 error table and the quality
# table next to the thesis' values, with VTK files of every adapted mesh in out/reference/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target anisometric
python3 examples/reference_experiment.py --exe build/adapt/anisometric --out out/reference "$@"
echo "VTK output (open adapt.pvd in ParaView): out/reference/{H1-P1,H1-P2,L2-P1,L2-P2}/ and out/reference/metric_only/"
