// Metric algebra (intersection, d_x, d_+) and the graded / quasi-acute regularisation.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "anisometric/metric_algebra.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/regularisation.hpp"
#include "random_metrics.hpp"

using namespace anisometric;

namespace {

std::mt19937 rng(2024);
double uniform(double lo, double hi) { return test::uniform(rng, lo, hi); }
Sym2 random_metric(double lmin, double lmax) { return test::random_metric(rng, lmin, lmax); }
using test::max_rel_diff;

bool loewner_geq(const Sym2& p, const Sym2& q, double tol = 1e-9) {
  return eigen(p - q).l2 >= -tol * std::fmax(eigen(p).l1, eigen(q).l1);
}

struct Fixture : test::RandomMetricField {
  Fixture() : RandomMetricField(rng, 12, 0.02, 1e6) {}
};

}  // namespace

TEST_CASE("intersection dominates both metrics and is exact on commuting ones") {
  for (int i = 0; i < 200; ++i) {
    const Sym2 m = random_metric(1e-3, 1e3), n = random_metric(1e-3, 1e3);
    const Sym2 k = intersect(m, n);
    CHECK(loewner_geq(k, m));
    CHECK(loewner_geq(k, n));
    const Sym2 k2 = intersect(n, m);
    CHECK(max_rel_diff({k}, {k2}) < 1e-9);
    CHECK(max_rel_diff({intersect(m, m)}, {m}) < 1e-12);
    CHECK(max_rel_diff({intersect(m, 3.0 * m)}, {3.0 * m}) < 1e-12);
  }
  const Sym2 k = intersect(Sym2{4, 0, 1}, Sym2{1, 0, 9});
  CHECK(k.a == doctest::Approx(4));
  CHECK(k.b == doctest::Approx(0).epsilon(1e-12));
  CHECK(k.c == doctest::Approx(9));
}

TEST_CASE("distances d_x and d_+ on isotropic metrics (eq. eqDIso) and their invariance") {
  for (int i = 0; i < 50; ++i) {
    const double s = uniform(0.01, 10), t = uniform(0.01, 10);
    const Sym2 m = Sym2::identity(1 / (s * s)), n = Sym2::identity(1 / (t * t));
    CHECK(log_distance(m, n) == doctest::Approx(std::fabs(std::log(s) - std::log(t))));
    CHECK(size_distance(m, n) == doctest::Approx(std::fabs(s - t)));
    // d_x is invariant under congruence by any invertible map, d_+ under rotations
    const Sym2 p = random_metric(1e-2, 1e2), q = random_metric(1e-2, 1e2);
    const Mat2 phi{uniform(-2, 2), uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)};
    if (std::fabs(phi.det()) < 0.1) continue;
    CHECK(log_distance(congruence(p, phi), congruence(q, phi)) == doctest::Approx(log_distance(p, q)).epsilon(1e-8));
    const Mat2 u = Mat2::rotation(uniform(0, 6));
    CHECK(size_distance(congruence(p, u), congruence(q, u)) == doctest::Approx(size_distance(p, q)).epsilon(1e-8));
  }
}

TEST_CASE("grading: bound on every edge, never coarser, idempotent, rotation equivariant") {
  for (double g : {0.5, 2.0}) {
    Fixture f;
    const EdgeTable edges = build_edges(f.mesh);
    std::vector<Sym2> h = f.metric;
    CHECK(grading_violation(f.mesh, edges, h, g) > 1.5);  // the random field violates it
    const RegularisationReport r = grade_metric(f.mesh, edges, h, g);
    CHECK(r.converged);
    CHECK(grading_violation(f.mesh, edges, h, g) <= 1 + 1e-6);
    for (std::size_t v = 0; v < h.size(); ++v) {
      CHECK(loewner_geq(h[v], f.metric[v]));
      CHECK(h[v].finite());
    }
    std::vector<Sym2> twice = h;
    const RegularisationReport r2 = grade_metric(f.mesh, edges, twice, g);
    CHECK(r2.updates == 0);
    CHECK(max_rel_diff(twice, h) == 0);
    // rotate the whole configuration
    const Mat2 u = Mat2::rotation(0.7);
    TriangleMesh rotated = f.mesh;
    for (Vec2& z : rotated.vertices) z = u.apply(z);
    std::vector<Sym2> hr(f.metric.size());
    for (std::size_t v = 0; v < hr.size(); ++v) hr[v] = congruence(f.metric[v], u.inverse());
    grade_metric(rotated, edges, hr, g);
    std::vector<Sym2> back(hr.size());
    for (std::size_t v = 0; v < hr.size(); ++v) back[v] = congruence(hr[v], u);
    CHECK(max_rel_diff(back, h) < 1e-8);
  }
}

TEST_CASE("quasi-acute size bound: Lipschitz H^(-1/2) on every edge, never coarser, idempotent") {
  Fixture f;
  const EdgeTable edges = build_edges(f.mesh);
  for (double L : {0.3, 1.0}) {
    std::vector<Sym2> h = f.metric;
    // make it coarse somewhere so the bound bites
    h[50] = Sym2::identity(1e-2);
    const std::vector<Sym2> input = h;
    CHECK(size_variation_violation(f.mesh, edges, h, L) > 1.5);
    CHECK(bound_size_variation(f.mesh, edges, h, L).converged);
    CHECK(size_variation_violation(f.mesh, edges, h, L) <= 1 + 1e-6);
    for (std::size_t v = 0; v < h.size(); ++v) CHECK(loewner_geq(h[v], input[v]));
    std::vector<Sym2> twice = h;
    CHECK(bound_size_variation(f.mesh, edges, twice, L).updates == 0);
  }
}

TEST_CASE("degenerate metrics stay finite SPD; bad input throws") {
  Fixture f;
  const EdgeTable edges = build_edges(f.mesh);
  std::vector<Sym2> h = f.metric;
  h[3] = from_eigen(1e9, 1e-3, 0.6, 0.8);  // condition number 1e12
  h[70] = Sym2::identity(1e-30);
  grade_metric(f.mesh, edges, h, 1.0);
  bound_size_variation(f.mesh, edges, h, 1.0);
  for (const Sym2& m : h) {
    CHECK(m.finite());
    CHECK(m.det() > 0);
  }
  h[5] = Sym2{1, 2, 1};  // indefinite
  CHECK_THROWS_AS(grade_metric(f.mesh, edges, h, 1.0), std::invalid_argument);
  h[5] = Sym2::identity();
  CHECK_THROWS_AS(grade_metric(f.mesh, edges, h, 0.0), std::invalid_argument);
}

TEST_CASE("regularise then rescale: the requested count is still met") {
  Fixture f;
  RegularisationOptions opt;
  opt.grading = 1.0;
  opt.lipschitz = 0.5;
  const RescaleTarget to{3000, 1e-5, 1};
  std::vector<Sym2> h = f.metric;
  regularise_metric(f.mesh, h, opt, to);
  CHECK(predicted_triangle_count(f.mesh, h) == doctest::Approx(3000).epsilon(1e-6));
}
