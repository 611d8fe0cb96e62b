// P1/P2 interpolation and FE errors in L^p and W^{1,p} (composite Dunavant quadrature).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "anisometric/interpolation_error.hpp"
#include "anisometric/quadrature.hpp"
#include "anisometric/perturbed_mesh.hpp"
#include "anisometric/reference_function.hpp"
#include "anisometric/test_functions.hpp"

using namespace anisometric;
using testing::CubicPolynomial;
using testing::SinExp;

namespace {

const double kInf = std::numeric_limits<double>::infinity();

// NaN in the half plane x > 0.5.
class Bad final : public SmoothFunction {
 public:
  Taylor3 taylor(double x, double, int) const override {
    Taylor3 t;
    t.f = x > 0.5 ? std::numeric_limits<double>::quiet_NaN() : x;
    return t;
  }
};

double slope(const std::vector<double>& h, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TriangleMesh reference_triangle() {
  TriangleMesh m;
  m.vertices = {{0, 0}, {1, 0}, {0, 1}};
  m.triangles = {{0, 1, 2}};
  return m;
}

}  // namespace

TEST_CASE("triangle rules and the composite rule are exact to their degree") {
  auto exact = [](int a, int b) {  // 2 a! b! / (a+b+2)!: mean of xi^a eta^b on the triangle
    double r = 2;
    for (int i = 2; i <= a; ++i) r *= i;
    for (int i = 2; i <= b; ++i) r *= i;
    for (int i = 2; i <= a + b + 2; ++i) r /= i;
    return r;
  };
  for (int d = 1; d <= 8; ++d) {
    const int dd = dunavant_rule_degree(d);
    CHECK(dd >= d);
    for (int s : {1, 3}) {
      const auto rule = s == 1 ? std::vector<QuadraturePoint>(dunavant_rule(d).begin(), dunavant_rule(d).end())
                               : composite_rule(s, d);
      for (const auto& q : rule) {
        CHECK(q.w > 0);
        CHECK(q.xi > 0);
        CHECK(q.eta > 0);
        CHECK(q.xi + q.eta < 1);
      }
      for (int n = 0; n <= dd; ++n)
        for (int a = 0; a <= n; ++a) {
          double sum = 0;
          for (const auto& q : rule) sum += q.w * std::pow(q.xi, a) * std::pow(q.eta, n - a);
          CHECK(sum == doctest::Approx(exact(a, n - a)).epsilon(1e-14));
        }
      // and not exact one degree above (for the single rules)
      if (s == 1 && dd < 8) {
        double worst = 0;
        for (int a = 0; a <= dd + 1; ++a) {
          double sum = 0;
          for (const auto& q : rule) sum += q.w * std::pow(q.xi, a) * std::pow(q.eta, dd + 1 - a);
          worst = std::fmax(worst, std::fabs(sum - exact(a, dd + 1 - a)));
        }
        CHECK(worst > 1e-8);
      }
    }
  }
  CHECK(dunavant_rule(6).size() == 12);
  CHECK(dunavant_rule(8).size() == 16);
  CHECK(composite_rule(4, 6).size() == 16 * 12);
  CHECK(composite_nodes(4).size() == 15);
  CHECK_THROWS_AS(dunavant_rule(9), std::invalid_argument);
  CHECK_THROWS_AS(composite_rule(0, 6), std::invalid_argument);
}

TEST_CASE("interpolation errors vanish on polynomials of the FE degree") {
  const TriangleMesh mesh = testing::perturbed_square(5);
  const EdgeTable edges = build_edges(mesh);
  const CubicPolynomial linear({0.3, -1.2, 2.5, 0, 0, 0, 0, 0, 0, 0});
  const CubicPolynomial quadratic({0.3, -1.2, 2.5, 1.7, -0.8, 3.1, 0, 0, 0, 0});
  for (double p : {1.0, 2.0, 3.5, kInf})
    for (Norm norm : {Norm::Lp, Norm::W1p}) {
      CHECK(interpolation_error(mesh, edges, linear, 1, norm, p).total < 1e-12);
      CHECK(interpolation_error(mesh, edges, linear, 2, norm, p).total < 1e-12);
      CHECK(interpolation_error(mesh, edges, quadratic, 2, norm, p).total < 1e-12);
      // and do not vanish one degree above
      CHECK(interpolation_error(mesh, edges, quadratic, 1, norm, p).total > 1e-3);
    }
  const InterpolationErrors e = interpolation_errors(mesh, quadratic);
  CHECK(e.L2_P2 < 1e-12);
  CHECK(e.H1_P2 < 1e-12);
  CHECK(e.L2_P1 > 1e-3);
  CHECK(e.H1_P1 > 1e-3);
}

TEST_CASE("interpolation error of x^2 on the reference triangle, by hand") {
  // I_1 f = x, e = x - x^2: ||e||_L1 = int x(1-x)^2 = 1/12, ||e||_L2^2 = int x^2(1-x)^3 = 1/60,
  // ||e||_L3^3 = int x^3 (1-x)^4 = 1/280, max e = 1/4 (at (1/2, 0)); grad e = (1 - 2x, 0):
  // ||.||_L2^2 = int (1-2x)^2 (1-x) = 1/6, max = 1 (at the vertices).
  const TriangleMesh mesh = reference_triangle();
  const EdgeTable edges = build_edges(mesh);
  const CubicPolynomial f({0, 0, 0, 1, 0, 0, 0, 0, 0, 0});
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::Lp, 1).total == doctest::Approx(1.0 / 12).epsilon(1e-13));
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::Lp, 2).total == doctest::Approx(std::sqrt(1.0 / 60)).epsilon(1e-13));
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::Lp, 3).total == doctest::Approx(std::cbrt(1.0 / 280)).epsilon(1e-12));
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::Lp, kInf).total == doctest::Approx(0.25).epsilon(1e-14));
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::W1p, 2).total == doctest::Approx(std::sqrt(1.0 / 6)).epsilon(1e-13));
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::W1p, kInf).total == doctest::Approx(1.0).epsilon(1e-14));
  // P2 of x^3 + x y^2 on the reference triangle equals P2 of the same triangle scaled: error
  // scales like |T|^(1/2) h^3 in L2 -> check the scaling law exactly (cubic f is homogeneous).
  TriangleMesh big = mesh;
  for (auto& v : big.vertices) v = {3 * v.x, 3 * v.y};
  const CubicPolynomial cubic({0, 0, 0, 0, 0, 0, 1, 0, 1, 0});
  const double e1 = interpolation_error(mesh, edges, cubic, 2, Norm::Lp, 2).total;
  const double e3 = interpolation_error(big, edges, cubic, 2, Norm::Lp, 2).total;
  const double g1 = interpolation_error(mesh, edges, cubic, 2, Norm::W1p, 2).total;
  const double g3 = interpolation_error(big, edges, cubic, 2, Norm::W1p, 2).total;
  CHECK(e1 > 1e-3);
  CHECK(e3 / e1 == doctest::Approx(81.0).epsilon(1e-12));  // 3^3 * 3 (from |T|^(1/2))
  CHECK(g3 / g1 == doctest::Approx(27.0).epsilon(1e-12));  // 3^2 * 3
}

