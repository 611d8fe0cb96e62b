// The Lagrange basis of degree 1..3 (lagrange_basis.hpp) and P3 interpolation errors.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "anisometric/interpolation_error.hpp"
#include "anisometric/lagrange_basis.hpp"
#include "anisometric/perturbed_mesh.hpp"
#include "anisometric/test_functions.hpp"

using namespace anisometric;

namespace {

// A full cubic: 0.3 + x + 2y - x^2 + 3xy + y^2/2 + x^3 - 2 x^2 y + x y^2 + 4 y^3 / 3.
const testing::CubicPolynomial kCubic({0.3, 1, 2, -1, 3, 0.5, 1, -2, 1, 4.0 / 3});

}  // namespace

TEST_CASE("Lagrange basis: Kronecker delta at the nodes, partition of unity, derivatives") {
  for (int k = 1; k <= 3; ++k) {
    const int n = lagrange_local_size(k);
    CHECK(n == (k + 1) * (k + 2) / 2);
    for (int i = 0; i < n; ++i) {
      const LagrangeBasisValues s = lagrange_basis(k, lagrange_node(k, i));
      for (int j = 0; j < n; ++j) CHECK(s.value[j] == doctest::Approx(i == j ? 1.0 : 0.0).epsilon(1e-14));
    }
    const std::array<double, 3> l{0.2, 0.45, 0.35};
    const LagrangeBasisValues s = lagrange_basis(k, l);
    double sum = 0;
    for (int j = 0; j < n; ++j) sum += s.value[j];
    CHECK(sum == doctest::Approx(1.0));
    // d1 and d2 against central differences in each barycentric variable
    const double h = 1e-5;
    for (int a = 0; a < 3; ++a) {
      std::array<double, 3> lp = l, lm = l;
      lp[a] += h, lm[a] -= h;
      const LagrangeBasisValues sp = lagrange_basis(k, lp), sm = lagrange_basis(k, lm);
      for (int j = 0; j < n; ++j) {
        CHECK(s.d1[j][a] == doctest::Approx((sp.value[j] - sm.value[j]) / (2 * h)).epsilon(1e-7));
        for (int b = 0; b < 3; ++b) {
          const int ab = a <= b ? (a == 0 ? b : a == 1 ? 2 + b : 5) : (b == 0 ? a : b == 1 ? 2 + a : 5);
          CHECK(s.d2[j][ab] == doctest::Approx((sp.d1[j][b] - sm.d1[j][b]) / (2 * h)).epsilon(1e-6));
        }
      }
    }
  }
  CHECK_THROWS_AS(lagrange_local_size(4), std::invalid_argument);
  CHECK_THROWS_AS(lagrange_basis(0, {1, 0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(lagrange_node(3, 10), std::invalid_argument);
}

TEST_CASE("P3 interpolation reproduces cubics on a perturbed mesh (both edge orientations)") {
  const TriangleMesh mesh = testing::perturbed_square(6);
  const EdgeTable edges = build_edges(mesh);
  const SmoothFunction& f = kCubic;
  const FeFunction uh = interpolate(mesh, edges, f, 3);
  CHECK(uh.edge_values.size() == 2 * edges.edges.size());
  CHECK(uh.cell_values.size() == mesh.num_triangles());
  for (Norm norm : {Norm::Lp, Norm::W1p})
    for (double p : {1.0, 2.0, 3.5, std::numeric_limits<double>::infinity()})
      CHECK(interpolation_error(mesh, edges, f, 3, norm, p).total < 1e-12);
  // P2 does not reproduce it: the check above is not vacuous
  CHECK(interpolation_error(mesh, edges, f, 2, Norm::Lp, 2).total > 1e-3);
}

TEST_CASE("P3 interpolation error converges like h^4 (L2) and h^3 (H1)") {
  const testing::SinExp u;
  std::vector<double> l2, h1;
  for (int n : {4, 8, 16, 32}) {
    const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, n, n);
    const EdgeTable edges = build_edges(mesh);
    l2.push_back(interpolation_error(mesh, edges, u, 3, Norm::Lp, 2).total);
    h1.push_back(interpolation_error(mesh, edges, u, 3, Norm::W1p, 2).total);
  }
  for (std::size_t i = 1; i < l2.size(); ++i) {
    const double r2 = std::log2(l2[i - 1] / l2[i]), r1 = std::log2(h1[i - 1] / h1[i]);
    MESSAGE("halving h: L2-P3 rate " << r2 << ", H1-P3 rate " << r1);
    CHECK(r2 == doctest::Approx(4.0).epsilon(0.06));
    CHECK(r1 == doctest::Approx(3.0).epsilon(0.06));
  }
}

TEST_CASE("P3 FE functions: bad sizes and non-finite values throw") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 2, 2);
  const EdgeTable edges = build_edges(mesh);
  const testing::SinExp u;
  FeFunction uh = interpolate(mesh, edges, u, 3);
  FeFunction bad = uh;
  bad.cell_values.pop_back();
  CHECK_THROWS_AS(fe_error(mesh, edges, bad, u, Norm::Lp, 2), std::invalid_argument);
  bad = uh;
  bad.edge_values.resize(edges.edges.size());  // one per edge: a P2 layout
  CHECK_THROWS_AS(fe_error(mesh, edges, bad, u, Norm::Lp, 2), std::invalid_argument);
  bad = uh;
  bad.cell_values[0] = std::nan("");
  CHECK_THROWS_AS(fe_error(mesh, edges, bad, u, Norm::W1p, 2), std::invalid_argument);
  bad = uh;
  bad.degree = 4;
  CHECK_THROWS_AS(fe_error(mesh, edges, bad, u, Norm::Lp, 2), std::invalid_argument);
  CHECK_THROWS_AS(interpolate(mesh, edges, u, 4), std::invalid_argument);
  CHECK(fe_error(mesh, edges, uh, u, Norm::Lp, 2).total > 0);
}
