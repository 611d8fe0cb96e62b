// The P3 shape optima (L^p: largest ellipse in {|pi| <= 1}; W^{1,p}: in {|grad pi|^2 <= 1}, both
// with the floor H >= ratio mu Id) on 3000 fixed quartics (shape_p3_cases.hpp: random, four real
// roots, definite, rotated and perturbed degenerate forms) against the optima of the first
// implementation stored in shape_p3_reference.inc: det H equal to 1e-9 relative (plus the
// rounding of det from the entries, 4 eps lambda_max^2), and every fifth answer admissible on
// dense directions and above its floor. The last 200 cases (x^4, x^3 y, x^2 y^2 rotated plus a
// perturbation of 1e-3 to 1e-9) are ill-conditioned: a root split by eps^(1/3) leaves the
// contact Newton a near-singular Jacobian, and a rounding-level change of the arithmetic moves
// either optimiser's det by up to ~5e-5 there; they are held to 1e-4.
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
bool same_det(const Sym2& h, double ref, double tolerance) {
  const double top = eigen(h).l1;
  return std::fabs(h.det() - ref) <= tolerance * std::fabs(ref) + 4e-16 * top * top;
}
constexpr std::size_t kFirstPerturbed = 2800;

}  // namespace

TEST_CASE("P3 shape optima equal the stored reference on 3000 quartics (det to 1e-9, 1e-4 near multiple roots)") {
  const auto cases = test::shape_p3_cases();
  REQUIRE(cases.size() == std::size(kReference));
  int lp_off = 0, w1p_off = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [pi, ratio] = cases[i];
    const Sym2 h = shape_lp_p3_relative(pi, ratio), m = shape_w1p_p3(pi, ratio);
    REQUIRE(h.finite());
    REQUIRE(m.finite());
    const double tolerance = i < kFirstPerturbed ? 1e-9 : 1e-4;
    const bool lp_ok = same_det(h, kReference[i].lp, tolerance), w1p_ok = same_det(m, kReference[i].w1p, tolerance);
    lp_off += !lp_ok, w1p_off += !w1p_ok;
    if (!lp_ok)
      CHECK_MESSAGE(false, "L^p case " << i << std::setprecision(17) << ": det " << h.det() << " vs " << kReference[i].lp);
    if (!w1p_ok)
      CHECK_MESSAGE(false, "W1p case " << i << std::setprecision(17) << ": det " << m.det() << " vs " << kReference[i].w1p);
    if (i % 5 != 0) continue;
    const detail::EvenForm P = detail::as_form(pi), G = detail::gradient_square(pi);
    const double mu = largest_inscribed_disc(pi), nu = std::cbrt(detail::max_abs_on_circle(G).value);
    CHECK(test::inclusion_margin(h, P, 2) >= 1 - 1e-9);
    CHECK(test::inclusion_margin(m, G, 3) >= 1 - 1e-9);
    CHECK(lambda_min(h) >= ratio * mu * (1 - 1e-9));
    CHECK(lambda_min(m) >= ratio * nu * (1 - 1e-9));
  }
  CHECK(lp_off == 0);
  CHECK(w1p_off == 0);
}
