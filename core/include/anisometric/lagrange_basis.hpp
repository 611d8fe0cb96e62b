#pragma once
// The Lagrange basis of degree k = 1, 2, 3 on a triangle, in barycentric coordinates
// l = (l0, l1, l2): the one home of the shape functions (error measures, FE assembly).
//
// Local nodes (k + 1)(k + 2)/2:
//   0, 1, 2          the vertices;
//   P2: 3 + j        the midpoint of the edge opposite vertex j;
//   P3: 3 + 2j, 4 + 2j  the two nodes of the edge opposite vertex j, with a = (j+1)%3,
//                    b = (j+2)%3: (l_a, l_b) = (2/3, 1/3), then (1/3, 2/3);
//       9            the centroid.
// Shape functions: P1 l_j; P2 l_j (2 l_j - 1), 4 l_a l_b; P3 l_j (3 l_j - 1)(3 l_j - 2)/2,
// (9/2) l_a l_b (3 l_a - 1), (9/2) l_a l_b (3 l_b - 1), 27 l0 l1 l2.
//
// Global layout of a degree-k function (anisometric::FeFunction): vertex values, then P2
// one value per edge of build_edges(mesh) / P3 two per edge, value 2e at (2/3) z_i + (1/3) z_j
// and 2e + 1 at (1/3) z_i + (2/3) z_j for edges.edges[e] = (i, j), then P3 one per triangle.
// Throws std::invalid_argument for a degree outside 1..3.
#include <array>
#include <cstddef>

#include "anisometric/mesh.hpp"

namespace anisometric {

constexpr int kMaxLagrangeDegree = 3;
constexpr int kMaxLocalNodes = 10;

// (k + 1)(k + 2)/2; throws outside 1..3.
int lagrange_local_size(int degree);

// Barycentric coordinates of local node `node`.
std::array<double, 3> lagrange_node(int degree, int node);

// Values, first and second derivatives with respect to (l0, l1, l2) of the local shape
// functions at l (treated as three independent variables; the chain rule through
// grad l_j gives the x-derivatives). d2[n] = (00, 01, 02, 11, 12, 22).
struct LagrangeBasisValues {
  int size = 0;
  std::array<double, kMaxLocalNodes> value{};
  std::array<std::array<double, 3>, kMaxLocalNodes> d1{};
  std::array<std::array<double, 6>, kMaxLocalNodes> d2{};
};
LagrangeBasisValues lagrange_basis(int degree, const std::array<double, 3>& l);

// P3: the indices into FeFunction::edge_values of local nodes 3 + 2j and 4 + 2j of
// triangle t (edge opposite vertex j, oriented as in the layout above).
std::array<std::size_t, 2> p3_edge_values(const TriangleMesh& mesh, const EdgeTable& edges, std::size_t t, int j);

}  // namespace anisometric
