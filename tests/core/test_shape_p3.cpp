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

// min over directions of (z^T H z)^n / |P(z)|: >= 1 iff the ellipse is inside {|P| <= 1}. The
// 20000 directions are uniform in the ellipse's own frame (z = H^(-1/2) w, |w| = 1), where
// P(z) is a trigonometric polynomial of degree 2n: no thin feature can hide between them.
double inclusion_margin(const Sym2& h, const EvenForm& P, int /*n*/) {
  const Eigen2 e = eigen(h);
  const double s1 = 1 / std::sqrt(e.l1), s2 = 1 / std::sqrt(e.l2);
  double m = HUGE_VAL;
  for (int i = 0; i < 20000; ++i) {
    const double t = M_PI * (i + 0.5) / 20000, a = s1 * std::cos(t), b = s2 * std::sin(t);
    const double v = std::fabs(P(e.cs * a - e.sn * b, e.sn * a + e.cs * b));
    if (v > 0) m = std::fmin(m, 1 / v);
  }
  return m;
}

// Independent brute force for min det H s.t. (z^T H z)^n >= |P(z)| (dense directions) and
// H >= floor Id. H = R(theta) diag(l1, l2) R(theta)^T; for given (theta, l2) the least
// admissible l1 is explicit. Global grid on (theta, log l2), then coordinate refinement.
struct Brute {
  std::vector<double> cs, sn, w;
  double floor;
  Brute(const EvenForm& P, int n, double floor_, int dirs) : floor(floor_) {
    for (int i = 0; i < dirs; ++i) {
      const double t = M_PI * (i + 0.5) / dirs;
      cs.push_back(std::cos(t)), sn.push_back(std::sin(t));
      w.push_back(std::pow(std::fabs(P(cs.back(), sn.back())), 1.0 / n));
    }
  }
  double det(double theta, double l2) const {
    const double c = std::cos(theta), s = std::sin(theta);
    double l1 = floor;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double x = c * cs[i] + s * sn[i], y = -s * cs[i] + c * sn[i];
      if (x * x < 1e-14) {
        if (l2 * y * y < w[i]) return HUGE_VAL;
        continue;
      }
      l1 = std::fmax(l1, (w[i] - l2 * y * y) / (x * x));
    }
    return l1 * l2;
  }
  // The brute force's optimum is only admissible on its finite set of directions: it is
  // corrected by the margin on 20000 directions, (det scales as margin^(-2/n)), so that it
  // bounds the true optimum from above.
  double admissible_minimum(const EvenForm& P, int n, double lmax) const {
    double th = 0, l1 = 0, l2 = 0;
    minimum(lmax, th, l1, l2);
    const Sym2 h = from_eigen(l1, l2, std::cos(th), std::sin(th));
    const double margin = inclusion_margin(h, P, n);
    return h.det() * std::pow(std::fmin(margin, 1.0), -2.0 / n);
  }
  void minimum(double lmax, double& th_out, double& l1_out, double& l2_out) const {
    double best = HUGE_VAL, bt = 0, bl = 0;
    const double llo = std::log(floor), lhi = std::log(lmax);
    for (int i = 0; i < 180; ++i)
      for (int j = 0; j <= 120; ++j) {
        const double th = M_PI * i / 180, l = llo + (lhi - llo) * j / 120;
        const double d = det(th, std::exp(l));
        if (d < best) best = d, bt = th, bl = l;
      }
    double st = M_PI / 180, sl = (lhi - llo) / 120;
    for (int it = 0; it < 200 && (st > 1e-10 || sl > 1e-10); ++it) {
      bool moved = false;
      for (int k = 0; k < 16; ++k) {
        const double dt = st * std::cos(M_PI * k / 8), dl = sl * std::sin(M_PI * k / 8);
        const double l = std::clamp(bl + dl, llo, lhi);
        const double d = det(bt + dt, std::exp(l));
        if (d < best) best = d, bt += dt, bl = l, moved = true;
      }
      if (!moved) st /= 2, sl /= 2;
    }
    th_out = bt, l2_out = std::exp(bl), l1_out = best / l2_out;
  }
};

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
    }
  }
}

TEST_CASE("shape_lp_p3: closed forms on x^4, x^2 y^2, (x^2 - y^2)^2 and Remark overfitting") {
  // x^4: Lambda = {|x| <= 1}, the floor binds: diag(1, r).
  for (double r : {1e-1, 1e-4, 1e-10}) CHECK(rel_diff(shape_lp_p3_relative({1, 0, 0, 0, 0}, r), Sym2{1, 0, r}) < 1e-7);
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

TEST_CASE("shape_lp_p3 against a brute-force search: reference and random quartics") {
  const Quartic refs[] = {{1, 0, 0, 0, 0},        {1, 0, 0, 0, 1},  {0, 0, 1.0 / 6, 0, 0}, {1, 0, -1.0 / 3, 0, 1},
                          {0, 0.25, 0, 0, 0},     {1, 0, 1.0 / 3, 0, 1}, {0, 0, 1.0 / 6, 0, -0.3}};
  for (const Quartic& pi : refs)
    for (double r : {0.5, 1e-2, 1e-4}) check_lp_against_brute(pi, r);
  for (int k = 0; k < 25; ++k) check_lp_against_brute(random_quartic(), std::pow(10.0, uniform(-4, -0.3)));
}

TEST_CASE("shape_lp_p3: rotation covariance and homogeneity") {
  for (int k = 0; k < 50; ++k) {
    const Quartic pi = random_quartic();
    const double r = std::pow(10.0, uniform(-6, -0.5));
    const Sym2 h = shape_lp_p3_relative(pi, r);
    const Mat2 U = Mat2::rotation(uniform(0, 6.3));
    // H is known to ~1e-7 at a smooth optimum (where det H is flat to second order), det H to ~1e-13
    const Sym2 hu = shape_lp_p3_relative(pi.compose(U), r);
    CHECK(rel_diff(hu, congruence(h, U)) < 1e-5);
    CHECK(hu.det() == doctest::Approx(h.det()).epsilon(1e-10));
    const double lam = std::pow(10.0, uniform(-8, 8));
    const Quartic sp{lam * pi.a, lam * pi.b, lam * pi.c, lam * pi.d, lam * pi.e};
    const Sym2 hs = shape_lp_p3_relative(sp, r);
    CHECK(rel_diff(hs, std::sqrt(lam) * h) < 1e-5);
    CHECK(hs.det() == doctest::Approx(lam * h.det()).epsilon(1e-10));
    const double alpha = largest_inscribed_disc(pi) * r;
    CHECK(rel_diff(shape_lp_p3(pi, alpha), h) < 1e-5);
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
    CHECK(shape_w1p_p3(pi.compose(U), r).det() == doctest::Approx(m.det()).epsilon(1e-10));
  }
  // x^4: |grad|^2 = 16 x^6, the floor binds: 16^(1/3) diag(1, r)
  CHECK(rel_diff(shape_w1p_p3({1, 0, 0, 0, 0}, 1e-4), std::cbrt(16.0) * Sym2{1, 0, 1e-4}) < 1e-9);
  CHECK(norm1(shape_w1p_p3({0, 0, 0, 0, 0}, 0.1)) == 0);
}
