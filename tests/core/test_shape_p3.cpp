// P3 (m = 4) shape matrices: the largest ellipse in {|pi| <= 1} (L^p) and in
// {|grad pi|^2 <= 1} (W^{1,p}) with the floor H >= ratio mu Id, checked against closed forms
// (x^4, x^2 y^2, the example of Remark overfitting), an independent brute-force search,
// admissibility on dense directions, invariances and degenerate quartics.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "anisometric/detail/even_form_ellipse.hpp"
#include "anisometric/shape_matrix.hpp"
#include "ellipse_brute_force.hpp"
#include "shape_p3_cases.hpp"

using namespace anisometric;
using detail::EvenForm;

namespace {

std::mt19937 rng(4444);
double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
Quartic random_quartic() { return {uniform(-2, 2), uniform(-2, 2), uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)}; }
double norm1(const Sym2& h) { return std::fabs(h.a) + std::fabs(h.b) + std::fabs(h.c); }
double rel_diff(const Sym2& p, const Sym2& q) { return norm1(p - q) / std::fmax(norm1(p), norm1(q)); }
// det / lambda_max: no cancellation for very anisotropic matrices
double lambda_min(const Sym2& h) { return h.det() / eigen(h).l1; }

}  // namespace

using test::Brute;
using test::inclusion_margin;

namespace {

// Checks of one L^p answer: floor, inclusion, and det within 1e-5 of the brute force.
void check_lp_against_brute(const Quartic& pi, double ratio) {
  const Sym2 h = shape_lp_p3_relative(pi, ratio);
  const EvenForm P = detail::as_form(pi);
  const double mu = largest_inscribed_disc(pi);
  REQUIRE(h.finite());
  CHECK(lambda_min(h) >= ratio * mu * (1 - 1e-9));
  CHECK(inclusion_margin(h, P, 2) >= 1 - 1e-9);
  const Brute brute(P, 2, ratio * mu, 2000);
  CHECK(h.det() <= brute.admissible_minimum(P, 2, mu / ratio) * (1 + 1e-6));
}

}  // namespace

TEST_CASE("Quartic: Taylor coefficients, derivatives, invariants and composition") {
  const Quartic pi = Quartic::from_derivatives(24, 48, 72, 96, 120);  // a..e = 1..5
  CHECK(pi.a == 1);
  CHECK(pi.e == 5);
  CHECK(pi(1, 1) == doctest::Approx(1 + 8 + 18 + 16 + 5));
  // d_x pi at (x, y) by finite differences
  const double x = 0.3, y = -0.7, h = 1e-6;
  CHECK(pi.dx()(x, y) == doctest::Approx((pi(x + h, y) - pi(x - h, y)) / (2 * h)).epsilon(1e-8));
  CHECK(pi.dy()(x, y) == doctest::Approx((pi(x, y + h) - pi(x, y - h)) / (2 * h)).epsilon(1e-8));
  // invariance of I and J (weights 4 and 6 in det phi)
  const Mat2 phi{1.3, -0.4, 0.7, 0.9};
  const Quartic q = pi.compose(phi);
  CHECK(q(0.2, 0.5) == doctest::Approx(pi(1.3 * 0.2 - 0.4 * 0.5, 0.7 * 0.2 + 0.9 * 0.5)));
  CHECK(q.invariant_i() == doctest::Approx(std::pow(phi.det(), 4) * pi.invariant_i()));
  CHECK(q.invariant_j() == doctest::Approx(std::pow(phi.det(), 6) * pi.invariant_j()));
}

TEST_CASE("max_abs_on_circle is exact on quartics and sextics") {
  for (int k = 0; k < 200; ++k) {
    const Quartic pi = random_quartic();
    for (const EvenForm& P : {detail::as_form(pi), detail::gradient_square(pi)}) {
      double dense = 0;
      for (int i = 0; i < 100000; ++i) {
        const double t = M_PI * i / 100000;
        dense = std::fmax(dense, std::fabs(P(std::cos(t), std::sin(t))));
      }
      const detail::CircleMax m = detail::max_abs_on_circle(P);
      CHECK(m.value >= dense * (1 - 1e-12));
      CHECK(m.value <= dense * (1 + 1e-8));
      CHECK(std::fabs(P(m.x, m.y)) == doctest::Approx(m.value).epsilon(1e-14));
      if (P.deg == 4) CHECK(detail::max_abs_quartic_on_circle(P) == doctest::Approx(m.value).epsilon(1e-13));
    }
  }
}

