// The regularisation's scale solve: the homogeneity R_L(c H) = c R_(L sqrt c)(H)
// it rests on, the eigen-free dominance test of the propagation, and regularise_metric's
// result (count, bounds, idempotence, rotation equivariance, few evaluations).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "anisometric/metric_algebra.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/regularisation.hpp"
#include "random_metrics.hpp"

using namespace anisometric;

namespace {

std::mt19937 rng(7);
Sym2 random_metric(double lmin, double lmax) { return test::random_metric(rng, lmin, lmax); }
using test::max_rel_diff;

struct Fixture : test::RandomMetricField {
  Fixture() : RandomMetricField(rng, 16, 0.015, 1e5) {}
};

}  // namespace

TEST_CASE("eigen_fast and dominates agree with eigen and the Loewner order") {
  for (int i = 0; i < 2000; ++i) {
    const Sym2 m = random_metric(1e-4, 1e8), n = random_metric(1e-4, 1e8);
    const Eigen2 a = eigen(m), b = eigen_fast(m);
    CHECK(b.l1 == doctest::Approx(a.l1).epsilon(1e-12));
    CHECK(b.l2 == doctest::Approx(a.l2).epsilon(1e-6));  // eigen's l2 cancels at condition 1e12
    CHECK(max_rel_diff({from_eigen(b.l1, b.l2, b.cs, b.sn)}, {m}) < 1e-12);
    const double lmin = eigen(m - n).l2, scale = std::fmax(a.l1, eigen(n).l1);
    if (lmin > 1e-6 * scale) CHECK(dominates(m, n));
    if (lmin < -1e-6 * scale) CHECK_FALSE(dominates(m, n));
    // the fast path may miss (and fall back to intersect) near singular differences, at
    // condition numbers >~ 1e7; it must not at the metrics' usual ones
    const Sym2 w = random_metric(1, 1e6);
    CHECK(dominates(w, w));
    CHECK(dominates(2.0 * w, w));
    CHECK_FALSE(dominates(w, (1 + 1e-6) * w));
    // dominated: the intersection is the dominant metric
    if (dominates(m, n)) CHECK(max_rel_diff({intersect(m, n)}, {m}) < 1e-8);
  }
}

TEST_CASE("the bounds are homogeneous: R_L(c H) = c R_(L sqrt c)(H), R_g(c H) = c R_(g sqrt c)(H)") {
  Fixture f;
  const EdgeTable edges = build_edges(f.mesh);
  for (double c : {0.3, 4.0, 17.0}) {
    std::vector<Sym2> scaled(f.metric.size());
    for (std::size_t v = 0; v < scaled.size(); ++v) scaled[v] = c * f.metric[v];
    std::vector<Sym2> a = scaled, b = f.metric;
    bound_size_variation(f.mesh, edges, a, 0.5);
    bound_size_variation(f.mesh, edges, b, 0.5 * std::sqrt(c));
    for (Sym2& m : b) m = c * m;
    CHECK(max_rel_diff(a, b) < 1e-9);
    a = scaled, b = f.metric;
    grade_metric(f.mesh, edges, a, 1.0);
    grade_metric(f.mesh, edges, b, std::sqrt(c));
    for (Sym2& m : b) m = c * m;
    CHECK(max_rel_diff(a, b) < 1e-9);
  }
}

TEST_CASE("regularise_metric: count met, bounds met up to the last factor, idempotent, equivariant, few evaluations") {
  for (auto [grading, lipschitz] : {std::pair{0.0, 0.5}, std::pair{1.0, 0.0}, std::pair{1.0, 0.3}}) {
    CAPTURE(grading);
    CAPTURE(lipschitz);
    Fixture f;
    const EdgeTable edges = build_edges(f.mesh);
    RegularisationOptions opt;
    opt.grading = grading;
    opt.lipschitz = lipschitz;
    const RescaleTarget to{4000, 1e-5, 1};
    std::vector<Sym2> h = f.metric;
    const RegularisationReport r = regularise_metric(f.mesh, h, opt, to);
    CHECK(r.converged);
    CHECK(r.evaluations >= 2);  // the random field violates the bounds
    CHECK(r.evaluations <= 6);
    CHECK(predicted_triangle_count(f.mesh, h) == doctest::Approx(4000).epsilon(1e-6));
    for (const Sym2& m : h) CHECK((m.finite() && m.det() > 0));
    // the last rescaling is within 1e-3 of the count: sizes within ~5e-4
    if (lipschitz > 0) CHECK(size_variation_violation(f.mesh, edges, h, lipschitz) <= 1.01);
    if (grading > 0 && lipschitz == 0) CHECK(grading_violation(f.mesh, edges, h, grading) <= 1.01);
    // regularising the result again hardly changes it
    std::vector<Sym2> twice = h;
    const RegularisationReport r2 = regularise_metric(f.mesh, twice, opt, to);
    CHECK(r2.evaluations <= 2);
    CHECK(max_rel_diff(twice, h) < 2e-2);
    // rotate the whole configuration
    const Mat2 u = Mat2::rotation(1.1);
    TriangleMesh rotated = f.mesh;
    for (Vec2& z : rotated.vertices) z = u.apply(z);
    std::vector<Sym2> hr(f.metric.size());
    for (std::size_t v = 0; v < hr.size(); ++v) hr[v] = congruence(f.metric[v], u.inverse());
    regularise_metric(rotated, hr, opt, to);
    std::vector<Sym2> back(hr.size());
    for (std::size_t v = 0; v < hr.size(); ++v) back[v] = congruence(hr[v], u);
    CHECK(max_rel_diff(back, h) < 1e-6);
  }
}

TEST_CASE("regularise_metric without a target is the two propagations; unreachable targets stay finite") {
  Fixture f;
  const EdgeTable edges = build_edges(f.mesh);
  RegularisationOptions opt;
  opt.lipschitz = 0.5;
  std::vector<Sym2> h = f.metric;
  const RegularisationReport r = regularise_metric(f.mesh, h, opt);
  CHECK(r.evaluations == 1);
  CHECK(size_variation_violation(f.mesh, edges, h, 0.5) <= 1 + 1e-6);
  for (std::size_t v = 0; v < h.size(); ++v) CHECK(dominates(h[v], f.metric[v]));
  // a target beyond the clamps: saturates, finite SPD
  RescaleTarget to{1e12, 1e-2, 1};
  h = f.metric;
  regularise_metric(f.mesh, h, opt, to);
  for (const Sym2& m : h) CHECK((m.finite() && m.det() > 0));
  to.triangles = 1e-3;
  h = f.metric;
  regularise_metric(f.mesh, h, opt, to);
  for (const Sym2& m : h) CHECK((m.finite() && m.det() > 0));
}
