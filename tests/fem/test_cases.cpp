#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <random>

#include "anisometric/fem/cases.hpp"
#include "anisometric/fem/solve.hpp"
#include "anisometric/fem/structured_meshes.hpp"
#include "fem_test_util.hpp"

using namespace anisometric;

namespace {

// Central differences of order-(m-1) derivatives against the order-m ones.
void check_derivatives_by_differences(const SmoothFunction& u, double x, double y, double h, double tol) {
  const Taylor3 c = u.taylor(x, y, 3);
  const Taylor3 xp = u.taylor(x + h, y, 3), xm = u.taylor(x - h, y, 3), yp = u.taylor(x, y + h, 3), ym = u.taylor(x, y - h, 3);
  auto dx = [&](double a, double b) { return (a - b) / (2 * h); };
  auto close = [&](double fd, double exact, double scale) { CHECK(std::fabs(fd - exact) <= tol * std::max(1.0, scale)); };
  const double s1 = std::fabs(c.d1[0]) + std::fabs(c.d1[1]);
  const double s2 = std::fabs(c.d2[0]) + std::fabs(c.d2[1]) + std::fabs(c.d2[2]);
  const double s3 = std::fabs(c.d3[0]) + std::fabs(c.d3[1]) + std::fabs(c.d3[2]) + std::fabs(c.d3[3]);
  close(dx(xp.f, xm.f), c.d1[0], s1);
  close(dx(yp.f, ym.f), c.d1[1], s1);
  close(dx(xp.d1[0], xm.d1[0]), c.d2[0], s2);
  close(dx(yp.d1[0], ym.d1[0]), c.d2[1], s2);
  close(dx(xp.d1[1], xm.d1[1]), c.d2[1], s2);
  close(dx(yp.d1[1], ym.d1[1]), c.d2[2], s2);
  for (int i = 0; i < 3; ++i) {
    close(dx(xp.d2[i], xm.d2[i]), c.d3[i], s3);
    close(dx(yp.d2[i], ym.d2[i]), c.d3[i + 1], s3);
  }
}

bool inside(const fem::PdeCase& c, double x, double y) {
  if (c.name == "l_shape") return !(x >= 0 && y <= 0);
  return true;
}

}  // namespace

TEST_CASE("PDE cases: the exact solutions satisfy their PDE (closed-form source vs derivatives)") {
  std::mt19937_64 rng(3);
  for (const fem::PdeCase& c : fem::pde_cases()) {
    CAPTURE(c.name);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (Vec2 p : c.domain) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
    int tested = 0;
    while (tested < 200) {
      const double x = ux(rng), y = uy(rng);
      if (!inside(c, x, y)) continue;
      ++tested;
      const Taylor3 d = c.exact->taylor(x, y, 2);
      const auto& pde = c.problem.pde;
      double lu = -pde.eps * (d.d2[0] + d.d2[2]);
      double scale = pde.eps * (std::fabs(d.d2[0]) + std::fabs(d.d2[2]));
      if (pde.kind == fem::PdeKind::ConvectionDiffusion) {
        lu += pde.b.x * d.d1[0] + pde.b.y * d.d1[1];
        scale += std::fabs(pde.b.x * d.d1[0]) + std::fabs(pde.b.y * d.d1[1]);
      }
      const double f = c.problem.source ? c.problem.source->value(x, y) : 0.0;
      CHECK(std::fabs(lu - f) <= 1e-11 * std::max(1.0, scale));
    }
  }
}

TEST_CASE("PDE cases: hand-written derivatives agree with finite differences") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.05, 0.95);
  for (int i = 0; i < 30; ++i) {
    fem::PdeCase bl = fem::boundary_layer_case(0.05);
    check_derivatives_by_differences(*bl.exact, u01(rng), u01(rng), 1e-5, 1e-5);
    const double r = 0.2 + 0.7 * u01(rng), th = 4.7 * u01(rng);
    check_derivatives_by_differences(*fem::l_shape_solution(), r * std::cos(th), r * std::sin(th), 1e-5, 1e-5);
    check_derivatives_by_differences(*fem::interior_layer_solution(0.1), 2 * u01(rng) - 1, 2 * u01(rng) - 1, 1e-6, 1e-4);
  }
}

