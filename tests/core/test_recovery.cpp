// Derivative recovery: exactness on polynomials, convergence, anisotropic meshes, degenerate
// patches, and the common DerivativeField interface.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "anisometric/expression.hpp"
#include "anisometric/jet.hpp"
#include "anisometric/recovery.hpp"
#include "recovery_meshes.hpp"

using namespace anisometric;

namespace {

struct Nodal {
  std::vector<double> vertex, edge;
};

Nodal nodal_values(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f) {
  Nodal n;
  for (const Vec2& p : mesh.vertices) n.vertex.push_back(f.value(p.x, p.y));
  for (const auto& e : edges.edges) {
    const Vec2 a = mesh.vertices[e[0]], b = mesh.vertices[e[1]];
    n.edge.push_back(f.value(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)));
  }
  return n;
}

// A random polynomial of total degree `deg` with coefficients of size ~1 (centred at (cx, cy)).
struct RandomPolynomial {
  int deg;
  double cx, cy;
  std::vector<double> c;
  RandomPolynomial(int d, unsigned seed, double x0 = 0.3, double y0 = -0.2) : deg(d), cx(x0), cy(y0) {
    std::mt19937 rng(seed);
    for (int k = 0; k < (d + 1) * (d + 2) / 2; ++k) c.push_back(static_cast<double>(rng() % 2001) / 1000.0 - 1.0);
  }
  template <class T>
  T operator()(T x, T y) const {
    T r(0.0);
    int k = 0;
    for (int d = 0; d <= deg; ++d)
      for (int j = 0; j <= d; ++j) r = r + c[k++] * pow(x - cx, d - j) * pow(y - cy, j);
    return r;
  }
};

// |rec - exact| / max |exact| over the vertices selected by `which` (0 interior, 1 boundary,
// 2 all): the max over those vertices, or the root mean square if `rms`.
double relative_error(const DerivativeField& rec, const DerivativeField& ex, const EdgeTable& edges, int which = 2,
                      bool rms = false) {
  REQUIRE(rec.order == ex.order);
  REQUIRE(rec.size() == ex.size());
  double scale = 0, err = 0, sum = 0;
  std::size_t count = 0;
  for (double v : ex.values) scale = std::fmax(scale, std::fabs(v));
  for (std::size_t v = 0; v < ex.size(); ++v) {
    if (which != 2 && edges.vertex_on_boundary[v] != which) continue;
    double d = 0;
    for (int i = 0; i <= ex.order; ++i) d = std::fmax(d, std::fabs(rec.at(v)[i] - ex.at(v)[i]));
    err = std::fmax(err, d);
    sum += d * d;
    ++count;
  }
  return (rms ? std::sqrt(sum / static_cast<double>(count)) : err) / scale;
}

bool all_finite(const DerivativeField& d) {
  for (double v : d.values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

TEST_CASE("recovery: sample_derivatives is the exact m-th derivative at each vertex") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 3, 3);
  auto f = [](auto x, auto y) { return x * x * x * y + 2.0 * y * y; };
  const AnalyticFunction<decltype(f)> fun(f);
  const DerivativeField h = sample_derivatives(mesh, fun, 2), t = sample_derivatives(mesh, fun, 3);
  CHECK(h.order == 2);
  CHECK(t.order == 3);
  REQUIRE(h.size() == mesh.num_vertices());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const double x = mesh.vertices[v].x, y = mesh.vertices[v].y;
    CHECK(h.at(v)[0] == doctest::Approx(6 * x * y));
    CHECK(h.at(v)[1] == doctest::Approx(3 * x * x));
    CHECK(h.at(v)[2] == doctest::Approx(4));
    CHECK(t.at(v)[0] == doctest::Approx(6 * y));
    CHECK(t.at(v)[1] == doctest::Approx(6 * x));
    CHECK(t.at(v)[2] == doctest::Approx(0).scale(1));
    CHECK(t.at(v)[3] == doctest::Approx(0).scale(1));
  }
  // the same field from a parsed expression: the metric code cannot tell the difference
  const DerivativeField hp = sample_derivatives(mesh, *parse_expression("x^3*y + 2*y^2"), 2);
  for (std::size_t i = 0; i < h.values.size(); ++i) CHECK(hp.values[i] == doctest::Approx(h.values[i]));
  CHECK_THROWS_AS(sample_derivatives(mesh, *parse_expression("log(x - 0.5)"), 2), std::domain_error);
  CHECK_THROWS_AS(sample_derivatives(mesh, fun, 4), std::invalid_argument);
}