TEST_CASE("large p and huge values do not overflow") {
  // e = c (x - x^2) for f = c x^2: every norm is homogeneous of degree 1 in c; |e|^60 for
  // c = 1e10 is ~1e563 and |e|^2 for c = 1e200 is ~1e399, both beyond the double range.
  const TriangleMesh mesh = reference_triangle();
  const EdgeTable edges = build_edges(mesh);
  const CubicPolynomial f1({0, 0, 0, 1, 0, 0, 0, 0, 0, 0});
  for (auto [c, p] : {std::pair{1e10, 60.0}, std::pair{1e200, 2.0}, std::pair{1e200, 7.0}}) {
    const CubicPolynomial fc({0, 0, 0, c, 0, 0, 0, 0, 0, 0});
    for (Norm norm : {Norm::Lp, Norm::W1p}) {
      const double e1 = interpolation_error(mesh, edges, f1, 1, norm, p).total;
      const double ec = interpolation_error(mesh, edges, fc, 1, norm, p).total;
      CHECK(std::isfinite(ec));
      CHECK(ec / c == doctest::Approx(e1).epsilon(1e-12));
    }
  }
  // L^p -> L^inf: ||e||_p <= |T|^(1/p) ||e||_inf, and ||e||_p / |T|^(1/p) increases with p
  double prev = 0;
  for (double p : {1.0, 2.0, 4.0, 16.0, 64.0}) {
    const double ep = interpolation_error(mesh, edges, f1, 1, Norm::Lp, p).total / std::pow(0.5, 1 / p);
    CHECK(ep > prev);
    CHECK(ep <= 0.25 + 1e-15);
    prev = ep;
  }
  CHECK(prev > 0.2);
}

