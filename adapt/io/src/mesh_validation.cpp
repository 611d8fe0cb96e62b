// validate_mesh_data (mesh_readers.hpp): what a file gives becomes a mesh only if it is a
// planar triangulation the remesher can take.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <set>
#include <unordered_set>

#include <fmt/format.h>

#include "anisometric/adapt/io/mesh_readers.hpp"

namespace anisometric {

namespace {

// Keeps the vertices used by triangles (renumbered in order of use) and their field values.
MeshData compact(RawMeshData& raw) {
  MeshData out;
  std::vector<int> index(raw.vertices.size(), -1);
  std::vector<std::size_t> kept;
  for (auto& t : raw.triangles)
    for (int& v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= raw.vertices.size()) throw std::runtime_error("a triangle refers to a missing node");
      int& i = index[static_cast<std::size_t>(v)];
      if (i < 0) i = static_cast<int>(kept.size()), kept.push_back(static_cast<std::size_t>(v));
      v = i;
    }
  for (std::size_t k : kept) out.mesh.vertices.push_back(raw.vertices[k]);
  out.mesh.triangles = std::move(raw.triangles);
  for (auto& [name, values] : raw.point_fields) {
    std::vector<double> v(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) v[i] = kept[i] < values.size() ? values[kept[i]] : std::nan("");
    out.point_fields[name] = std::move(v);
  }
  return out;
}

void check_coordinates(const TriangleMesh& m) {
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    const Vec2 p = m.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw std::runtime_error(fmt::format("node {} has a non-finite coordinate", v + 1));
    if (std::fabs(p.x) > kMaxMeshCoordinate || std::fabs(p.y) > kMaxMeshCoordinate)
      throw std::runtime_error(fmt::format("node {} at ({:g}, {:g}) is outside the accepted range |x|, |y| <= {:g}", v + 1, p.x,
                                           p.y, kMaxMeshCoordinate));
  }
}

// Triangles counter-clockwise, repeated ones dropped; then every directed edge must be used
// once: twice means two triangles overlap on that side of it (a fold, e.g. a node moved far
// across its neighbours).
void orient_and_check_overlaps(TriangleMesh& m) {
  m.orient();
  std::set<std::array<int, 3>> seen;  // exact repeats (same three nodes) are one triangle
  std::unordered_set<std::uint64_t> directed;
  std::vector<std::array<int, 3>> kept;
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const std::array<int, 3> tri = m.triangles[t];
    std::array<int, 3> sorted = tri;
    std::sort(sorted.begin(), sorted.end());
    if (sorted[0] == sorted[1] || sorted[1] == sorted[2]) throw std::runtime_error(fmt::format("triangle {} repeats a node", t + 1));
    if (m.area(t) == 0.0) throw std::runtime_error(fmt::format("triangle {} has zero area", t + 1));
    if (!seen.insert(sorted).second) continue;
    for (int k = 0; k < 3; ++k)
      if (!directed.insert(key(tri[static_cast<std::size_t>(k)], tri[static_cast<std::size_t>((k + 1) % 3)])).second)
        throw std::runtime_error(fmt::format("the triangles overlap (folded mesh) at the edge between nodes {} and {}",
                                             tri[static_cast<std::size_t>(k)] + 1, tri[static_cast<std::size_t>((k + 1) % 3)] + 1));
    kept.push_back(tri);
  }
  m.triangles = std::move(kept);
}

}  // namespace

MeshData validate_mesh_data(RawMeshData raw) {
  if (raw.triangles.empty()) throw std::runtime_error("no triangle in the file");
  MeshData out = compact(raw);
  check_coordinates(out.mesh);
  orient_and_check_overlaps(out.mesh);
  try {
    out.mesh.validate();
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
  return out;
}

}  // namespace anisometric
