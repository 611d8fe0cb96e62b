// Error-driven swaps and moves: the triangle count is kept, the mesh stays valid, the own
// error never increases.
#include <doctest/doctest.h>

#include <cmath>

#include "anisometric/adapt/loop/edge_optimizer.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/jet.hpp"
#include "anisometric/derivative_field.hpp"
#include "anisometric/quality.hpp"

using namespace anisometric;

TEST_CASE("edge swaps align a structured mesh with an anisotropic quadratic") {
  // f = (x -+ y)^2: the P1 error is smallest with the diagonals along the valley. The
  // structured mesh has one diagonal direction, so for one of the two functions every
  // interior diagonal must be swapped, and the other must be left alone.
  std::size_t total_swaps = 0;
  for (double s : {1.0, -1.0}) {
    auto f = make_analytic([s](auto x, auto y) { return (x - s * y) * (x - s * y); });
    TriangleMesh m = structured_rectangle(0, 1, 0, 1, 6, 6);
    const double before = interpolation_error(m, build_edges(m), *f, 1, Norm::Lp, 2).total;
    const EdgeSwapReport r = optimize_edges(m, *f, EdgeSwapOptions{});
    const double after = interpolation_error(m, build_edges(m), *f, 1, Norm::Lp, 2).total;
    MESSAGE("s = " << s << ": L2 error " << before << " -> " << after << ", " << r.swaps << " swaps");
    CHECK(m.num_triangles() == 72);
    CHECK_NOTHROW(m.validate());
    for (std::size_t t = 0; t < m.num_triangles(); ++t) CHECK(m.signed_area(t) > 0);
    CHECK(after <= before * (1 + 1e-12));
    if (r.swaps > 0) {
      CHECK(r.swaps == 36);  // every diagonal of the 6 x 6 squares
      CHECK(after < 0.8 * before);
    }
    total_swaps += r.swaps;
  }
  CHECK(total_swaps > 0);
}

TEST_CASE("swaps and moves lower the H1 error of the reference function") {
  const auto f = reference_function();
  TriangleMesh m = structured_rectangle(-1, 1, -1, 1, 12, 12);
  const double before = interpolation_errors(m, *f).H1_P1;
  EdgeSwapOptions o;
  o.norm = Norm::W1p;
  const MeshOptimizationReport r = optimize_mesh(m, *f, o);
  const double after = interpolation_errors(m, *f).H1_P1;
  MESSAGE("H1-P1 " << before << " -> " << after << " (" << r.swaps << " swaps, " << r.moves << " moves)");
  CHECK(after < 0.95 * before);
  CHECK(m.num_triangles() == 288);
  CHECK_NOTHROW(m.validate());
  double area = 0;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) area += m.area(t);
  CHECK(area == doctest::Approx(4).epsilon(1e-12));
}

namespace {
double rms_sliverness(const TriangleMesh& m) {
  double s2 = 0;
  for (const auto& t : m.triangles) {
    const double s = sliverness(m.vertices[static_cast<std::size_t>(t[0])], m.vertices[static_cast<std::size_t>(t[1])],
                                m.vertices[static_cast<std::size_t>(t[2])]);
    s2 += s * s;
  }
  return std::sqrt(s2 / static_cast<double>(m.num_triangles()));
}
}  // namespace

