// Uniform refinement by edge midpoints; see uniform_refinement.hpp.
#include "anisometric/uniform_refinement.hpp"

#include <utility>

namespace anisometric {

namespace {

TriangleMesh split_once(const TriangleMesh& m) {
  const EdgeTable e = build_edges(m);
  TriangleMesh r;
  r.vertices = m.vertices;
  const int nv = static_cast<int>(m.num_vertices());
  for (const auto& ed : e.edges) {
    const Vec2 a = m.vertices[static_cast<std::size_t>(ed[0])], b = m.vertices[static_cast<std::size_t>(ed[1])];
    r.vertices.push_back({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
  }
  r.triangles.reserve(4 * m.num_triangles());
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const auto& v = m.triangles[t];
    const auto& te = e.triangle_edges[t];  // edge k opposite vertex k
    const int m0 = nv + te[0], m1 = nv + te[1], m2 = nv + te[2];
    r.triangles.push_back({v[0], m2, m1});
    r.triangles.push_back({m2, v[1], m0});
    r.triangles.push_back({m1, m0, v[2]});
    r.triangles.push_back({m0, m1, m2});
  }
  return r;
}

}  // namespace

TriangleMesh refine_uniformly(const TriangleMesh& mesh, int levels) {
  TriangleMesh m = mesh;
  for (int l = 0; l < levels; ++l) m = split_once(m);
  return m;
}

}  // namespace anisometric
