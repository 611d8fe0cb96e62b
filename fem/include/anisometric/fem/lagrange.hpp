#pragma once
// P1/P2 Lagrange elements: the global numbering of the degrees of freedom and the shape
// functions on one triangle in barycentric form.
// Local nodes: 0,1,2 the vertices, then (P2) 3+k the midpoint of the edge opposite vertex k.
// Global nodes: vertex v -> v; (P2) edge e of build_edges(mesh) -> num_vertices + e. This is
// the layout of anisometric::FeFunction (vertex values then edge values).
#include <array>
#include <vector>

#include "anisometric/interpolation_error.hpp"
#include "anisometric/mesh.hpp"

namespace anisometric::fem {

struct DofMap {
  int degree = 1;
  int num_dofs = 0;
  int num_vertices = 0;
  int local_size = 3;                          // 3 (P1) or 6 (P2)
  std::vector<std::array<int, 6>> cell_dofs;   // per triangle; entries >= local_size unused
  std::vector<Vec2> node_positions;            // per global dof
};
DofMap build_dof_map(const TriangleMesh& mesh, const EdgeTable& edges, int degree);

// Geometry of one triangle: gradients of the barycentric coordinates and the area.
struct TriangleGeometry {
  std::array<Vec2, 3> vertices;
  std::array<Vec2, 3> grad_lambda;
  double area = 0;
};
// Throws if the triangle is degenerate.
TriangleGeometry triangle_geometry(const TriangleMesh& mesh, std::size_t t);

// Values, gradients and Laplacians of the local shape functions at barycentric point `l`.
struct ShapeValues {
  std::array<double, 6> value{};
  std::array<Vec2, 6> grad{};
  std::array<double, 6> laplacian{};  // constant on the element; zero for P1
};
ShapeValues shape_functions(int degree, const TriangleGeometry& g, const std::array<double, 3>& l);

// Convert a coefficient vector in the global numbering to a FeFunction and back.
FeFunction to_fe_function(const DofMap& dofs, const std::vector<double>& coefficients);
std::vector<double> to_coefficients(const DofMap& dofs, const FeFunction& u);

}  // namespace anisometric::fem
