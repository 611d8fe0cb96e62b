// The normal-equation fast path of the recovery's fits (detail/normal_equations.hpp): exact
// solutions on well-conditioned monomial Gram matrices, and the decision to fall back to the
// pivoted QR on degenerate (collinear, nearly collinear) patches, never accepting a patch the
// QR's rank test |R_kk| > tol |R_00| would reject.
#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

#include "anisometric/detail/normal_equations.hpp"

using namespace anisometric::detail;

namespace {

constexpr int kP = 6;  // the quadratic monomials 1, x, y, x^2, xy, y^2
constexpr double kTol = 1e-6;

struct Patch {
  Eigen::Matrix<double, Eigen::Dynamic, kP> phi;
};

Patch patch_of(const std::vector<double>& x, const std::vector<double>& y) {
  Patch p;
  p.phi.resize(static_cast<Eigen::Index>(x.size()), kP);
  for (std::size_t i = 0; i < x.size(); ++i)
    p.phi.row(static_cast<Eigen::Index>(i)) << 1, x[i], y[i], x[i] * x[i], x[i] * y[i], y[i] * y[i];
  return p;
}

bool accepted(const Patch& p, ScaledCholesky<kP>& chol) {
  double g[kP][kP];
  const Eigen::Matrix<double, kP, kP> gram = p.phi.transpose() * p.phi;
  for (int i = 0; i < kP; ++i)
    for (int j = 0; j < kP; ++j) g[i][j] = gram(i, j);
  return scaled_cholesky<kP>(g, kTol, chol);
}

// n points in the unit disc, the y coordinates scaled by `flat` (a patch of aspect 1/flat).
Patch random_patch(std::mt19937& rng, int n, double flat) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> x, y;
  while (static_cast<int>(x.size()) < n) {
    const double a = u(rng), b = u(rng);
    if (a * a + b * b <= 1) x.push_back(a), y.push_back(flat * b);
  }
  return patch_of(x, y);
}

}  // namespace

TEST_CASE("normal equations: a well-conditioned patch is solved exactly") {
  std::mt19937 rng(5);
  const Patch p = random_patch(rng, 12, 1.0);
  ScaledCholesky<kP> chol;
  REQUIRE(accepted(p, chol));
  const double coef[kP] = {0.5, -1.25, 2.0, 3.5, -0.75, 1.5};
  const Eigen::Matrix<double, kP, 1> c = Eigen::Map<const Eigen::Matrix<double, kP, 1>>(coef);
  const Eigen::VectorXd b = p.phi * c;
  const Eigen::Matrix<double, kP, 1> rhs = p.phi.transpose() * b;
  double y[kP], x[kP];
  for (int j = 0; j < kP; ++j) y[j] = rhs(j);
  chol.solve(y, x);
  for (int j = 0; j < kP; ++j) CHECK(x[j] == doctest::Approx(coef[j]).epsilon(1e-12));
}

TEST_CASE("normal equations: degenerate patches fall back to the pivoted QR") {
  ScaledCholesky<kP> chol;
  // collinear: y = 0.3 x, the quadratics in y are combinations of those in x
  std::vector<double> x, y;
  for (int i = 0; i < 10; ++i) x.push_back(-1 + 0.2 * i), y.push_back(0.3 * (-1 + 0.2 * i));
  CHECK_FALSE(accepted(patch_of(x, y), chol));
  // five points cannot determine six coefficients (a singular Gram matrix)
  std::mt19937 rng(7);
  CHECK_FALSE(accepted(random_patch(rng, 5, 1.0), chol));
  // a zero column (every y = 0)
  std::vector<double> zero(10, 0.0);
  CHECK_FALSE(accepted(patch_of(x, zero), chol));
  // nearly collinear, aspect 1e6: cond(Phi) ~ 1e12 is far beyond the rank tolerance
  CHECK_FALSE(accepted(random_patch(rng, 12, 1e-6), chol));
  // mildly anisotropic (aspect 3): accepted
  CHECK(accepted(random_patch(rng, 12, 1.0 / 3), chol));
}

TEST_CASE("normal equations: never accept a patch the pivoted QR's rank test rejects") {
  std::mt19937 rng(11);
  int accepted_count = 0, rejected_count = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double flat = std::pow(10.0, -5.0 * (trial % 40) / 39.0);  // aspect 1 .. 1e5
    const Patch p = random_patch(rng, 8 + trial % 9, flat);
    ScaledCholesky<kP> chol;
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
    qr.setThreshold(kTol);
    qr.compute(Eigen::MatrixXd(p.phi));
    const bool fast = accepted(p, chol);
    if (fast) {
      CAPTURE(flat);
      CHECK(qr.rank() == kP);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(p.phi));
      CHECK(svd.singularValues()(0) / svd.singularValues()(kP - 1) < kRankMargin / kTol);
    }
    (fast ? accepted_count : rejected_count)++;
  }
  // both branches are exercised: the quadratic Gram of an aspect-1e5 patch has cond ~ 1e10
  CHECK(accepted_count > 100);
  CHECK(rejected_count > 50);
}

TEST_CASE("normal equations: an odd size (the quartic fit, 15 coefficients, padded rows) solves exactly, partially too") {
  constexpr int kQ = 15;  // 1, x, y, ..., y^4
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix<double, Eigen::Dynamic, kQ> phi(30, kQ);
  for (int i = 0; i < 30; ++i) {
    const double x = u(rng), y = u(rng);
    for (int deg = 0, k = 0; deg <= 4; ++deg)
      for (int j = 0; j <= deg; ++j, ++k) phi(i, k) = std::pow(x, deg - j) * std::pow(y, j);
  }
  const Eigen::Matrix<double, kQ, kQ> gram = phi.transpose() * phi;
  double g[kQ][kQ];
  for (int i = 0; i < kQ; ++i)
    for (int j = 0; j < kQ; ++j) g[i][j] = j >= i ? gram(i, j) : 0.0;  // the upper triangle is all it reads
  ScaledCholesky<kQ> chol;
  REQUIRE(scaled_cholesky<kQ>(g, kTol, chol));
  Eigen::Matrix<double, kQ, 1> c;
  for (int k = 0; k < kQ; ++k) c(k) = 0.25 * (k + 1) * (k % 2 ? -1 : 1);
  const Eigen::Matrix<double, kQ, 1> rhs = phi.transpose() * (phi * c);
  double y[kQ], x[kQ], part[kQ];
  for (int j = 0; j < kQ; ++j) y[j] = rhs(j);
  chol.solve(y, x);
  chol.solve(y, part, 6, 4);  // the cubic coefficients only
  for (int j = 0; j < kQ; ++j) CHECK(x[j] == doctest::Approx(c(j)).epsilon(1e-9));
  for (int j = 6; j < 10; ++j) CHECK(part[j] == x[j]);
  // the condition bound bounds the true condition number of the scaled matrix
  Eigen::Matrix<double, kQ, kQ> gs = gram;
  for (int i = 0; i < kQ; ++i)
    for (int j = 0; j < kQ; ++j) gs(i, j) *= chol.scale[i] * chol.scale[j];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kQ, kQ>> eig(gs);
  CHECK(eig.eigenvalues()(kQ - 1) / eig.eigenvalues()(0) <= chol.kappa);
}
