// Uniform refinement by edge midpoints; see uniform_refinement.hpp.
#include "anisometric/uniform_refinement.hpp"

#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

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

TriangleMesh refine_stars(const TriangleMesh& mesh, std::span<const int> centres) {
  std::vector<char> centre(mesh.num_vertices(), 0);
  for (int v : centres) centre.at(static_cast<std::size_t>(v)) = 1;
  TriangleMesh r;
  r.vertices = mesh.vertices;
  std::map<std::pair<int, int>, int> midpoint;  // spoke (centre, other) -> new vertex
  auto mid = [&](int v, int a) {
    const auto [it, fresh] = midpoint.try_emplace({v, a}, static_cast<int>(r.vertices.size()));
    if (fresh) {
      const Vec2 p = mesh.vertices[static_cast<std::size_t>(v)], q = mesh.vertices[static_cast<std::size_t>(a)];
      r.vertices.push_back({0.5 * (p.x + q.x), 0.5 * (p.y + q.y)});
    }
    return it->second;
  };
  for (const auto& t : mesh.triangles) {
    int k = 0, hits = 0;
    for (int i = 0; i < 3; ++i)
      if (centre[static_cast<std::size_t>(t[static_cast<std::size_t>(i)])]) k = i, ++hits;
    if (hits > 1) throw std::invalid_argument("refine_stars: two centres share an edge");
    if (hits == 0) {
      r.triangles.push_back(t);
      continue;
    }
    const int v = t[static_cast<std::size_t>(k)], a = t[static_cast<std::size_t>((k + 1) % 3)], b = t[static_cast<std::size_t>((k + 2) % 3)];
    const int ma = mid(v, a), mb = mid(v, b);
    r.triangles.push_back({v, ma, mb});  // same orientation as (v, a, b)
    r.triangles.push_back({ma, a, b});
    r.triangles.push_back({ma, b, mb});
  }
  return r;
}

}  // namespace anisometric
