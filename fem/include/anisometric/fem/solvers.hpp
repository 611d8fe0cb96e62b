#pragma once
// Sparse direct solvers from SuiteSparse: CHOLMOD (supernodal Cholesky) for symmetric
// positive definite systems, UMFPACK (unsymmetric multifrontal LU) otherwise.
// Inputs: a sparse matrix and a right-hand side. Throws std::invalid_argument for sizes,
// std::runtime_error when the factorisation or the solve fails.
#include <Eigen/SparseCore>

namespace anisometric::fem {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct SolverTimings {
  double analyse_seconds = 0;
  double factorise_seconds = 0;
  double solve_seconds = 0;
};

// Throw std::runtime_error if the factorisation fails or the solution is not finite.
Eigen::VectorXd solve_spd_cholmod(const SparseMatrix& a, const Eigen::VectorXd& rhs, SolverTimings* timings = nullptr);
Eigen::VectorXd solve_umfpack(const SparseMatrix& a, const Eigen::VectorXd& rhs, SolverTimings* timings = nullptr);

}  // namespace anisometric::fem
