#pragma once
// Boundary conditions: which degrees of freedom are fixed by the Dirichlet data, and the
// Neumann load eps * integral_e (grad g_N . n) phi_i on the marked boundary edges.
// Inputs: the dof map, the boundary data and the system. Throws std::invalid_argument for sizes or
// boundary data that do not match.
#include <cstdint>
#include <vector>

#include "anisometric/fem/lagrange.hpp"
#include "anisometric/fem/problem.hpp"

namespace anisometric::fem {

// One boundary edge seen from its triangle.
struct BoundaryEdge {
  int edge = -1;         // index in the EdgeTable
  int triangle = -1;
  int local = -1;        // the edge is opposite local vertex `local` of the triangle
  Vec2 normal{};         // outward unit normal
  double length = 0;
  bool neumann = false;
};
std::vector<BoundaryEdge> boundary_edges(const TriangleMesh& mesh, const EdgeTable& edges, const BoundaryConditions& bc);

struct DirichletConstraints {
  std::vector<std::uint8_t> fixed;  // per global dof
  std::vector<double> values;       // g_D at the fixed dofs (0 elsewhere)
  int num_fixed = 0;
};
// A dof is fixed when it lies on a Dirichlet boundary edge (P2 midpoints included). Throws if
// some boundary edge is Dirichlet and bc.dirichlet is null, or if nothing is fixed (the
// pure Neumann problem is singular and not supported).
DirichletConstraints dirichlet_constraints(const TriangleMesh& mesh, const DofMap& dofs,
                                           const std::vector<BoundaryEdge>& boundary, const BoundaryConditions& bc);

// Adds eps * integral_e (grad g_N . n) phi_i over the Neumann edges to `load` (global size).
void add_neumann_load(const TriangleMesh& mesh, const DofMap& dofs, const std::vector<BoundaryEdge>& boundary,
                      const BoundaryConditions& bc, double eps, int quadrature_degree, std::vector<double>& load);

}  // namespace anisometric::fem
