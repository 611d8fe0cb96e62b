// Metric fields: exponents, exact complexity, clamps and degenerate input.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "anisometric/metric_field.hpp"

using namespace anisometric;

namespace {

DerivativeField constant_field(const TriangleMesh& mesh, std::vector<double> v) {
  DerivativeField d;
  d.order = static_cast<int>(v.size()) - 1;
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i) d.values.insert(d.values.end(), v.begin(), v.end());
  return d;
}

bool spd_bounded(const Sym2& h, double hmin, double hmax) {
  if (!h.finite()) return false;
  const Eigen2 e = eigen(h);
  return e.l2 >= (1 - 1e-12) / (hmax * hmax) && e.l1 <= (1 + 1e-12) / (hmin * hmin);
}

}  // namespace

TEST_CASE("equidistribution exponents (secOptAniso4p2, eq. optMetric)") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(equidistribution_exponent({Norm::Lp, 2, 1, 0}) == doctest::Approx(-1.0 / 6));
  CHECK(equidistribution_exponent({Norm::Lp, 2, 2, 0}) == doctest::Approx(-1.0 / 8));
  CHECK(equidistribution_exponent({Norm::W1p, 2, 1, 0}) == doctest::Approx(-1.0 / 4));
  CHECK(equidistribution_exponent({Norm::W1p, 2, 2, 0}) == doctest::Approx(-1.0 / 6));
  CHECK(equidistribution_exponent({Norm::Lp, 1, 1, 0}) == doctest::Approx(-1.0 / 4));
  CHECK(equidistribution_exponent({Norm::Lp, inf, 2, 0}) == 0);
  CHECK(equidistribution_exponent({Norm::W1p, inf, 1, 0}) == 0);
}

TEST_CASE("norm names") {
  double p = 7;
  CHECK(parse_norm("L2", &p) == Norm::Lp);
  CHECK(p == 2);
  CHECK(parse_norm("h1") == Norm::W1p);
  CHECK(parse_norm("W1p") == Norm::W1p);
  CHECK_THROWS_AS(parse_norm("H2"), std::invalid_argument);
}

TEST_CASE("exact complexity on an analytic field: f = a x^2 + c y^2, L2-P1") {
  // [pi] = diag(a, c), h = C (ac)^(-1/6) diag(a, c), sqrt det h = C (ac)^(1/3),
  // N = 4/sqrt3 * |Omega| * C (ac)^(1/3).
  const TriangleMesh mesh = structured_rectangle(0, 2, 0, 1, 10, 5);
  const double a = 3, c = 0.5, N = 1234;
  MetricOptions opt;
  opt.spec = {Norm::Lp, 2, 1, 0};
  opt.target_triangles = N;
  opt.hmin = 1e-8;
  opt.hmax = 10;
  const auto result = build_metric_field(mesh, constant_field(mesh, {2 * a, 0, 2 * c}), opt);
  CHECK(result.predicted_triangles == doctest::Approx(N).epsilon(1e-9));
  CHECK(predicted_triangle_count(mesh, result.metric) == doctest::Approx(N).epsilon(1e-9));
  const double C = N * std::sqrt(3.0) / (4 * 2 * std::cbrt(a * c));
  const double s = C * std::pow(a * c, -1.0 / 6);
  for (const Sym2& h : result.metric) {
    CHECK(h.a == doctest::Approx(s * a).epsilon(1e-9));
    CHECK(h.b == doctest::Approx(0).epsilon(1e-9));
    CHECK(h.c == doctest::Approx(s * c).epsilon(1e-9));
  }
}

TEST_CASE("requested complexity is hit with active clamps, on a varying field") {
  const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, 40, 40);
  DerivativeField d;
  d.order = 2;
  for (const Vec2& z : mesh.vertices) {
    // Hessian of exp(4x) + y^4: grows fast in x, vanishes along y = 0 in y
    d.values.insert(d.values.end(), {16 * std::exp(4 * z.x), 0, 12 * z.y * z.y});
  }
  for (Norm norm : {Norm::Lp, Norm::W1p}) {
    MetricOptions opt;
    opt.spec = {norm, 2, 1, 100};
    opt.hmin = 1e-3;
    opt.hmax = 0.2;  // active: the flat part wants larger triangles
    for (double N : {500.0, 5000.0, 50000.0}) {
      opt.target_triangles = N;
      const auto r = build_metric_field(mesh, d, opt);
      CHECK(r.predicted_triangles == doctest::Approx(N).epsilon(1e-6));
      CHECK(predicted_triangle_count(mesh, r.metric) == doctest::Approx(N).epsilon(1e-6));
      for (const Sym2& h : r.metric) CHECK(spd_bounded(h, opt.hmin, opt.hmax));
    }
  }
}