TEST_CASE("L^inf interpolation error of x^2 on a structured mesh is h^2/4") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 8, 8);
  const EdgeTable edges = build_edges(mesh);
  const CubicPolynomial f({0, 0, 0, 1, 0, 0, 0, 0, 0, 0});
  const ErrorResult r = interpolation_error(mesh, edges, f, 1, Norm::Lp, kInf);
  CHECK(r.total == doctest::Approx(1.0 / 256).epsilon(1e-13));
  for (double et : r.per_triangle) CHECK(et == doctest::Approx(1.0 / 256).epsilon(1e-13));
  // gradient: grad(I f - f) = (h(2i+1) - 2x, 0), max over T = h
  CHECK(interpolation_error(mesh, edges, f, 1, Norm::W1p, kInf).total == doctest::Approx(1.0 / 8).epsilon(1e-13));
}

TEST_CASE("convergence rates on uniform meshes") {
  const SinExp u;
  std::vector<double> h, l2p1, h1p1, l2p2, h1p2;
  for (int n : {4, 8, 16, 32}) {
    const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, n, n);
    const InterpolationErrors e = interpolation_errors(mesh, u);
    h.push_back(2.0 / n);
    l2p1.push_back(e.L2_P1);
    h1p1.push_back(e.H1_P1);
    l2p2.push_back(e.L2_P2);
    h1p2.push_back(e.H1_P2);
  }
  CHECK(slope(h, l2p1) == doctest::Approx(2.0).epsilon(0.15 / 2));
  CHECK(slope(h, h1p1) == doctest::Approx(1.0).epsilon(0.15));
  CHECK(slope(h, l2p2) == doctest::Approx(3.0).epsilon(0.15 / 3));
  CHECK(slope(h, h1p2) == doctest::Approx(2.0).epsilon(0.15 / 2));
  MESSAGE("rates L2P1 " << slope(h, l2p1) << " H1P1 " << slope(h, h1p1) << " L2P2 " << slope(h, l2p2) << " H1P2 "
                        << slope(h, h1p2));
}