TEST_CASE("the sliverness penalty keeps the optimised mesh free of slivers at a small cost in error") {
  // The error alone drives the optimiser to obtuse slivers (the H1 error of the exact
  // function tolerates them along level lines); error + w S(T)^2 keeps S bounded (thesis
  // Proposition propSTan: W^{1,p} needs bounded sliverness). A perturbed grid starts with S > 1.
  const auto f = reference_function();
  TriangleMesh start = structured_rectangle(-1, 1, -1, 1, 16, 16);
  for (std::size_t v = 0; v < start.num_vertices(); ++v) {
    Vec2& p = start.vertices[v];
    if (std::fabs(std::fabs(p.x) - 1) > 1e-12 && std::fabs(std::fabs(p.y) - 1) > 1e-12)
      p = {p.x + 0.03 * std::sin(7.0 * static_cast<double>(v)), p.y + 0.03 * std::cos(11.0 * static_cast<double>(v))};
  }
  EdgeSwapOptions o;
  o.norm = Norm::W1p;
  const double e0 = interpolation_errors(start, *f).H1_P1, s0 = rms_sliverness(start);
  double e[3], s[3];
  const double weights[3] = {0, 0.01, 1};
  for (int i = 0; i < 3; ++i) {
    TriangleMesh m = start;
    optimize_mesh(m, *f, o, {.sliverness_weight = weights[i]});
    CHECK_NOTHROW(m.validate());
    CHECK(m.num_triangles() == start.num_triangles());
    e[i] = interpolation_errors(m, *f).H1_P1, s[i] = rms_sliverness(m);
    MESSAGE("weight " << weights[i] << ": H1-P1 " << e0 << " -> " << e[i] << ", S " << s0 << " -> " << s[i]);
  }
  CHECK(e[0] < 0.95 * e0);   // the error alone: lower error ...
  CHECK(s[0] > s0);          // ... and more slivers
  CHECK(s[1] < 0.8 * s[0]);  // a small weight removes most of them
  CHECK(e[1] < e0);          // and still improves on the start
  CHECK(s[2] <= s[1]);       // a large weight: quality first
  CHECK(s[2] < s0);
}

TEST_CASE("without the exact function: the derivative-model objective equals the exact one on a quadratic") {
  // For a quadratic f the P1 interpolation error is that of its homogeneous quadratic part
  // (the interpolant reproduces the affine part), so the model built from the exact Hessian
  // must make the same swaps and moves as the exact function (with the sliverness penalty too).
  for (double s : {1.0, -1.0}) {
    auto f = make_analytic([s](auto x, auto y) { return (x - s * y) * (x - s * y) + 0.3 * x - y; });
    TriangleMesh a = structured_rectangle(0, 1, 0, 1, 6, 6), b = a;
    DerivativeField d;
    d.order = 2;
    for (std::size_t v = 0; v < b.num_vertices(); ++v) d.values.insert(d.values.end(), {2.0, -2.0 * s, 2.0});
    for (Norm norm : {Norm::Lp, Norm::W1p}) {
      EdgeSwapOptions o;
      o.norm = norm;
      TriangleMesh ea = a, mb = b;
      const MeshOptimizationOptions weighted{.sliverness_weight = 0.01};
      const MeshOptimizationReport ra = optimize_mesh(ea, *f, o, weighted), rb = optimize_mesh(mb, d, o, weighted);
      CHECK(ra.swaps == rb.swaps);
      CHECK(ra.moves == rb.moves);
      CHECK(ea.triangles == mb.triangles);
      for (std::size_t v = 0; v < ea.num_vertices(); ++v) {
        CHECK(ea.vertices[v].x == doctest::Approx(mb.vertices[v].x).epsilon(1e-12));
        CHECK(ea.vertices[v].y == doctest::Approx(mb.vertices[v].y).epsilon(1e-12));
      }
      const double e_exact = interpolation_error(ea, build_edges(ea), *f, 1, norm, 2).total;
      const double e_model = interpolation_error(mb, build_edges(mb), *f, 1, norm, 2).total;
      CHECK(e_model == doctest::Approx(e_exact).epsilon(1e-12));
    }
  }
}

TEST_CASE("the derivative-model optimiser refuses derivatives of the wrong order, size or value") {
  TriangleMesh m = structured_rectangle(0, 1, 0, 1, 3, 3);
  EdgeSwapOptions o;  // P1: needs second derivatives
  DerivativeField d;
  d.order = 3;
  d.values.assign(m.num_vertices() * 4, 1.0);
  CHECK_THROWS_AS(optimize_mesh(m, d, o), std::invalid_argument);
  d.order = 2;
  d.values.assign(m.num_vertices() * 3 - 3, 1.0);
  CHECK_THROWS_AS(optimize_mesh(m, d, o), std::invalid_argument);
  d.values.assign(m.num_vertices() * 3, 1.0);
  d.values[4] = NAN;
  CHECK_THROWS_AS(optimize_mesh(m, d, o), std::invalid_argument);
  d.values[4] = 1.0;
  CHECK_THROWS_AS(optimize_mesh(m, d, o, {.sliverness_weight = -1.0}), std::invalid_argument);
  CHECK_NOTHROW(optimize_mesh(m, d, o));
}