TEST_CASE("PDE cases: boundary values and singular behaviour") {
  const auto l = fem::l_shape_solution();
  for (double s : {0.1, 0.5, 1.0}) {
    CHECK(std::fabs(l->value(s, 0)) < 1e-15);        // theta = 0
    CHECK(std::fabs(l->value(0, -s)) < 1e-15);       // theta = 3 pi / 2
    CHECK(l->value(-s, 0) == doctest::Approx(std::pow(s, 2.0 / 3) * std::sin(2 * M_PI / 3)));
    // |grad u| = (2/3) r^(-1/3): unbounded at the corner
    const Taylor3 d = l->taylor(-s / std::sqrt(2.0), s / std::sqrt(2.0), 1);
    CHECK(std::hypot(d.d1[0], d.d1[1]) == doctest::Approx(2.0 / 3 * std::pow(s, -1.0 / 3)));
  }
  const Taylor3 origin = l->taylor(0, 0, 3);
  CHECK(origin.f == 0.0);
  CHECK(std::isfinite(origin.d3[0]));
  const auto b = fem::boundary_layer_case(1e-3);
  for (double s : {0.0, 0.3, 1.0}) {
    CHECK(std::fabs(b.exact->value(s, 0)) < 1e-14);
    CHECK(std::fabs(b.exact->value(s, 1)) < 1e-14);
    CHECK(std::fabs(b.exact->value(0, s)) < 1e-14);
    CHECK(std::fabs(b.exact->value(1, s)) < 1e-14);
  }
  CHECK_THROWS_AS(fem::pde_case("nope"), std::invalid_argument);
  CHECK(fem::pde_case("l_shape").domain.size() == 6);
}

TEST_CASE("L-shape corner singularity: H1 error decays like h^(2/3) on uniform meshes") {
  const fem::PdeCase c = fem::l_shape_case();
  double prev = 0;
  for (int n : {8, 16, 32}) {
    const TriangleMesh mesh = c.uniform_mesh(6 * n * n);
    CHECK(mesh.num_triangles() == static_cast<std::size_t>(6 * n * n));
    const EdgeTable edges = build_edges(mesh);
    const auto r = fem::solve(mesh, edges, c.problem, 1);
    const double e = fem_test::errors(mesh, edges, r.u, *c.exact).h1;
    if (prev > 0) CHECK(std::log2(prev / e) == doctest::Approx(2.0 / 3).epsilon(0.15));
    prev = e;
  }
}

TEST_CASE("layer cases converge on uniform meshes") {
  for (const char* name : {"interior_layer", "boundary_layer"}) {
    const fem::PdeCase c = fem::pde_case(name);
    CAPTURE(name);
    for (int degree = 1; degree <= 3; ++degree) {
      double prev = 0;
      for (int n : {32, 64}) {
        const TriangleMesh mesh = c.uniform_mesh(2 * n * n);
        const EdgeTable edges = build_edges(mesh);
        const auto r = fem::solve(mesh, edges, c.problem, degree);
        const double e = fem_test::errors(mesh, edges, r.u, *c.exact).l2;
        if (prev > 0) CHECK(prev / e > 2.0);
        prev = e;
      }
    }
  }
}

TEST_CASE("core fe_error agrees with the local error routine on FE solutions (layout of FeFunction)") {
  const fem::PdeCase c = fem::interior_layer_case();
  const TriangleMesh mesh = fem::perturb_interior(c.uniform_mesh(3200), 0.2, 11);
  const EdgeTable edges = build_edges(mesh);
  for (int degree = 1; degree <= 3; ++degree) {
    const auto r = fem::solve(mesh, edges, c.problem, degree);
    const fem_test::Errors local = fem_test::errors(mesh, edges, r.u, *c.exact, 14);
    QuadratureOptions q;
    q.subdivisions = 4;
    q.degree = 8;
    const double l2 = fe_error(mesh, edges, r.u, *c.exact, Norm::Lp, 2, q).total;
    const double h1 = fe_error(mesh, edges, r.u, *c.exact, Norm::W1p, 2, q).total;
    CHECK(l2 == doctest::Approx(local.l2).epsilon(1e-3));
    CHECK(h1 == doctest::Approx(local.h1).epsilon(1e-3));
  }
}
