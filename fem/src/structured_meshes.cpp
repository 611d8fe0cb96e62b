#include "anisometric/fem/structured_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace anisometric::fem {

TriangleMesh remove_triangles(const TriangleMesh& mesh, const std::function<bool(Vec2)>& remove) {
  TriangleMesh out;
  std::vector<int> renumber(mesh.vertices.size(), -1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (remove(mesh.barycentre(t))) continue;
    std::array<int, 3> tri = mesh.triangles[t];
    for (int& v : tri) {
      if (renumber[v] < 0) renumber[v] = 0;  // mark used
    }
    out.triangles.push_back(tri);
  }
  int next = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (renumber[v] == 0) {
      renumber[v] = next++;
      out.vertices.push_back(mesh.vertices[v]);
    }
  for (auto& tri : out.triangles)
    for (int& v : tri) v = renumber[v];
  return out;
}

TriangleMesh structured_l_shape(int n) {
  if (n < 1) throw std::invalid_argument("structured_l_shape: n must be >= 1");
  const TriangleMesh square = structured_rectangle(-1, 1, -1, 1, 2 * n, 2 * n);
  return remove_triangles(square, [](Vec2 p) { return p.x > 0 && p.y < 0; });
}

TriangleMesh perturb_interior(const TriangleMesh& mesh, double amplitude, std::uint64_t seed) {
  if (!(amplitude >= 0 && amplitude < 0.25)) throw std::invalid_argument("perturb_interior: amplitude must be in [0, 0.25)");
  const EdgeTable edges = build_edges(mesh);
  std::vector<double> hmin(mesh.vertices.size(), std::numeric_limits<double>::infinity());
  for (const auto& e : edges.edges) {
    const Vec2 p = mesh.vertices[e[0]], q = mesh.vertices[e[1]];
    const double l = std::hypot(p.x - q.x, p.y - q.y);
    hmin[e[0]] = std::min(hmin[e[0]], l);
    hmin[e[1]] = std::min(hmin[e[1]], l);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriangleMesh out = mesh;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const double dx = u(rng), dy = u(rng);
    if (edges.vertex_on_boundary[v]) continue;
    out.vertices[v].x += amplitude * hmin[v] * dx;
    out.vertices[v].y += amplitude * hmin[v] * dy;
  }
  for (std::size_t t = 0; t < out.triangles.size(); ++t)
    if (out.signed_area(t) * mesh.signed_area(t) <= 0) throw std::runtime_error("perturb_interior: a triangle was inverted");
  return out;
}

}  // namespace anisometric::fem