TEST_CASE("max_abs_quartic_on_circle: hard cases of the trust-region problem") {
  const Quartic cases[] = {{1, 0, 0, 0, 0}, {0, 0, 1, 0, 0}, {1, 0, 1.0 / 3, 0, 1}, {1, 0, -1.0 / 3, 0, 1},
                           {0, 0.25, 0, 0, 0}, {0, 0, 0, 0, 0}, {1, 0, 0, 0, 1}, {1, 1e-17, 0, 0, -1}};
  for (const Quartic& pi : cases) {
    const EvenForm P = detail::as_form(pi);
    CHECK(detail::max_abs_quartic_on_circle(P) == doctest::Approx(detail::max_abs_on_circle(P).value).epsilon(1e-13));
  }
  CHECK(detail::max_abs_quartic_on_circle(detail::as_form({0, 0, 1.0 / 6, 0, 0})) == doctest::Approx(0.25));
}

TEST_CASE("shape_lp_p3: closed forms on x^4, x^2 y^2, (x^2 - y^2)^2 and Remark overfitting") {
  // x^4: Lambda = {|x| <= 1}, the floor binds: diag(1, r).
  for (double r : {1e-1, 1e-4, 1e-10}) CHECK(rel_diff(shape_lp_p3_relative({1, 0, 0, 0, 0}, r), Sym2{1, 0, r}) < 1e-6);
  // x^3 y (b = 1/4): elongated along the triple root x = 0; with mu = (max |x^3 y|)^(1/2) and
  // the floor r mu, det H = mu^2 r^(2/3) (pi o G^(-1/2) = e^(-t) pi for G = diag(e^t, e^-t)).
  for (double r : {1e-2, 1e-6, 1e-12}) {
    const Quartic x3y{0, 0.25, 0, 0, 0};
    const double mu = largest_inscribed_disc(x3y);
    CHECK(mu == doctest::Approx(std::sqrt(3 * std::sqrt(3.0) / 16)));
    CHECK(shape_lp_p3_relative(x3y, r).det() == doctest::Approx(mu * mu * std::cbrt(r * r)).epsilon(1e-6));
  }
  // x^2 y^2 (= 6c x^2 y^2 with c = 1/6): a whole family of optimal ellipses; the disc is returned.
  CHECK(rel_diff(shape_lp_p3_relative({0, 0, 1.0 / 6, 0, 0}, 1e-6), Sym2::identity(0.5)) < 1e-6);
  // (x^2 - y^2)^2 = x^4 - 2 x^2 y^2 + y^4: the same family along the diagonals.
  CHECK(rel_diff(shape_lp_p3_relative({1, 0, -1.0 / 3, 0, 1}, 1e-6), Sym2::identity(1)) < 1e-6);
  // x^2 y^2 + t y^4, t < 0: optimal ellipse |t|^(-1/2) (sqrt2 - 1)/2 x^2 + |t|^(1/2) y^2 <= 1.
  for (double t : {-1.0, -0.25, -0.01}) {
    const Sym2 h = shape_lp_p3_relative({0, 0, 1.0 / 6, 0, t}, 1e-6);
    const Sym2 expect{(std::sqrt(2.0) - 1) / (2 * std::sqrt(-t)), 0, std::sqrt(-t)};
    CHECK(rel_diff(h, expect) < 1e-6);
  }
}

// pi = +-Q^2, Q(z) = z^T S z: the optimum is |S| (S definite: H >= S; S indefinite: a family
// of equal det, x^2 y^2's, whose roundest member is |S|), checked against the brute force and,
// for S indefinite, against the family's det (every member z^T H z >= |Q(z)| has det >= |det S|).
TEST_CASE("shape_lp_p3: squares of quadratic forms give |S|, the roundest optimum") {
  for (int k = 0; k < 40; ++k) {
    const double a = uniform(-2, 2), b = uniform(-2, 2), c = uniform(-2, 2), sign = k % 2 ? -1.0 : 1.0;
    const Sym2 S{a, b, c};
    if (std::fabs(S.det()) < 0.05) continue;
    // (a x^2 + 2 b x y + c y^2)^2 in the binomial coefficients of Quartic
    const Quartic pi{sign * a * a, sign * a * b, sign * (4 * b * b + 2 * a * c) / 6, sign * b * c, sign * c * c};
    const double mu = largest_inscribed_disc(pi), ratio = 1e-3;
    const Sym2 h = shape_lp_p3_relative(pi, ratio);
    if (lambda_min(abs(S)) < ratio * mu) continue;  // the floor binds: not this closed form
    CHECK(rel_diff(h, abs(S)) < 1e-9);
    CHECK(h.det() == doctest::Approx(std::fabs(S.det())).epsilon(1e-9));
    check_lp_against_brute(pi, ratio);
  }
}