TEST_CASE("fe_error of an FE function against its own polynomial vanishes; totals and per-triangle agree") {
  const TriangleMesh mesh = testing::perturbed_square(4);
  const EdgeTable edges = build_edges(mesh);
  const CubicPolynomial q({1.0, 0.5, -0.25, 2.0, 1.5, -1.0, 0, 0, 0, 0});
  // P2 nodal values set by hand: vertices, then edge midpoints in build_edges order
  FeFunction uh;
  uh.degree = 2;
  for (const Vec2& v : mesh.vertices) uh.vertex_values.push_back(q.value(v.x, v.y));
  for (const auto& e : edges.edges) {
    const Vec2 a = mesh.vertices[e[0]], b = mesh.vertices[e[1]];
    uh.edge_values.push_back(q.value(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)));
  }
  for (double p : {1.0, 2.0, kInf}) {
    CHECK(fe_error(mesh, edges, uh, q, Norm::Lp, p).total < 1e-12);
    CHECK(fe_error(mesh, edges, uh, q, Norm::W1p, p).total < 1e-12);
  }
  // swapping two edge values breaks it (the edge numbering is used)
  FeFunction wrong = uh;
  std::swap(wrong.edge_values[0], wrong.edge_values[5]);
  CHECK(fe_error(mesh, edges, wrong, q, Norm::Lp, 2).total > 1e-3);
  // P1 with arbitrary values against the affine function on one triangle
  const TriangleMesh one = reference_triangle();
  const EdgeTable one_edges = build_edges(one);
  FeFunction lin{1, {0.7, -2.0, 4.0}, {}, {}};
  const CubicPolynomial aff({0.7, -2.7, 3.3, 0, 0, 0, 0, 0, 0, 0});  // 0.7 + (-2 - 0.7) x + (4 - 0.7) y
  CHECK(fe_error(one, one_edges, lin, aff, Norm::Lp, 2).total < 1e-14);
  CHECK(fe_error(one, one_edges, lin, aff, Norm::W1p, kInf).total < 1e-14);

  // total = (sum e_T^p)^(1/p) and = max for p = inf
  const SinExp u;
  for (double p : {1.0, 2.0, 3.0}) {
    const ErrorResult r = fe_error(mesh, edges, uh, u, Norm::W1p, p);
    double s = 0;
    for (double et : r.per_triangle) s += std::pow(et, p);
    CHECK(r.total == doctest::Approx(std::pow(s, 1 / p)).epsilon(1e-12));
  }
  const ErrorResult ri = fe_error(mesh, edges, uh, u, Norm::Lp, kInf);
  double mx = 0;
  for (double et : ri.per_triangle) mx = std::fmax(mx, et);
  CHECK(ri.total == mx);
  // L^inf dominates the L^2 mean: ||e||_2 <= |Omega|^(1/2) ||e||_inf
  CHECK(fe_error(mesh, edges, uh, u, Norm::Lp, 2).total <= 2 * ri.total);
  // interpolation_errors agrees with the individual calls
  const InterpolationErrors all = interpolation_errors(mesh, u, {3});
  const QuadratureOptions q3{3};
  CHECK(all.L2_P1 == doctest::Approx(interpolation_error(mesh, edges, u, 1, Norm::Lp, 2, q3).total).epsilon(1e-14));
  CHECK(all.H1_P1 == doctest::Approx(interpolation_error(mesh, edges, u, 1, Norm::W1p, 2, q3).total).epsilon(1e-14));
  CHECK(all.L2_P2 == doctest::Approx(interpolation_error(mesh, edges, u, 2, Norm::Lp, 2, q3).total).epsilon(1e-14));
  CHECK(all.H1_P2 == doctest::Approx(interpolation_error(mesh, edges, u, 2, Norm::W1p, 2, q3).total).epsilon(1e-14));
}