TEST_CASE("recovery: polynomials are recovered exactly, interior and boundary") {
  // perturbed unstructured mesh, and a very coarse one (large patches, corners)
  for (int n : {12, 5}) {
    const TriangleMesh mesh = testing::perturbed_rectangle(-1, 2, -0.5, 1, n, n, 0.28, 17u + n);
    const EdgeTable edges = build_edges(mesh);
    for (int extra : {0, 1}) {
      RecoveryOptions opt;
      opt.extra_degree = extra;
      CAPTURE(n);
      CAPTURE(extra);
      // Hessian: exact for degree <= 2 (+ extra); third derivatives: degree <= 3 (+ extra)
      for (int order : {2, 3}) {
        const RandomPolynomial poly(order + extra, 5u * order + extra);
        const AnalyticFunction<RandomPolynomial> fun(poly);
        const Nodal data = nodal_values(mesh, edges, fun);
        const DerivativeField exact = sample_derivatives(mesh, fun, order);
        CAPTURE(order);
        RecoveryReport rep;
        const DerivativeField p1 = recover_derivatives_p1(mesh, data.vertex, order, opt, &rep);
        CHECK(rep.degenerate == 0);
        CHECK(rep.reduced_degree == 0);
        CHECK(relative_error(p1, exact, edges, 0) < 1e-9);
        CHECK(relative_error(p1, exact, edges, 1) < 1e-9);
        const DerivativeField p2 = recover_derivatives_p2(mesh, edges, data.vertex, data.edge, order, opt, &rep);
        CHECK(rep.degenerate == 0);
        CHECK(relative_error(p2, exact, edges, 0) < 1e-9);
        CHECK(relative_error(p2, exact, edges, 1) < 1e-9);
      }
    }
  }
}

TEST_CASE("recovery: derivatives of a smooth field converge under refinement") {
  auto f = [](auto x, auto y) { return exp(0.7 * x - 0.4 * y) * sin(1.3 * x + 2.0 * y + 0.5) + cos(1.5 * x * y); };
  const AnalyticFunction<decltype(f)> fun(f);
  // (P1 or P2, order); observed order of the rms error over h -> h/4 must be close to 2
  // (fits one degree above the derivative order). Measured orders: bench_recovery.
  struct Case {
    bool p2;
    int order;
  };
  for (const Case c : {Case{false, 2}, Case{true, 2}, Case{true, 3}, Case{false, 3}}) {
    CAPTURE(c.p2);
    CAPTURE(c.order);
    double rms[2][2], worst[2];
    for (int level = 0; level < 2; ++level) {
      const int n = level ? 64 : 16;
      const TriangleMesh mesh = testing::perturbed_rectangle(-1, 1, -1, 1, n, n, 0.25, 99u + n);
      const EdgeTable edges = build_edges(mesh);
      const Nodal data = nodal_values(mesh, edges, fun);
      const DerivativeField rec = c.p2 ? recover_derivatives_p2(mesh, edges, data.vertex, data.edge, c.order)
                                       : recover_derivatives_p1(mesh, data.vertex, c.order);
      const DerivativeField exact = sample_derivatives(mesh, fun, c.order);
      rms[level][0] = relative_error(rec, exact, edges, 0, true);
      rms[level][1] = relative_error(rec, exact, edges, 1, true);
      worst[level] = relative_error(rec, exact, edges, 2);
    }
    const double rate_interior = std::log2(rms[0][0] / rms[1][0]) / 2, rate_boundary = std::log2(rms[0][1] / rms[1][1]) / 2;
    CAPTURE(rms[1][0]);
    CAPTURE(rms[1][1]);
    CHECK(rate_interior > 1.8);
    CHECK(rate_boundary > 1.7);
    CHECK(worst[1] < 0.02);
    CHECK(worst[1] < worst[0] / 6);  // the maximum error converges too (at least like h^1.3)
  }
}