TEST_CASE("shape_lp_p3 against a brute-force search: reference and random quartics") {
  const Quartic refs[] = {{1, 0, 0, 0, 0},        {1, 0, 0, 0, 1},  {0, 0, 1.0 / 6, 0, 0}, {1, 0, -1.0 / 3, 0, 1},
                          {0, 0.25, 0, 0, 0},     {1, 0, 1.0 / 3, 0, 1}, {0, 0, 1.0 / 6, 0, -0.3}};
  for (const Quartic& pi : refs)
    for (double r : {0.5, 1e-2, 1e-4}) check_lp_against_brute(pi, r);
  for (int k = 0; k < 25; ++k) check_lp_against_brute(random_quartic(), std::pow(10.0, uniform(-4, -0.3)));
}

// Quartics with four real roots have up to four basins (one ellipse contact per bump of
// |pi|^(1/2) between roots): a local search misses the global optimum there (the first
// implementation was 2-20% above it on 1510, 1650, 1750, 1795, 2010, 2066, 2095 of
// shape_p3_cases.hpp). Those seven and every eighth four-root case at ratios >= 1e-4.
TEST_CASE("shape_lp_p3 is the global optimum on quartics with four real roots (brute force)") {
  const auto cases = test::shape_p3_cases();
  int checked = 0;
  for (std::size_t i = 1500; i < 2100; ++i) {
    const bool former_miss = i == 1510 || i == 1650 || i == 1750 || i == 1795 || i == 2010 || i == 2066 || i == 2095;
    if (cases[i].ratio < 1e-4 || (!former_miss && i % 8 != 0)) continue;
    CAPTURE(i);
    check_lp_against_brute(cases[i].pi, cases[i].ratio);
    ++checked;
  }
  CHECK(checked >= 50);
}

TEST_CASE("shape_lp_p3: rotation covariance and homogeneity") {
  for (int k = 0; k < 50; ++k) {
    const Quartic pi = random_quartic();
    const double r = std::pow(10.0, uniform(-6, -0.5));
    const Sym2 h = shape_lp_p3_relative(pi, r);
    const Mat2 U = Mat2::rotation(uniform(0, 6.3));
    // Covariance of the optimum: the answer for pi o U, rotated back, is admissible for pi, above
    // the floor, and has the same (optimal) det. (H itself is only determined up to ties between
    // optimal ellipses and, at a smooth optimum, to ~1e-6, where det H is flat to second order.)
    const EvenForm P = detail::as_form(pi);
    const double mu = largest_inscribed_disc(pi);
    const Sym2 hu = congruence(shape_lp_p3_relative(pi.compose(U), r), U.transpose());
    CHECK(inclusion_margin(hu, P, 2) >= 1 - 1e-9);
    CHECK(lambda_min(hu) >= r * mu * (1 - 1e-9));
    CHECK(hu.det() == doctest::Approx(h.det()).epsilon(1e-9));
    const double lam = std::pow(10.0, uniform(-8, 8));
    const Quartic sp{lam * pi.a, lam * pi.b, lam * pi.c, lam * pi.d, lam * pi.e};
    const Sym2 hs = (1 / std::sqrt(lam)) * shape_lp_p3_relative(sp, r);
    CHECK(inclusion_margin(hs, P, 2) >= 1 - 1e-9);
    CHECK(hs.det() == doctest::Approx(h.det()).epsilon(1e-9));
    const double alpha = largest_inscribed_disc(pi) * r;
    CHECK(shape_lp_p3(pi, alpha).det() == doctest::Approx(h.det()).epsilon(1e-9));
  }
}

