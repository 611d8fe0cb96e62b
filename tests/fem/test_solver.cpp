#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <memory>

#include "anisometric/fem/cases.hpp"
#include "anisometric/fem/convection_diffusion.hpp"
#include "anisometric/fem/solve.hpp"
#include "anisometric/fem/structured_meshes.hpp"
#include "fem_test_util.hpp"

using namespace anisometric;

namespace {

std::shared_ptr<const SmoothFunction> linear() {
  return std::shared_ptr<const SmoothFunction>(make_analytic([](auto x, auto y) { return 0.7 - 1.3 * x + 2.1 * y; }));
}
std::shared_ptr<const SmoothFunction> quadratic() {
  return std::shared_ptr<const SmoothFunction>(
      make_analytic([](auto x, auto y) { return 0.3 + x - 0.5 * y + 1.7 * x * x - 2.2 * x * y + 0.9 * y * y; }));
}
std::shared_ptr<const SmoothFunction> cubic() {
  return std::shared_ptr<const SmoothFunction>(make_analytic([](auto x, auto y) {
    return 0.3 + x - 0.5 * y + 1.7 * x * x - 2.2 * x * y + 0.9 * y * y + 0.8 * x * x * x - 1.1 * x * x * y +
           0.6 * x * y * y - 0.4 * y * y * y;
  }));
}

fem::PdeCoefficients poisson(double eps = 1) {
  fem::PdeCoefficients c;
  c.kind = fem::PdeKind::Poisson;
  c.eps = eps;
  return c;
}
fem::PdeCoefficients convection(double eps, Vec2 b, fem::Stabilisation s = fem::Stabilisation::SUPG) {
  fem::PdeCoefficients c;
  c.kind = fem::PdeKind::ConvectionDiffusion;
  c.eps = eps;
  c.b = b;
  c.stabilisation = s;
  return c;
}

// Exactness: the solution is reproduced to 1e-10 at every node (and hence everywhere).
void check_exact(const TriangleMesh& mesh, const std::shared_ptr<const SmoothFunction>& u, const fem::PdeCoefficients& pde,
                 int degree, fem::EdgePredicate neumann, const char* expected_solver) {
  const EdgeTable edges = build_edges(mesh);
  const fem::PdeProblem p = fem::manufactured_problem(u, pde, neumann);
  const fem::SolveResult r = fem::solve(mesh, edges, p, degree);
  CHECK(r.stats.solver == expected_solver);
  const fem::DofMap dofs = fem::build_dof_map(mesh, edges, degree);
  CHECK(fem_test::max_nodal_error(dofs, r.u, *u) < 1e-10);
  CHECK(fe_error(mesh, edges, r.u, *u, Norm::Lp, 2).total < 1e-10);
  CHECK(fe_error(mesh, edges, r.u, *u, Norm::W1p, 2).total < 1e-10);
}

}  // namespace

TEST_CASE("P1 reproduces linear solutions, P2 quadratic ones, P3 cubic ones (Poisson and convection-diffusion, perturbed meshes)") {
  const TriangleMesh mesh = fem::perturb_interior(structured_rectangle(-1, 2, -0.5, 1, 9, 7), 0.2, 42);
  const auto left_and_top = [](Vec2 m) { return m.x < -0.999 || m.y > 0.999; };
  for (int degree = 1; degree <= 3; ++degree) {
    const auto u = degree == 1 ? linear() : degree == 2 ? quadratic() : cubic();
    CAPTURE(degree);
    SUBCASE("Poisson, Dirichlet") { check_exact(mesh, u, poisson(0.5), degree, {}, "cholmod"); }
    SUBCASE("Poisson, mixed Dirichlet/Neumann") { check_exact(mesh, u, poisson(), degree, left_and_top, "cholmod"); }
    SUBCASE("convection-diffusion SUPG, Dirichlet, convection dominated") {
      check_exact(mesh, u, convection(1e-3, {1.0, 0.4}), degree, {}, "umfpack");
    }
    SUBCASE("convection-diffusion SUPG, mixed, outflow Neumann") {
      check_exact(mesh, u, convection(1e-2, {1.0, 0.4}), degree, [](Vec2 m) { return m.x > 1.999; }, "umfpack");
    }
    SUBCASE("convection-diffusion Galerkin, mixed") {
      check_exact(mesh, u, convection(0.3, {-0.5, 1.0}, fem::Stabilisation::None), degree, left_and_top, "umfpack");
    }
  }
}

