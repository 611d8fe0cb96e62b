#include "anisometric/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace anisometric {

double TriangleMesh::signed_area(std::size_t t) const {
  const auto& tri = triangles[t];
  const Vec2 p = vertices[tri[0]], q = vertices[tri[1]], r = vertices[tri[2]];
  return 0.5 * ((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y));
}

double TriangleMesh::area(std::size_t t) const { return std::fabs(signed_area(t)); }

Vec2 TriangleMesh::barycentre(std::size_t t) const {
  const auto& tri = triangles[t];
  const Vec2 p = vertices[tri[0]], q = vertices[tri[1]], r = vertices[tri[2]];
  return {(p.x + q.x + r.x) / 3, (p.y + q.y + r.y) / 3};
}

void TriangleMesh::orient() {
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (signed_area(t) < 0) std::swap(triangles[t][1], triangles[t][2]);
}

void TriangleMesh::validate() const {
  if (vertices.empty() || triangles.empty()) throw std::invalid_argument("mesh has no vertices or no triangles");
  for (std::size_t v = 0; v < vertices.size(); ++v)
    if (!std::isfinite(vertices[v].x) || !std::isfinite(vertices[v].y))
      throw std::invalid_argument("mesh vertex " + std::to_string(v) + " has a non-finite coordinate");
  const int n = static_cast<int>(vertices.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k : triangles[t])
      if (k < 0 || k >= n)
        throw std::invalid_argument("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(k) +
                                    " (mesh has " + std::to_string(n) + ")");
    if (area(t) == 0.0) throw std::invalid_argument("triangle " + std::to_string(t) + " has zero area");
  }
}

// Edges numbered in order of first appearance (triangle by triangle, the edge opposite local
// vertex 0, 1, 2), found in per-vertex rows of (larger end, edge): linear time, no tree.
EdgeTable build_edges(const TriangleMesh& mesh) {
  EdgeTable table;
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  std::vector<int> start(nv + 1, 0), fill;
  for (std::size_t t = 0; t < nt; ++t)
    for (int k : mesh.triangles[t])
      if (k < 0 || static_cast<std::size_t>(k) >= nv)
        throw std::invalid_argument("build_edges: triangle " + std::to_string(t) + " refers to vertex " +
                                    std::to_string(k) + " (mesh has " + std::to_string(nv) + ")");
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[std::min(tri[(k + 1) % 3], tri[(k + 2) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  fill.assign(start.begin(), start.end() - 1);
  std::vector<std::array<int, 2>> row(start[nv]);  // (larger end, edge id)
  std::vector<int> count;
  table.triangle_edges.resize(nt);
  table.edges.reserve(nt * 3 / 2 + nv);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int a = std::min(tri[(k + 1) % 3], tri[(k + 2) % 3]), b = std::max(tri[(k + 1) % 3], tri[(k + 2) % 3]);
      int id = -1;
      for (int i = start[a]; i < fill[a] && id < 0; ++i)
        if (row[i][0] == b) id = row[i][1];
      if (id < 0) {
        id = static_cast<int>(table.edges.size());
        row[fill[a]++] = {b, id};
        table.edges.push_back({a, b});
        count.push_back(0);
      }
      ++count[id];
      table.triangle_edges[t][k] = id;
    }
  }
  table.on_boundary.resize(table.edges.size());
  table.vertex_on_boundary.assign(nv, 0);
  for (std::size_t e = 0; e < table.edges.size(); ++e) {
    table.on_boundary[e] = count[e] == 1;
    if (count[e] == 1) table.vertex_on_boundary[table.edges[e][0]] = table.vertex_on_boundary[table.edges[e][1]] = 1;
  }
  return table;
}

VertexEdges vertex_edges(const EdgeTable& edges, std::size_t num_vertices) {
  VertexEdges g;
  g.start.assign(num_vertices + 1, 0);
  for (const auto& e : edges.edges) ++g.start[e[0] + 1], ++g.start[e[1] + 1];
  for (std::size_t v = 0; v < num_vertices; ++v) g.start[v + 1] += g.start[v];
  g.items.resize(g.start[num_vertices]);
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t e = 0; e < edges.edges.size(); ++e) {
    g.items[fill[edges.edges[e][0]]++] = static_cast<int>(e);
    g.items[fill[edges.edges[e][1]]++] = static_cast<int>(e);
  }
  return g;
}

TriangleMesh structured_rectangle(double x0, double x1, double y0, double y1, int nx, int ny) {
  if (nx < 1 || ny < 1 || !(x1 > x0) || !(y1 > y0)) throw std::invalid_argument("structured_rectangle: empty or inverted rectangle");
  TriangleMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.vertices.push_back({x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny});
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

}  // namespace anisometric