TEST_CASE("shape_lp_p3: degenerate quartics give finite SPD matrices above the floor") {
  const Quartic cases[] = {{0, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, {0, 1, 0, 0, 0}, {0, 0, 1, 0, 0},
                           {0, 0, 0, 0, 1e-300}, {1e-300, 0, 0, 0, 0}, {1e300, 0, 0, 0, 0}, {0, 1, 1e-17, 0, 0}};
  for (const Quartic& pi : cases)
    for (double alpha : {1e-12, 1e-3, 1.0, 1e3}) {
      const Sym2 h = shape_lp_p3(pi, alpha);
      REQUIRE(h.finite());
      CHECK(lambda_min(h) >= alpha * (1 - 1e-9));
    }
  CHECK(norm1(shape_lp_p3_relative({0, 0, 0, 0, 0}, 0.1)) == 0);
  CHECK_THROWS_AS(shape_lp_p3_relative({NAN, 0, 0, 0, 0}, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(shape_lp_p3_relative({1, 0, 0, 0, 0}, 0), std::invalid_argument);
  CHECK_THROWS_AS(shape_lp_p3({1, 0, 0, 0, 0}, -1), std::invalid_argument);
}

TEST_CASE("shape_w1p_p3: |grad pi|^2 <= (z^T M z)^3, optimal against the brute force, invariant") {
  const Quartic refs[] = {{1, 0, 0, 0, 0}, {1, 0, 0, 0, 1}, {0, 0, 1.0 / 6, 0, 0}, {0, 0.25, 0, 0, 0}};
  std::vector<Quartic> all(std::begin(refs), std::end(refs));
  for (int k = 0; k < 15; ++k) all.push_back(random_quartic());
  for (const Quartic& pi : all) {
    const double r = 1e-3;
    const Sym2 m = shape_w1p_p3(pi, r);
    const EvenForm G = detail::gradient_square(pi);
    const double mu = std::cbrt(detail::max_abs_on_circle(G).value);
    REQUIRE(m.finite());
    CHECK(lambda_min(m) >= r * mu * (1 - 1e-9));
    CHECK(inclusion_margin(m, G, 3) >= 1 - 1e-9);
    const Brute brute(G, 3, r * mu, 2000);
    CHECK(m.det() <= brute.admissible_minimum(G, 3, mu / r) * (1 + 1e-6));
    const Mat2 U = Mat2::rotation(0.7);
    CHECK(shape_w1p_p3(pi.compose(U), r).det() == doctest::Approx(m.det()).epsilon(1e-9));
  }
  // x^4: |grad|^2 = 16 x^6, the floor binds: 16^(1/3) diag(1, r)
  CHECK(rel_diff(shape_w1p_p3({1, 0, 0, 0, 0}, 1e-4), std::cbrt(16.0) * Sym2{1, 0, 1e-4}) < 1e-6);
  CHECK(norm1(shape_w1p_p3({0, 0, 0, 0, 0}, 0.1)) == 0);
}

TEST_CASE("P3 shapes of rotated x^4 and x^3 y at anisotropy 1e-12: M(pi o U) = U^T M(pi) U") {
  // The unrotated answers are closed forms (x^4: diag(1, r); x^3 y: det = mu^2 r^(2/3), checked
  // above); the rotated coefficients carry rounding errors that split the multiple root by
  // eps^(1/3), which must not move the optimum (metric invariance under rotations).
  const Quartic x4{1, 0, 0, 0, 0}, x3y{0, 0.25, 0, 0, 0};
  CHECK(rel_diff(shape_lp_p3_relative(x4, 1e-12), Sym2{1, 0, 1e-12}) < 1e-9);
  CHECK(rel_diff(shape_w1p_p3(x4, 1e-12), std::cbrt(16.0) * Sym2{1, 0, 1e-12}) < 1e-9);
  for (const Quartic& pi : {x4, x3y})
    for (double r : {1e-12, 1e-8})
      for (int k = 0; k < 24; ++k) {
        const Mat2 U = Mat2::rotation(0.1 + 0.27 * k);
        const Quartic pu = pi.compose(U);
        CHECK(rel_diff(shape_lp_p3_relative(pu, r), congruence(shape_lp_p3_relative(pi, r), U)) < 1e-9);
        CHECK(rel_diff(shape_w1p_p3(pu, r), congruence(shape_w1p_p3(pi, r), U)) < 1e-9);
        const double alpha = 1e-6 * largest_inscribed_disc(pi);
        CHECK(rel_diff(shape_lp_p3(pu, alpha), congruence(shape_lp_p3(pi, alpha), U)) < 1e-9);
      }
}
