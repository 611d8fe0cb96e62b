#include "anisometric/fem/solvers.hpp"

#include <chrono>
#include <stdexcept>

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

namespace anisometric::fem {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check(const SparseMatrix& a, const Eigen::VectorXd& rhs) {
  if (a.rows() != a.cols() || a.rows() != rhs.size()) throw std::invalid_argument("fem solver: matrix and right-hand side sizes differ");
  if (a.rows() == 0) throw std::invalid_argument("fem solver: empty system");
}

void check_finite(const Eigen::VectorXd& x, const char* who) {
  if (!x.allFinite()) throw std::runtime_error(std::string(who) + ": the solution is not finite");
}

}  // namespace

Eigen::VectorXd solve_spd_cholmod(const SparseMatrix& a, const Eigen::VectorXd& rhs, SolverTimings* timings) {
  check(a, rhs);
  auto t0 = std::chrono::steady_clock::now();
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
  llt.analyzePattern(a);
  const double t_an = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  llt.factorize(a);
  if (llt.info() != Eigen::Success) throw std::runtime_error("cholmod: factorisation failed (matrix not positive definite?)");
  const double t_f = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd x = llt.solve(rhs);
  if (llt.info() != Eigen::Success) throw std::runtime_error("cholmod: solve failed");
  check_finite(x, "cholmod");
  if (timings) *timings = {t_an, t_f, seconds_since(t0)};
  return x;
}

Eigen::VectorXd solve_umfpack(const SparseMatrix& a, const Eigen::VectorXd& rhs, SolverTimings* timings) {
  check(a, rhs);
  auto t0 = std::chrono::steady_clock::now();
  Eigen::UmfPackLU<SparseMatrix> lu;
  lu.analyzePattern(a);
  if (lu.info() != Eigen::Success) throw std::runtime_error("umfpack: symbolic analysis failed");
  const double t_an = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  lu.factorize(a);
  if (lu.info() != Eigen::Success) throw std::runtime_error("umfpack: factorisation failed (singular matrix?)");
  const double t_f = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd x = lu.solve(rhs);
  if (lu.info() != Eigen::Success) throw std::runtime_error("umfpack: solve failed");
  check_finite(x, "umfpack");
  if (timings) *timings = {t_an, t_f, seconds_since(t0)};
  return x;
}

}  // namespace anisometric::fem