TEST_CASE("recovery: long thin triangles (aspect ratio 100) lose no accuracy") {
  // The fit is whitened by the patch's second moment, hence affine-invariant: recovering
  // g o S^-1 on S(mesh), S = diag(1, 1/100), gives exactly the transformed derivatives of
  // the recovery of g on the isotropic mesh.
  auto g = [](auto x, auto y) { return exp(0.5 * x) * sin(2.0 * y + 0.3) + x * x * y * y * y; };
  auto g_thin = [](auto x, auto y) { return exp(0.5 * x) * sin(200.0 * y + 0.3) + x * x * (100.0 * y) * (100.0 * y) * (100.0 * y); };
  const AnalyticFunction<decltype(g)> iso(g);
  const AnalyticFunction<decltype(g_thin)> thin(g_thin);
  const TriangleMesh mesh = testing::perturbed_rectangle(0, 1, 0, 1, 24, 24, 0.25, 5u);
  TriangleMesh thin_mesh = mesh;
  for (Vec2& p : thin_mesh.vertices) p.y /= 100;  // triangles 1/24 x 1/2400
  const EdgeTable edges = build_edges(mesh), thin_edges = build_edges(thin_mesh);
  const Nodal a = nodal_values(mesh, edges, iso), b = nodal_values(thin_mesh, thin_edges, thin);
  for (int order : {2, 3}) {
    CAPTURE(order);
    const DerivativeField ra = order == 2 ? recover_derivatives_p1(mesh, a.vertex, 2)
                                          : recover_derivatives_p2(mesh, edges, a.vertex, a.edge, 3);
    const DerivativeField rb = order == 2 ? recover_derivatives_p1(thin_mesh, b.vertex, 2)
                                          : recover_derivatives_p2(thin_mesh, thin_edges, b.vertex, b.edge, 3);
    const DerivativeField eb = sample_derivatives(thin_mesh, thin, order);
    double worst = 0;
    for (std::size_t v = 0; v < ra.size(); ++v)
      for (int i = 0; i <= order; ++i) {
        const double s = std::pow(100.0, i);  // d/dy carries a factor 100
        worst = std::fmax(worst, std::fabs(rb.at(v)[i] / s - ra.at(v)[i]) / (1 + std::fabs(ra.at(v)[i])));
      }
    CHECK(worst < 1e-8);
    // and the thin recovery is accurate in the natural (per-direction) scaling
    DerivativeField scaled_rb = rb, scaled_eb = eb;
    for (std::size_t v = 0; v < rb.size(); ++v)
      for (int i = 0; i <= order; ++i) {
        scaled_rb.at(v)[i] /= std::pow(100.0, i);
        scaled_eb.at(v)[i] /= std::pow(100.0, i);
      }
    CHECK(relative_error(scaled_rb, scaled_eb, thin_edges) < 0.05);
  }
  // exactness survives the anisotropy (a cubic in the stretched variables (x, 100 y))
  const RandomPolynomial poly(3, 3u, 0.5, 0.5);
  auto pg = [&poly](auto x, auto y) { return poly(x, 100.0 * y); };
  const AnalyticFunction<decltype(pg)> pf(pg);
  const Nodal c = nodal_values(thin_mesh, thin_edges, pf);
  for (int order : {2, 3}) {
    CAPTURE(order);
    DerivativeField r = order == 2 ? recover_derivatives_p1(thin_mesh, c.vertex, 2)
                                   : recover_derivatives_p2(thin_mesh, thin_edges, c.vertex, c.edge, 3);
    DerivativeField e = sample_derivatives(thin_mesh, pf, order);
    for (std::size_t v = 0; v < r.size(); ++v)
      for (int i = 0; i <= order; ++i) {
        r.at(v)[i] /= std::pow(100.0, i);
        e.at(v)[i] /= std::pow(100.0, i);
      }
    CHECK(relative_error(r, e, thin_edges) < 1e-9);
  }
}

