// `anisometric adapt --case <PDE case>` reports the true errors of the finite element solution
// of each pass (summary.json "solution_errors"), not only interpolation errors of the exact
// solution: the TestCase's solution_errors callback.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/adapt/app/summary_json.hpp"
#include "anisometric/adapt/loop/test_case.hpp"

using namespace anisometric;

TEST_CASE("solution_errors: the last solve's true errors, on its own mesh only, converging like h^k") {
  const TestCase* c = test_cases().find("interior_layer");
  REQUIRE(c != nullptr);
  REQUIRE(c->solution_errors);
  CHECK_FALSE(test_cases().find("reference")->solution_errors);  // analytic case: nothing to solve
  for (int degree = 1; degree <= 2; ++degree) {
    double h1[2] = {0, 0}, l2[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const int n = 64 << level;
      const TriangleMesh m = structured_rectangle(-1, 1, -1, 1, n, n);
      c->solve(m, degree);
      const auto e = c->solution_errors(m, {});
      REQUIRE(e.has_value());
      h1[level] = e->h1, l2[level] = e->l2;
      CHECK(std::isfinite(e->h1));
      // another mesh than the last solve's: no errors (they would belong to another u_h)
      CHECK_FALSE(c->solution_errors(structured_rectangle(-1, 1, -1, 1, n + 1, n), {}).has_value());
    }
    const double order_h1 = std::log2(h1[0] / h1[1]), order_l2 = std::log2(l2[0] / l2[1]);
    MESSAGE("P" << degree << ": H1 " << h1[0] << " -> " << h1[1] << " (order " << order_h1 << "), L2 " << l2[0] << " -> "
                << l2[1] << " (order " << order_l2 << ")");
    CHECK(order_h1 > degree - 0.35);
    CHECK(order_l2 > degree + 1 - 0.5);
  }
}

TEST_CASE("summary.json carries the solution errors of a PDE pass") {
  PassResult p;
  p.index = 1;
  p.has_solution_errors = true;
  p.solution_l2 = 0.125, p.solution_h1 = 2.5;
  const std::string j = summary_json(RunInfo{}, {p});
  CHECK(j.find("\"solution_errors\"") != std::string::npos);
  CHECK(j.find("2.5") != std::string::npos);
  PassResult q;
  CHECK(summary_json(RunInfo{}, {q}).find("solution_errors") == std::string::npos);
}

TEST_CASE("PDE case: optimising the final mesh with the recovered derivatives' models lowers S and the FE error") {
  // Without the exact function the optimiser's objective is each triangle's local
  // model (mean of its vertices' recovered Hessians) plus the sliverness penalty; measured at
  // 2000 triangles (median of 5) it lowers |u - u_h|_H1 by ~10% and S from 3.1 to 2.5.
  const TestCase* c = test_cases().find("interior_layer");
  REQUIRE(c != nullptr);
  auto remesher = make_gmsh_bamg_remesher();
  AdaptProblem problem{c->domain(), c->exact, c->solve, {}, {}};
  AdaptOptions o;
  o.metric.spec.norm = Norm::W1p;
  o.metric.spec.degree = 1;
  o.metric.spec.alpha = 10;
  o.metric.target_triangles = 1500;
  o.loop.iterations = 3;
  o.loop.compute_errors = false;
  o.optimiser.sliverness_weight = 0.01;
  double h1[2], S[2];
  for (int on = 0; on < 2; ++on) {
    o.optimiser.swap_edges = o.optimiser.relocate_vertices = o.loop.optimize_from_derivatives = on == 1;
    const AdaptResult r = run_adaptation(problem, o, *remesher);
    const PassResult& p = r.passes.back();
    const auto e = c->solution_errors(p.mesh, {});
    REQUIRE(e.has_value());
    h1[on] = e->h1, S[on] = p.quality.S;
    CHECK((p.edge_swaps + p.vertex_moves > 0) == (on == 1));
    MESSAGE(std::string(on ? "optimised" : "metric only") << ": " << p.triangles << " triangles, |u - u_h|_H1 " << e->h1 << ", S " << p.quality.S);
  }
  CHECK(S[1] < 0.9 * S[0]);
  CHECK(h1[1] < h1[0]);
}
