#pragma once
// The tests' perturbed meshes: anisometric::testing::perturbed_rectangle (core).
// Inputs: the mesh size and a seed. Throws nothing.
#include "anisometric/perturbed_mesh.hpp"
