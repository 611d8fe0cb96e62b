#pragma once
// A conforming triangle mesh of a planar domain: vertices and counter-clockwise triangles.
// P2 data lives on the vertices plus one node per edge (see edges()).
// Inputs: vertices and triangles. validate() throws std::invalid_argument with a reason; the rest
// throws nothing.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "anisometric/sym2.hpp"

namespace anisometric {

struct TriangleMesh {
  std::vector<Vec2> vertices;
  std::vector<std::array<int, 3>> triangles;

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
  // Signed area of triangle t (positive when counter-clockwise).
  double signed_area(std::size_t t) const;
  double area(std::size_t t) const;
  Vec2 barycentre(std::size_t t) const;
  // Re-orient every triangle counter-clockwise.
  void orient();
  // Throws std::invalid_argument with a reason if indices are out of range, coordinates are
  // not finite or a triangle is degenerate (zero area).
  void validate() const;
};

// The edges of a mesh, numbered, with the map triangle -> its three edges (edge k of a
// triangle is opposite to its vertex k) and the boundary flag. Used for P2 nodes.
struct EdgeTable {
  std::vector<std::array<int, 2>> edges;              // vertex pairs, first < second
  std::vector<std::array<int, 3>> triangle_edges;     // per triangle, edge opposite vertex k
  std::vector<std::uint8_t> on_boundary;              // per edge
  std::vector<std::uint8_t> vertex_on_boundary;       // per vertex
};
EdgeTable build_edges(const TriangleMesh& mesh);

// Vertex -> incident edges (indices into EdgeTable::edges), in compressed rows.
struct VertexEdges {
  std::vector<int> start, items;  // edges of v: items[start[v] .. start[v+1])
  std::span<const int> row(int v) const {
    return {items.data() + start[v], static_cast<std::size_t>(start[v + 1] - start[v])};
  }
};
VertexEdges vertex_edges(const EdgeTable& edges, std::size_t num_vertices);

// Uniform structured mesh of [x0,x1]x[y0,y1] with nx*ny squares cut into two triangles each.
TriangleMesh structured_rectangle(double x0, double x1, double y0, double y1, int nx, int ny);

}  // namespace anisometric