TEST_CASE("unreachable targets saturate at the clamps instead of failing") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 4, 4);
  MetricOptions opt;
  opt.spec = {Norm::Lp, 2, 1, 0};
  opt.hmin = 0.1;
  opt.hmax = 0.5;
  opt.target_triangles = 1;  // fewer than hmax allows
  auto r = build_metric_field(mesh, constant_field(mesh, {2, 0, 2}), opt);
  CHECK(r.predicted_triangles == doctest::Approx(4 / std::sqrt(3.0) * 4));  // |Omega| / hmax^2
  opt.target_triangles = 1e9;  // more than hmin allows
  r = build_metric_field(mesh, constant_field(mesh, {2, 0, 2}), opt);
  CHECK(r.predicted_triangles == doctest::Approx(4 / std::sqrt(3.0) * 100));
}

TEST_CASE("degenerate derivatives give finite SPD metrics bounded by hmax, never NaN") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 3, 3);
  const std::vector<std::vector<double>> p1_inputs = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1e-300, 0, 0}, {1e150, 0, 0}};
  const std::vector<std::vector<double>> p2_inputs = {{0, 0, 0, 0}, {6, 0, 0, 0},  {0, 2, 0, 0},
                                                      {0, 0, 0, 1e-300}, {1e100, 0, 0, 0}, {6, 0, 6, 0}};
  for (Norm norm : {Norm::Lp, Norm::W1p})
    for (double alpha : {0.0, 10.0}) {
      for (int degree : {1, 2}) {
        for (const auto& v : degree == 1 ? p1_inputs : p2_inputs) {
          MetricOptions opt;
          opt.spec = {norm, 2, degree, alpha};
          opt.target_triangles = 100;
          opt.hmin = 1e-4;
          opt.hmax = 0.3;
          const auto r = build_metric_field(mesh, constant_field(mesh, v), opt);
          for (const Sym2& h : r.metric) CHECK(spd_bounded(h, opt.hmin, opt.hmax));
          CHECK(std::isfinite(r.predicted_triangles));
        }
      }
    }
}

TEST_CASE("bad input is refused with an exception, not a NaN") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 2, 2);
  MetricOptions opt;
  opt.spec = {Norm::Lp, 2, 1, 0};
  auto d = constant_field(mesh, {1, 0, 1});
  d.values[4] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(build_metric_field(mesh, d, opt), std::invalid_argument);
  d = constant_field(mesh, {1, 0, 1, 0});  // order 3 for degree 1
  CHECK_THROWS_AS(build_metric_field(mesh, d, opt), std::invalid_argument);
  d = constant_field(mesh, {1, 0, 1});
  d.values.pop_back();
  CHECK_THROWS_AS(build_metric_field(mesh, d, opt), std::invalid_argument);
  opt.hmin = 2, opt.hmax = 1;
  CHECK_THROWS_AS(build_metric_field(mesh, constant_field(mesh, {1, 0, 1}), opt), std::invalid_argument);
  opt.hmin = 0.01, opt.hmax = 1, opt.target_triangles = -5;
  CHECK_THROWS_AS(build_metric_field(mesh, constant_field(mesh, {1, 0, 1}), opt), std::invalid_argument);
  opt.target_triangles = 10;
  opt.spec.p = 0.5;
  CHECK_THROWS_AS(build_metric_field(mesh, constant_field(mesh, {1, 0, 1}), opt), std::invalid_argument);
  opt.spec.p = 2;
  opt.spec.alpha = 0.5;
  CHECK_THROWS_AS(build_metric_field(mesh, constant_field(mesh, {1, 0, 1}), opt), std::invalid_argument);
}

TEST_CASE("shape_matrix with alpha: cond <= alpha^2 for all four generators, degenerate input included") {
  std::mt19937 rng(99);
  std::normal_distribution<double> normal;
  for (int degree : {1, 2})
    for (Norm norm : {Norm::Lp, Norm::W1p})
      for (double alpha : {1.0, 10.0, 100.0}) {
        const MetricSpec spec{norm, 2, degree, alpha};
        for (int i = 0; i < 300; ++i) {
          std::vector<double> v(degree + 2);
          for (double& x : v) x = normal(rng);
          if (i % 10 == 0) std::fill(v.begin() + 1, v.end(), 0.0);  // x^m: rank one / disc = 0
          if (i % 10 == 1 && degree == 2) v = {0, 2, 0, 0};          // x^2 y
          const Eigen2 e = eigen(shape_matrix(spec, v));
          CAPTURE(norm_name(norm, 2));
          CAPTURE(degree);
          CHECK(e.l2 > 0);
          CHECK(e.l1 / e.l2 <= alpha * alpha * (1 + 1e-9));
        }
      }
}

