#pragma once
// Perturbed meshes for the tests and the benchmarks: an unstructured perturbed rectangle (a
// deterministic, seeded mesh with no structure a recovery could exploit), and the structured
// [-1,1]^2 with its interior vertices moved deterministically (triangles of varied shapes).
// Inputs: cells per side, amplitude, seed. Throws nothing.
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

// structured_rectangle(-1, 1, -1, 1, n, n) with each interior vertex v moved by
// (0.25 h sin 7v, 0.25 h cos 3v), h = 2/n: every triangle stays positively oriented.
inline TriangleMesh perturbed_square(int n) {
  TriangleMesh m = structured_rectangle(-1, 1, -1, 1, n, n);
  const double h = 2.0 / n;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    Vec2& p = m.vertices[v];
    if (std::fabs(std::fabs(p.x) - 1) < 1e-12 || std::fabs(std::fabs(p.y) - 1) < 1e-12) continue;
    p.x += 0.25 * h * std::sin(7.0 * static_cast<double>(v));
    p.y += 0.25 * h * std::cos(3.0 * static_cast<double>(v));
  }
  return m;
}

}  // namespace anisometric::testing
