#pragma once
// Unstructured perturbed meshes of a rectangle, for the tests and the benchmarks: a
// deterministic (seeded) mesh with no structure a recovery could exploit. Throws nothing.
#include <cmath>
#include <cstdint>
#include <random>

#include "anisometric/mesh.hpp"

namespace anisometric::testing {

// nx*ny cells; interior vertices moved by up to `amplitude` cell sizes in each direction,
// boundary vertices (not corners) moved along the boundary, each cell cut along a random
// diagonal. amplitude <= 0.3 keeps every cell convex, so the mesh stays valid.
inline TriangleMesh perturbed_rectangle(double x0, double x1, double y0, double y1, int nx, int ny, double amplitude,
                                        std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto uniform = [&rng] { return (static_cast<double>(rng() >> 5) / static_cast<double>(1u << 27)) * 2.0 - 1.0; };
  const double hx = (x1 - x0) / nx, hy = (y1 - y0) / ny;
  TriangleMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      double x = x0 + hx * i, y = y0 + hy * j;
      const double dx = amplitude * hx * uniform(), dy = amplitude * hy * uniform();
      if (i > 0 && i < nx) x += dx;
      if (j > 0 && j < ny) y += dy;
      mesh.vertices.push_back({x, y});
    }
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (rng() & 1u) {
        mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        mesh.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  mesh.orient();
  return mesh;
}

}  // namespace anisometric::testing