TEST_CASE("diameter constraint tied to the final scale: rank-one and zero derivatives (eq. family2, Prop. family3)") {
  // f = x^2 (P1: [pi] = diag(1, 0)) and f = x^2 y (P2: a double root): without the constraint
  // the optimum is infinitely stretched along y; with it every final eigenvalue is >= 1/D^2
  // (the fixed point of delta_v = 1/(C (det h)^e D^2)), the count is met, and where the
  // constraint is inactive the metric is unchanged.
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 8, 8);
  const double D = 0.05;
  for (const auto& [spec, v] : {std::pair{MetricSpec{Norm::Lp, 2, 1, 0}, std::vector<double>{2, 0, 0}},
                                std::pair{MetricSpec{Norm::W1p, 2, 1, 0}, std::vector<double>{2, 0, 0}},
                                std::pair{MetricSpec{Norm::Lp, 2, 2, 0}, std::vector<double>{0, 2, 0, 0}},
                                std::pair{MetricSpec{Norm::W1p, 2, 2, 0}, std::vector<double>{0, 2, 0, 0}}}) {
    CAPTURE(spec.degree);
    CAPTURE(v[0]);
    MetricOptions opt;
    opt.spec = spec;
    opt.target_triangles = 3000;
    opt.hmin = 1e-8;
    opt.hmax = 10;
    opt.max_diameter = D;
    const auto r = build_metric_field(mesh, constant_field(mesh, v), opt);
    CHECK(r.predicted_triangles == doctest::Approx(3000).epsilon(1e-6));
    for (const Sym2& h : r.metric) {
      REQUIRE(spd_bounded(h, opt.hmin, opt.hmax));
      CHECK(eigen(h).l2 >= (1 - 1e-3) / (D * D));
    }
  }
  // x^2 + y^2 at a count where the isotropic optimum's edges are far below D: no change
  MetricOptions opt;
  opt.spec = {Norm::Lp, 2, 1, 0};
  opt.target_triangles = 3000;
  opt.hmin = 1e-8;
  opt.hmax = 10;
  const auto raw = build_metric_field(mesh, constant_field(mesh, {2, 0, 2}), opt);
  opt.max_diameter = 1;
  const auto constrained = build_metric_field(mesh, constant_field(mesh, {2, 0, 2}), opt);
  for (std::size_t i = 0; i < raw.metric.size(); ++i) CHECK(constrained.metric[i].a == doctest::Approx(raw.metric[i].a).epsilon(1e-12));
  // no derivative anywhere: the count cannot depend on C, the clamps decide (as without it)
  const auto flat = build_metric_field(mesh, constant_field(mesh, {0, 0, 0}), opt);
  for (const Sym2& h : flat.metric) CHECK(eigen(h).l1 == doctest::Approx(1 / (opt.hmax * opt.hmax)));
  opt.max_diameter = -1;
  CHECK_THROWS_AS(build_metric_field(mesh, constant_field(mesh, {2, 0, 2}), opt), std::invalid_argument);
}

TEST_CASE("patch supremum: the inflection line of a straight layer is refined like its flanks (secOptAniso3)") {
  // f = tanh(x / 0.1): pi_z = f''(x)/2 dx^2 vanishes on the line x = 0, where |f'| is largest.
  // The point value gives the coarsest metric the diameter constraint allows there (a hole in
  // the layer); the supremum over the vertex patch sees |f''(h)| of the neighbours and sizes
  // the line like the vertices beside it.
  const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, 40, 40);
  DerivativeField d;
  d.order = 2;
  for (Vec2 p : mesh.vertices) {
    const double t = std::tanh(p.x / 0.1), f2 = -2 / 0.01 * t * (1 - t * t);
    d.values.insert(d.values.end(), {f2, 0.0, 0.0});
  }
  MetricOptions opt;
  opt.spec = {Norm::Lp, 2, 1, 0};
  opt.target_triangles = 2000;
  opt.hmin = 1e-6;
  opt.hmax = 2;
  opt.max_diameter = diameter_bound(10, 4, 2000);
  const auto across = [&](const MetricFieldResult& r, double x) {  // the smallest size at y = 0
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      if (std::fabs(mesh.vertices[v].x - x) < 1e-9 && std::fabs(mesh.vertices[v].y) < 1e-9)
        return 1 / std::sqrt(eigen(r.metric[v]).l1);
    FAIL("no vertex at (x, 0)");
    return 0.0;
  };
  const auto point = build_metric_field(mesh, d, opt);
  CHECK(across(point, 0) >= opt.max_diameter * (1 - 1e-3));  // isotropic at the floor: a hole
  CHECK(across(point, 0.05) < opt.max_diameter / 20);
  opt.patch_supremum = true;
  const auto patch = build_metric_field(mesh, d, opt);
  CHECK(patch.predicted_triangles == doctest::Approx(2000).epsilon(1e-6));
  CHECK(across(patch, 0) == doctest::Approx(across(patch, 0.05)).epsilon(0.02));
  CHECK(across(patch, 0) < opt.max_diameter / 20);
  // a constant field is its own patch supremum: the same metric
  const DerivativeField c = constant_field(mesh, {3, 1, 2});
  const auto a = build_metric_field(mesh, c, opt);
  opt.patch_supremum = false;
  const auto b = build_metric_field(mesh, c, opt);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) CHECK(a.metric[v].b == doctest::Approx(b.metric[v].b).epsilon(1e-9));
}
