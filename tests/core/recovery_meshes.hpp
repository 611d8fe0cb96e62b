#pragma once
// The tests' perturbed meshes: anisometric::testing::perturbed_rectangle (core).
#include "anisometric/perturbed_mesh.hpp"