TEST_CASE("P2 exactness also on the L-shaped structured mesh, perturbed") {
  const TriangleMesh mesh = fem::perturb_interior(fem::structured_l_shape(4), 0.2, 7);
  check_exact(mesh, quadratic(), poisson(), 2, [](Vec2 m) { return m.y > 0.999; }, "cholmod");
  check_exact(mesh, quadratic(), convection(1e-2, {0.3, -1.0}), 2, {}, "umfpack");
}

TEST_CASE("convergence rates on uniform refinement: L2 ~ h^(k+1), H1 ~ h^k") {
  const auto u = std::shared_ptr<const SmoothFunction>(make_analytic([](auto x, auto y) {
    using std::exp;
    using std::sin;
    return sin(3 * x + 1) * exp(y) + 0.5 * sin(2 * y);
  }));
  struct Setup {
    fem::PdeCoefficients pde;
    fem::EdgePredicate neumann;
  };
  const Setup setups[] = {{poisson(), {}},
                          {poisson(), [](Vec2 m) { return m.x > 0.999; }},
                          {convection(0.1, {1.0, 0.5}), [](Vec2 m) { return m.y < 1e-3; }}};
  for (const Setup& s : setups)
    for (int degree = 1; degree <= 3; ++degree) {
      CAPTURE(degree);
      fem_test::Errors prev{};
      for (int n : {8, 16, 32}) {
        const TriangleMesh mesh = fem::perturb_interior(structured_rectangle(0, 1, 0, 1, n, n), 0.15, n);
        const EdgeTable edges = build_edges(mesh);
        const auto r = fem::solve(mesh, edges, fem::manufactured_problem(u, s.pde, s.neumann), degree);
        const fem_test::Errors e{fe_error(mesh, edges, r.u, *u, Norm::Lp, 2).total,
                                 fe_error(mesh, edges, r.u, *u, Norm::W1p, 2).total};
        if (n > 8) {
          const double rate_l2 = std::log2(prev.l2 / e.l2), rate_h1 = std::log2(prev.h1 / e.h1);
          CAPTURE(rate_l2);
          CAPTURE(rate_h1);
          CHECK(std::fabs(rate_l2 - (degree + 1)) < 0.2);
          CHECK(std::fabs(rate_h1 - degree) < 0.15);
        }
        prev = e;
      }
    }
}

TEST_CASE("SUPG parameter: streamline length and limits of tau") {
  TriangleMesh m;
  m.vertices = {{0, 0}, {2, 0}, {0, 0.1}};
  m.triangles = {{0, 1, 2}};
  const auto g = fem::triangle_geometry(m, 0);
  // the longest chord parallel to b: the base (length 2) along x, the height (0.1) along y
  CHECK(fem::streamline_length(g, {1, 0}) == doctest::Approx(2.0));
  CHECK(fem::streamline_length(g, {0, 3}) == doctest::Approx(0.1));
  CHECK(fem::streamline_length(g, {2, -0.1}) == doctest::Approx(std::hypot(2.0, 0.1)));  // along the hypotenuse
  CHECK(fem::upwind_function(1e-4) == doctest::Approx(1e-4 / 3).epsilon(1e-8));
  CHECK(fem::upwind_function(0.5) == doctest::Approx(1 / std::tanh(0.5) - 2));
  CHECK(fem::upwind_function(1e3) == doctest::Approx(1.0).epsilon(1e-3));
  // convection dominated: tau -> h / (2 |b|); diffusion dominated: tau -> h^2 / (12 eps)
  // (h = h_b / k)
  CHECK(fem::supg_tau(g, {2, 0}, 1e-9, 1) == doctest::Approx(2.0 / 4).epsilon(1e-6));
  CHECK(fem::supg_tau(g, {2, 0}, 1e3, 2) == doctest::Approx(1.0 / (12 * 1e3)).epsilon(1e-4));
  CHECK(fem::supg_tau(g, {0, 0}, 1.0, 1) == 0.0);
}

TEST_CASE("bad input gives clear exceptions") {
  const TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 2, 2);
  const EdgeTable edges = build_edges(mesh);
  const auto u = linear();
  CHECK_THROWS_AS(fem::solve(mesh, edges, fem::manufactured_problem(u, poisson()), 4), std::invalid_argument);
  CHECK_THROWS_AS(fem::solve(mesh, edges, fem::manufactured_problem(u, poisson(0.0)), 1), std::invalid_argument);
  CHECK_THROWS_AS(fem::solve(mesh, edges, fem::manufactured_problem(u, poisson(), [](Vec2) { return true; }), 1),
                  std::invalid_argument);
  fem::PdeProblem missing = fem::manufactured_problem(u, poisson());
  missing.bc.dirichlet = nullptr;
  CHECK_THROWS_AS(fem::solve(mesh, edges, missing, 1), std::invalid_argument);
}