TEST_CASE("fe_error: bad input throws") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 3, 3);
  const EdgeTable edges = build_edges(mesh);
  const SinExp u;
  const FeFunction p1 = interpolate(mesh, edges, u, 1);
  const FeFunction p2 = interpolate(mesh, edges, u, 2);
  CHECK(p2.edge_values.size() == edges.edges.size());
  CHECK_NOTHROW(fe_error(mesh, edges, p2, u, Norm::Lp, 2));
  CHECK_THROWS_AS(fe_error(mesh, edges, p1, Bad{}, Norm::Lp, 2), std::invalid_argument);
  CHECK_THROWS_AS(interpolate(mesh, edges, Bad{}, 1), std::invalid_argument);
  CHECK_THROWS_AS(interpolate(mesh, edges, u, 0), std::invalid_argument);
  CHECK_THROWS_AS(interpolate(mesh, edges, u, 4), std::invalid_argument);
  FeFunction short_p1 = p1;
  short_p1.vertex_values.pop_back();
  CHECK_THROWS_AS(fe_error(mesh, edges, short_p1, u, Norm::Lp, 2), std::invalid_argument);
  FeFunction short_p2 = p2;
  short_p2.edge_values.pop_back();
  CHECK_THROWS_AS(fe_error(mesh, edges, short_p2, u, Norm::W1p, 2), std::invalid_argument);
  FeFunction nan_p1 = p1;
  nan_p1.vertex_values[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(fe_error(mesh, edges, nan_p1, u, Norm::Lp, 2), std::invalid_argument);
  FeFunction deg3 = p1;
  deg3.degree = 3;
  CHECK_THROWS_AS(fe_error(mesh, edges, deg3, u, Norm::Lp, 2), std::invalid_argument);
  CHECK_THROWS_AS(fe_error(mesh, edges, p1, u, Norm::Lp, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(fe_error(mesh, edges, p1, u, Norm::Lp, std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(fe_error(mesh, edges, p1, u, Norm::Lp, 2, {0}), std::invalid_argument);
  CHECK_THROWS_AS(fe_error(mesh, edges, p1, u, Norm::Lp, 2, {4, 9}), std::invalid_argument);
  const EdgeTable other = build_edges(structured_rectangle(0, 1, 0, 1, 2, 2));
  CHECK_THROWS_AS(fe_error(mesh, other, p2, u, Norm::Lp, 2), std::invalid_argument);
}

TEST_CASE("composite rule across a sharp layer: s = 4 is converged, adaptive matches") {
  const SmoothFunction& f = *thesis_reference_function();
  const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, 8, 8);  // h = 0.25 > layer width
  const InterpolationErrors ref = interpolation_errors(mesh, f, {32});
  const InterpolationErrors s1 = interpolation_errors(mesh, f, {1});
  const InterpolationErrors s4 = interpolation_errors(mesh, f, {4});
  const double r1 = std::fabs(s1.H1_P1 / ref.H1_P1 - 1), r4 = std::fabs(s4.H1_P1 / ref.H1_P1 - 1);
  CHECK(r1 > 1e-2);  // one Dunavant rule per triangle is visibly wrong here
  CHECK(r4 < 2e-3);
  CHECK(r4 < r1 / 10);
  QuadratureOptions adaptive;
  adaptive.adaptive_tolerance = 1e-6;
  const InterpolationErrors a = interpolation_errors(mesh, f, adaptive);
  CHECK(a.L2_P1 == doctest::Approx(ref.L2_P1).epsilon(1e-6));
  CHECK(a.H1_P1 == doctest::Approx(ref.H1_P1).epsilon(1e-6));
  CHECK(a.L2_P2 == doctest::Approx(ref.L2_P2).epsilon(1e-6));
  CHECK(a.H1_P2 == doctest::Approx(ref.H1_P2).epsilon(1e-6));
  CHECK(last_error_evaluation_count() > 60 * mesh.num_triangles());  // it did refine

  // where u is resolved the adaptive rule stops at s = 2: 12 + 48 points per triangle
  const SinExp u;
  const TriangleMesh fine = structured_rectangle(-1, 1, -1, 1, 16, 16);
  adaptive.adaptive_tolerance = 1e-2;
  const InterpolationErrors b = interpolation_errors(fine, u, adaptive);
  CHECK(last_error_evaluation_count() < 70 * fine.num_triangles());
  const InterpolationErrors c = interpolation_errors(fine, u);
  CHECK(last_error_evaluation_count() == 192 * fine.num_triangles());
  CHECK(b.L2_P1 == doctest::Approx(c.L2_P1).epsilon(1e-4));
  CHECK(b.H1_P2 == doctest::Approx(c.H1_P2).epsilon(1e-4));
  // still exact on polynomials
  const CubicPolynomial quadratic({0.3, -1.2, 2.5, 1.7, -0.8, 3.1, 0, 0, 0, 0});
  const EdgeTable edges = build_edges(fine);
  CHECK(interpolation_error(fine, edges, quadratic, 2, Norm::W1p, 3.0, adaptive).total < 1e-12);
  adaptive.adaptive_tolerance = -1;
  CHECK_THROWS_AS(interpolation_errors(fine, u, adaptive), std::invalid_argument);
}
