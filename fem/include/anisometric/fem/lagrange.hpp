#pragma once
// P1/P2/P3 Lagrange elements: the global numbering of the degrees of freedom and the shape
// functions on one triangle (the core's lagrange_basis.hpp, chained through grad lambda).
// Local nodes: those of lagrange_basis.hpp (vertices; P2 edge midpoints; P3 two nodes per
// edge and the centroid). Global nodes: vertex v -> v; P2 edge e of build_edges(mesh) ->
// num_vertices + e; P3 edge e -> num_vertices + 2e, + 2e + 1 (oriented from edges[e][0]),
// triangle t -> num_vertices + 2 num_edges + t. This is the layout of anisometric::FeFunction.
// Throws std::invalid_argument for a degree outside 1..3 or a degenerate triangle.
#include <array>
#include <vector>

#include "anisometric/interpolation_error.hpp"
#include "anisometric/lagrange_basis.hpp"
#include "anisometric/mesh.hpp"

namespace anisometric::fem {

struct DofMap {
  int degree = 1;
  int num_dofs = 0;
  int num_vertices = 0;
  int local_size = 3;                          // 3 (P1), 6 (P2) or 10 (P3)
  std::vector<std::array<int, kMaxLocalNodes>> cell_dofs;  // per triangle; entries >= local_size unused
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
  std::array<double, kMaxLocalNodes> value{};
  std::array<Vec2, kMaxLocalNodes> grad{};
  std::array<double, kMaxLocalNodes> laplacian{};  // zero for P1, constant for P2, linear for P3
};
ShapeValues shape_functions(int degree, const TriangleGeometry& g, const std::array<double, 3>& l);

// Convert a coefficient vector in the global numbering to a FeFunction and back.
FeFunction to_fe_function(const DofMap& dofs, const std::vector<double>& coefficients);
std::vector<double> to_coefficients(const DofMap& dofs, const FeFunction& u);

}  // namespace anisometric::fem
