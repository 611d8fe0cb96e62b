#pragma once
// Assembly of the P1/P2 Lagrange discretisation into an Eigen sparse matrix, with the
// Dirichlet degrees of freedom eliminated (lifting): only free dofs are unknowns, so the
// Poisson matrix stays symmetric positive definite.
//
// Element matrices use a quadrature exact for their polynomial degree: rules of degree 2k
// (diffusion grad phi_j . grad phi_i has degree 2k-2, convection (b.grad phi_j) phi_i degree
// 2k-1, the SUPG terms degree <= 2k-2). The source is integrated with a rule of degree
// SolveOptions::source_quadrature_degree (default 2k + 4).
// Inputs: a mesh, its dof map and the problem's coefficients. Throws std::invalid_argument for a
// bad degree, quadrature or coefficient.
#include <array>
#include <vector>

#include <Eigen/SparseCore>

#include "anisometric/fem/boundary_conditions.hpp"
#include "anisometric/fem/lagrange.hpp"
#include "anisometric/fem/problem.hpp"
#include "anisometric/fem/solvers.hpp"

namespace anisometric::fem {

using ElementMatrix = std::array<std::array<double, kMaxLocalNodes>, kMaxLocalNodes>;  // [i][j]: test i, trial j
using ElementVector = std::array<double, kMaxLocalNodes>;

// The bilinear form on one triangle (diffusion + convection + SUPG if enabled).
ElementMatrix element_matrix(int degree, const TriangleGeometry& g, const PdeCoefficients& pde);
// integral_T f (phi_i + tau b.grad phi_i).
ElementVector element_load(int degree, const TriangleGeometry& g, const PdeCoefficients& pde,
                           const SmoothFunction* source, int quadrature_degree);

struct LinearSystem {
  SparseMatrix matrix;               // free x free
  Eigen::VectorXd rhs;               // free
  std::vector<int> free_index;       // global dof -> row, or -1 when fixed
  bool symmetric_positive = false;   // true for Poisson (CHOLMOD applies)
};

LinearSystem assemble(const TriangleMesh& mesh, const DofMap& dofs, const PdeProblem& problem,
                      const DirichletConstraints& constraints, const std::vector<double>& boundary_load,
                      int source_quadrature_degree);

}  // namespace anisometric::fem
