#pragma once
// Uniform (structured) meshes of the PDE cases' domains and mesh perturbations for tests.
// Inputs: the domain's size parameters and a triangle count. Throws std::invalid_argument for bad
// sizes or amplitudes, std::runtime_error when a perturbation would invert a triangle.
#include <cstdint>
#include <functional>

#include "anisometric/mesh.hpp"

namespace anisometric::fem {

// Keep the triangles whose barycentre fails `remove`, drop unused vertices (order kept).
TriangleMesh remove_triangles(const TriangleMesh& mesh, const std::function<bool(Vec2)>& remove);

// The L-shaped domain (-1,1)^2 minus [0,1)x(-1,0], from a 2n x 2n grid of [-1,1]^2 (6 n^2 triangles).
TriangleMesh structured_l_shape(int n);

// Moves every interior vertex by a uniform random offset of at most `amplitude * h_min(v)`
// in each coordinate (h_min(v) the shortest edge at v; amplitude < 0.25 keeps triangles valid,
// which is checked). Deterministic for a given seed.
TriangleMesh perturb_interior(const TriangleMesh& mesh, double amplitude, std::uint64_t seed);

}  // namespace anisometric::fem
