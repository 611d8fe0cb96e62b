#pragma once
// One finite element solve: dofs, boundary conditions, assembly, sparse direct solve,
// returned as an anisometric::FeFunction (P2: vertex values then edge-midpoint values in
// build_edges(mesh).edges order).
// Inputs: a mesh, a problem and the degree. Throws std::invalid_argument for a bad degree or
// problem, std::runtime_error when the linear solver fails.
#include <string>

#include "anisometric/fem/problem.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/mesh.hpp"

namespace anisometric::fem {

struct SolveStats {
  int num_dofs = 0;
  int num_unknowns = 0;         // free dofs
  long long num_nonzeros = 0;   // of the reduced matrix
  std::string solver;           // "cholmod" or "umfpack"
  double setup_seconds = 0;     // dof map, boundary conditions
  double assembly_seconds = 0;
  double factorise_seconds = 0; // analyse + factorise
  double solve_seconds = 0;     // triangular solves
};

struct SolveResult {
  FeFunction u;
  SolveStats stats;
};

// Throws std::invalid_argument for bad input (degree, eps <= 0, missing data, degenerate
// triangles) and std::runtime_error if the linear solver fails.
SolveResult solve(const TriangleMesh& mesh, const EdgeTable& edges, const PdeProblem& problem, int degree,
                  const SolveOptions& options = {});

}  // namespace anisometric::fem
