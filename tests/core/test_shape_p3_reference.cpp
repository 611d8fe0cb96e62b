// The P3 shape optima (L^p: largest ellipse in {|pi| <= 1}; W^{1,p}: in {|grad pi|^2 <= 1}, both
// with the floor H >= ratio mu Id) on 3000 fixed quartics (shape_p3_cases.hpp: random, four real
// roots, definite, rotated and perturbed degenerate forms) against the optima of the first
// implementation stored in shape_p3_reference.inc. That implementation was a local search: where
// it missed the global optimum, a better ellipse exists. So each det H must either equal the
// stored one (1e-9 relative, plus the rounding of det from the entries, 4 eps lambda_max^2), or be
// lower with an ellipse that, made admissible on 20000 directions (det scaled by margin^(-2/n)),
// is still lower: that ellipse proves the stored value was not the optimum. Never higher. Every
// fifth answer and every lower one is checked admissible on dense directions and above its floor.
// The last 200 cases (x^4, x^3 y, x^2 y^2 rotated plus a perturbation of 1e-3 to 1e-9) are
// ill-conditioned: a root split by eps^(1/3) leaves the contact Newton a near-singular Jacobian,
// and a rounding-level change of the arithmetic moves either optimiser's det by up to ~5e-5
// there; they are held to 1e-4, on the det of the admissible multiple.
// Seven W^{1,p} reference ellipses of the first implementation cross the sublevel set (by 5e-5
// to 2e-4: its circle maximum of the sextic refined only the sampled local maxima, and missed one
// of two peaks closer than the sampling); for those the reference is the det of their admissible
// multiple (kAdmissibleW1p, det times margin^(-2/3) on 20000 directions). An eighth, 1699 (ratio
// 1e-12, cond H ~ 1e4, coefficients up to 164: the sextic's values near the optimum carry a
// rounding of ~1e-8), crosses it by 7.5e-8 (margin 0.9999999255 on 20000 directions, for the
// ellipse of the hull-start version, whose det equals the stored one to 2e-11); a rounding-level
// change of the circle maximum moves the optimum found there by 4e-8.
#include <doctest/doctest.h>

#include <cmath>
#include <iomanip>
#include <iterator>

#include "anisometric/detail/even_form_ellipse.hpp"
#include "anisometric/shape_matrix.hpp"
#include "ellipse_brute_force.hpp"
#include "shape_p3_cases.hpp"

using namespace anisometric;

namespace {

struct ReferenceDets {
  double lp, w1p;
};
constexpr ReferenceDets kReference[] = {
#include "shape_p3_reference.inc"
};

double lambda_min(const Sym2& h) { return h.det() / eigen(h).l1; }
// det H = ac - b^2 of the stored entries is known to about 4 eps lambda_max^2 (cancellation for
// very anisotropic H, e.g. a rotated x^3 y at ratio 1e-12): the tolerance is 1e-9 relative plus that.
// For the ill-conditioned perturbed forms, where neither optimiser is admissible to better than
// ~3e-4, the det compared is that of H's admissible multiple (det times margin^(-2/n)).
constexpr std::size_t kFirstPerturbed = 2800;
bool same_det(const Sym2& h, const detail::EvenForm& P, int n, std::size_t i, double ref, double tolerance) {
  const double top = eigen(h).l1;
  const double det = i < kFirstPerturbed ? h.det() : h.det() * std::pow(std::fmin(test::inclusion_margin(h, P, n), 1.0), -2.0 / n);
  return std::fabs(det - ref) <= tolerance * std::fabs(ref) + 4e-16 * top * top;
}

struct Correction {
  std::size_t index;
  double w1p;
};
constexpr Correction kAdmissibleW1p[] = {
    {124, 34.862753548749026}, {714, 21.537404395861724},    {716, 20.30372958586792},  {1311, 28.619894311758046},
    {1527, 0.010632840159280833}, {1699, 76.20699984402566},  {1734, 286.88619357674196}, {2009, 9.1769602220108926}};

double w1p_reference(std::size_t i) {
  for (const Correction& c : kAdmissibleW1p)
    if (c.index == i) return c.w1p;
  return kReference[i].w1p;
}

// det H below ref by more than the tolerance, and still below it once H is scaled to be admissible.
bool improves_on(const Sym2& h, const detail::EvenForm& P, int n, double ref, double tolerance) {
  if (!(h.det() < ref * (1 - tolerance))) return false;
  const double margin = std::fmin(test::inclusion_margin(h, P, n), 1.0);
  return h.det() * std::pow(margin, -2.0 / n) < ref;
}

}  // namespace

TEST_CASE("P3 shape optima never worse than the stored reference on 3000 quartics, equal unless provably better") {
  const auto cases = test::shape_p3_cases();
  REQUIRE(cases.size() == std::size(kReference));
  int lp_off = 0, w1p_off = 0, lp_better = 0, w1p_better = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [pi, ratio] = cases[i];
    const Sym2 h = shape_lp_p3_relative(pi, ratio), m = shape_w1p_p3(pi, ratio);
    REQUIRE(h.finite());
    REQUIRE(m.finite());
    const detail::EvenForm P = detail::as_form(pi), G = detail::gradient_square(pi);
    const double tolerance = i < kFirstPerturbed ? 1e-9 : 1e-4;
    const double lp_ref = kReference[i].lp, w1p_ref = w1p_reference(i);
    const bool lp_same = same_det(h, P, 2, i, lp_ref, tolerance), w1p_same = same_det(m, G, 3, i, w1p_ref, tolerance);
    const bool lp_lower = !lp_same && improves_on(h, P, 2, lp_ref, tolerance);
    const bool w1p_lower = !w1p_same && improves_on(m, G, 3, w1p_ref, tolerance);
    const bool lp_ok = lp_same || lp_lower, w1p_ok = w1p_same || w1p_lower;
    lp_off += !lp_ok, w1p_off += !w1p_ok, lp_better += lp_lower, w1p_better += w1p_lower;
    if (!lp_ok) CHECK_MESSAGE(false, "L^p case " << i << std::setprecision(17) << ": det " << h.det() << " vs " << lp_ref);
    if (!w1p_ok) CHECK_MESSAGE(false, "W1p case " << i << std::setprecision(17) << ": det " << m.det() << " vs " << w1p_ref);
    if (i % 5 != 0 && !lp_lower && !w1p_lower) continue;
    INFO("case " << i);
    const double mu = largest_inscribed_disc(pi), nu = std::cbrt(detail::max_abs_on_circle(G).value);
    // admissible to 1e-9 and above the floor; the lower answers that are not among every fifth
    // on the ill-conditioned perturbed forms to 1e-5 and 1e-8 (their improvement is checked on the
    // admissible multiple above)
    const bool loose = i % 5 != 0 && i >= kFirstPerturbed;
    const double slack = loose ? 1e-5 : 1e-9, floor_slack = loose ? 1e-8 : 1e-9;
    CHECK(test::inclusion_margin(h, P, 2) >= 1 - slack);
    CHECK(test::inclusion_margin(m, G, 3) >= 1 - slack);
    CHECK(lambda_min(h) >= ratio * mu * (1 - floor_slack));
    CHECK(lambda_min(m) >= ratio * nu * (1 - floor_slack));
  }
  CHECK(lp_off == 0);
  CHECK(w1p_off == 0);
  MESSAGE("lower than the first implementation: " << lp_better << " L^p, " << w1p_better << " W1p optima");
}
