// The P3 (degree 3, m = 4) metric pipeline: exponents, shape_matrix dispatch, the alpha limit,
// exact complexity and degenerate fourth derivatives.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "anisometric/metric_field.hpp"
#include "anisometric/shape_matrix.hpp"

using namespace anisometric;

namespace {

DerivativeField constant_field4(const TriangleMesh& mesh, const std::vector<double>& v) {
  DerivativeField d;
  d.order = 4;
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i) d.values.insert(d.values.end(), v.begin(), v.end());
  return d;
}

double rel_diff(const Sym2& p, const Sym2& q) {
  const double n = std::fabs(p.a - q.a) + std::fabs(p.b - q.b) + std::fabs(p.c - q.c);
  return n / std::fmax(std::fabs(p.a) + std::fabs(p.b) + std::fabs(p.c), std::fabs(q.a) + std::fabs(q.b) + std::fabs(q.c));
}

}  // namespace

TEST_CASE("P3 equidistribution exponents: L^p -1/(4p+2), W^{1,p} -tau/(2p) with 1/tau = 3/2 + 1/p") {
  CHECK(equidistribution_exponent({Norm::Lp, 2, 3, 0}) == doctest::Approx(-1.0 / 10));
  CHECK(equidistribution_exponent({Norm::W1p, 2, 3, 0}) == doctest::Approx(-1.0 / 8));
  CHECK(equidistribution_exponent({Norm::Lp, 3, 3, 0}) == doctest::Approx(-1.0 / 14));
  CHECK(equidistribution_exponent({Norm::W1p, 3, 3, 0}) == doctest::Approx(-1.0 / 11));
  CHECK(equidistribution_exponent({Norm::Lp, std::numeric_limits<double>::infinity(), 3, 0}) == 0);
  CHECK_THROWS_AS((MetricSpec{Norm::Lp, 2, 4, 0}).validate(), std::invalid_argument);
  CHECK_NOTHROW((MetricSpec{Norm::Lp, 2, 3, 0}).validate());
}

TEST_CASE("P3 shape_matrix: the quartic of the derivatives, the floor mu/alpha^2 and the cap") {
  // x^4 (f_xxxx = 24): Lambda = {|x| <= 1}; with alpha the floor 1/alpha^2 binds: diag(1, 1/alpha^2)
  const std::vector<double> x4{24, 0, 0, 0, 0};
  for (double alpha : {3.0, 100.0}) {
    const Sym2 h = shape_matrix({Norm::Lp, 2, 3, alpha}, x4);
    CHECK(rel_diff(h, Sym2{1, 0, 1 / (alpha * alpha)}) < 1e-6);
    // W1p: |grad x^4|^2 = 16 x^6 -> 16^(1/3) diag(1, 1/alpha^2)
    const Sym2 m = shape_matrix({Norm::W1p, 2, 3, alpha}, x4);
    CHECK(rel_diff(m, std::cbrt(16.0) * Sym2{1, 0, 1 / (alpha * alpha)}) < 1e-6);
  }
  // a random quartic: the dispatch is shape_lp_p3_relative / shape_w1p_p3 with ratio 1/alpha^2
  const std::vector<double> v{1.3, -0.4, 2.2, 0.7, -1.9};
  const Quartic pi = Quartic::from_derivatives(v[0], v[1], v[2], v[3], v[4]);
  CHECK(rel_diff(shape_matrix({Norm::Lp, 2, 3, 10}, v), cap_anisotropy(shape_lp_p3_relative(pi, 0.01), 10)) == 0);
  CHECK(rel_diff(shape_matrix({Norm::W1p, 2, 3, 10}, v), cap_anisotropy(shape_w1p_p3(pi, 0.01), 10)) == 0);
  CHECK_THROWS_AS(shape_matrix({Norm::Lp, 2, 3, 0}, std::vector<double>{1, 0, 1, 0}), std::invalid_argument);
  CHECK_THROWS_AS(shape_matrix({Norm::Lp, 2, 3, 0}, std::vector<double>{1, 0, NAN, 0, 1}), std::invalid_argument);
}

TEST_CASE("P3 shape_matrix with alpha: cond <= alpha^2, degenerate quartics included") {
  std::mt19937 rng(314);
  std::normal_distribution<double> normal;
  for (Norm norm : {Norm::Lp, Norm::W1p})
    for (double alpha : {0.0, 1.0, 10.0, 100.0}) {
      const MetricSpec spec{norm, 2, 3, alpha};
      const double a = alpha == 0 ? 1e6 : alpha;
      for (int i = 0; i < 60; ++i) {
        std::vector<double> v(5);
        for (double& x : v) x = normal(rng);
        if (i % 10 == 0) std::fill(v.begin() + 1, v.end(), 0.0);  // x^4
        if (i % 10 == 1) v = {0, 6, 0, 0, 0};                      // x^3 y
        if (i % 10 == 2) v = {0, 0, 4, 0, 0};                      // x^2 y^2
        if (i % 10 == 3) v = {24, 0, -8, 0, 24};                   // (x^2 - y^2)^2
        const Sym2 h = shape_matrix(spec, v);
        REQUIRE(h.finite());
        const Eigen2 e = eigen(h);
        const double lmin = h.det() / e.l1;
        CAPTURE(norm_name(norm, 2));
        CAPTURE(alpha);
        CAPTURE(i);
        CHECK(lmin > 0);
        CHECK(e.l1 / lmin <= a * a * (1 + 1e-6));
      }
    }
}

TEST_CASE("P3 build_metric_field: exact complexity, finite SPD metrics bounded by hmax for degenerate input") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 4, 4);
  const std::vector<std::vector<double>> inputs = {{0, 0, 0, 0, 0},     {24, 0, 0, 0, 0},   {0, 6, 0, 0, 0},
                                                   {0, 0, 4, 0, 0},     {24, 0, -8, 0, 24}, {0, 0, 0, 0, 1e-300},
                                                   {1e150, 0, 0, 0, 0}, {1.3, -0.4, 2.2, 0.7, -1.9}};
  for (Norm norm : {Norm::Lp, Norm::W1p})
    for (double alpha : {0.0, 10.0})
      for (const auto& v : inputs) {
        MetricOptions opt;
        opt.spec = {norm, 2, 3, alpha};
        opt.target_triangles = 100;
        opt.hmin = 1e-4;
        opt.hmax = 0.3;
        const auto r = build_metric_field(mesh, constant_field4(mesh, v), opt);
        for (const Sym2& h : r.metric) {
          REQUIRE(h.finite());
          const Eigen2 e = eigen(h);
          CHECK(e.l2 >= (1 - 1e-9) / (opt.hmax * opt.hmax));
          CHECK(e.l1 <= (1 + 1e-9) / (opt.hmin * opt.hmin));
        }
        CHECK(std::isfinite(r.predicted_triangles));
        if (v == inputs.back()) CHECK(r.predicted_triangles == doctest::Approx(100).epsilon(1e-6));
      }
  // order 3 derivatives for degree 3 are refused
  MetricOptions opt;
  opt.spec = {Norm::Lp, 2, 3, 0};
  DerivativeField d3;
  d3.order = 3;
  d3.values.assign(4 * mesh.num_vertices(), 1.0);
  CHECK_THROWS_AS(build_metric_field(mesh, d3, opt), std::invalid_argument);
}
