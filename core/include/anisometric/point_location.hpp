#pragma once
// Point location in a triangle mesh and the P1 transfer of vertex data between meshes (the
// solution transfer of the adaptation loop, the optimiser's local models on a new mesh).
// Inputs: a source mesh (kept by reference by PointLocator: it must outlive the locator),
// points or a target mesh, `width` values per source vertex. transfer_vertex_data throws
// std::invalid_argument when the data size does not match, std::runtime_error when the source
// mesh has no triangle.
#include <array>
#include <utility>
#include <vector>

#include "anisometric/mesh.hpp"

namespace anisometric {

// A bucket grid over the mesh's bounding box (about n_T / 2 cells), each cell listing the
// triangles whose bounding box meets it.
class PointLocator {
 public:
  explicit PointLocator(const TriangleMesh& mesh);
  // The triangle containing p with its barycentric coordinates; a point outside the mesh gets
  // the least-outside triangle of the nearest cells with its coordinates clipped to >= 0 and
  // renormalised (the closest point of that triangle, up to the clip). -1 for an empty mesh.
  std::pair<int, std::array<double, 3>> locate(Vec2 p) const;

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;
  std::size_t cell(int i, int j) const;
  std::array<double, 3> barycentric(std::size_t t, Vec2 p) const;

  const TriangleMesh& mesh_;
  double x0_ = 0, y0_ = 0, dx_ = 1, dy_ = 1;
  int n_ = 1;
  std::vector<std::vector<int>> cells_;
};

// Linear (P1) interpolation of per-vertex data (`width` values per vertex, interleaved) from
// `from` to the vertices of `to`; a vertex outside `from` takes the values at the closest point
// of the nearest triangle.
std::vector<double> transfer_vertex_data(const TriangleMesh& from, const std::vector<double>& data, int width,
                                         const TriangleMesh& to);

}  // namespace anisometric