TEST_CASE("recovery: degenerate patches give finite derivatives, bad input a clear error") {
  // one triangle: 3 nodes cannot determine a Hessian
  TriangleMesh one;
  one.vertices = {{0, 0}, {1, 0}, {0, 1}};
  one.triangles = {{0, 1, 2}};
  const std::vector<double> v3 = {1, 2, 3};
  RecoveryReport rep;
  const DerivativeField h = recover_derivatives_p1(one, v3, 2, {}, &rep);
  CHECK(all_finite(h));
  CHECK(rep.degenerate == 3);
  const EdgeTable e1 = build_edges(one);
  const std::vector<double> e3 = {4, 5, 6};
  CHECK(all_finite(recover_derivatives_p2(one, e1, v3, e3, 3, {}, &rep)));
  CHECK(rep.degenerate == 3);
  // a strip one cell high: every patch lies on two lines, d^2/dy^2 is undetermined for P1
  const TriangleMesh strip = structured_rectangle(0, 10, 0, 1, 10, 1);
  std::vector<double> sv;
  for (const Vec2& p : strip.vertices) sv.push_back(p.x * p.x + p.y * p.y);
  const DerivativeField hs = recover_derivatives_p1(strip, sv, 2, {}, &rep);
  CHECK(all_finite(hs));
  CHECK(rep.degenerate + rep.reduced_degree > 0);
  const DerivativeField ts = recover_derivatives_p1(strip, sv, 3, {}, &rep);
  CHECK(all_finite(ts));
  // nearly collinear patch: a sliver fan
  TriangleMesh sliver;
  sliver.vertices = {{0, 0}, {1, 1e-13}, {2, 0}, {1, -1e-13}};
  sliver.triangles = {{0, 3, 1}, {1, 3, 2}};
  sliver.orient();
  const std::vector<double> v4 = {0, 1, 4, 1};
  CHECK(all_finite(recover_derivatives_p1(sliver, v4, 2)));
  CHECK(all_finite(recover_derivatives_p1(sliver, v4, 3)));
  // bad input
  const std::vector<double> nan3 = {1, std::nan(""), 3};
  CHECK_THROWS_AS(recover_derivatives_p1(one, nan3, 2), std::invalid_argument);
  CHECK_THROWS_AS(recover_derivatives_p1(one, std::vector<double>{1, 2}, 2), std::invalid_argument);
  CHECK_THROWS_AS(recover_derivatives_p1(one, v3, 1), std::invalid_argument);
  CHECK_THROWS_AS(recover_derivatives_p2(one, e1, v3, std::vector<double>{1}, 2), std::invalid_argument);
}

TEST_CASE("recovery: smoothing sweeps keep constant Hessians and damp noise") {
  const TriangleMesh mesh = testing::perturbed_rectangle(0, 1, 0, 1, 20, 20, 0.25, 8u);
  const EdgeTable edges = build_edges(mesh);
  auto q = [](auto x, auto y) { return 1.5 * x * x - 0.5 * x * y + 2.0 * y * y + x; };
  const AnalyticFunction<decltype(q)> fun(q);
  const Nodal data = nodal_values(mesh, edges, fun);
  const RecoveryOptions rough = RecoveryOptions::rough_data();
  CHECK(relative_error(recover_derivatives_p1(mesh, data.vertex, 2, rough), sample_derivatives(mesh, fun, 2), edges) < 1e-9);
  // noisy values: the smoothed recovery is closer to the truth (rms)
  std::mt19937 rng(3);
  std::vector<double> noisy = data.vertex;
  for (double& v : noisy) v += 1e-4 * (static_cast<double>(rng() % 2001) / 1000.0 - 1.0);
  const DerivativeField exact = sample_derivatives(mesh, fun, 2);
  const double plain = relative_error(recover_derivatives_p1(mesh, noisy, 2), exact, edges, 2, true);
  const double smoothed = relative_error(recover_derivatives_p1(mesh, noisy, 2, rough), exact, edges, 2, true);
  CHECK(smoothed < 0.6 * plain);
  RecoveryOptions bad;
  bad.smoothing_sweeps = -1;
  CHECK_THROWS_AS(recover_derivatives_p1(mesh, data.vertex, 2, bad), std::invalid_argument);
}

TEST_CASE("recovery: extremely flat cells keep finite values and the resolved derivative") {
  // cells 1/30 x 3e-9 (aspect ratio 1e7) under an isotropic function: the y-derivatives are
  // not resolvable from such data (model error aliases into them) but stay finite; f_xx,
  // resolved along the cells, stays accurate.
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1e-8, 30, 3);
  std::vector<double> v;
  for (const Vec2& p : mesh.vertices) v.push_back(p.x * p.x + std::sin(p.x));
  const DerivativeField h = recover_derivatives_p1(mesh, v, 2);
  REQUIRE(all_finite(h));
  double worst_xx = 0;
  for (std::size_t k = 0; k < mesh.num_vertices(); ++k)
    worst_xx = std::fmax(worst_xx, std::fabs(h.at(k)[0] - (2 - std::sin(mesh.vertices[k].x))));
  CHECK(worst_xx < 1e-2);
  CHECK(all_finite(recover_derivatives_p1(mesh, v, 3)));
}
