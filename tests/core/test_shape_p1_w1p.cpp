// Shape matrices for P1 (L^p, W^{1,p}), P2 (W^{1,p}) and the anisotropy cap.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <utility>

#include "anisometric/shape_matrix.hpp"

using namespace anisometric;

namespace {

std::mt19937 rng(12345);
double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
Quadratic random_quadratic() { return {uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)}; }
Cubic random_cubic() { return {uniform(-3, 3), uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)}; }

void check_close(const Sym2& p, const Sym2& q, double tol) {
  const double scale = std::fmax(1.0, std::fabs(p.a) + std::fabs(p.b) + std::fabs(p.c));
  CHECK(std::fabs(p.a - q.a) <= tol * scale);
  CHECK(std::fabs(p.b - q.b) <= tol * scale);
  CHECK(std::fabs(p.c - q.c) <= tol * scale);
}

// gradient of the cubic at z
Vec2 gradient(const Cubic& pi, Vec2 z) {
  const double x = z.x, y = z.y;
  return {3 * (pi.a * x * x + 2 * pi.b * x * y + pi.c * y * y), 3 * (pi.b * x * x + 2 * pi.c * x * y + pi.d * y * y)};
}

}  // namespace

TEST_CASE("sym2 spectral calculus: eigen, abs, sqrt") {
  for (int i = 0; i < 200; ++i) {
    const Sym2 h{uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)};
    const Eigen2 e = eigen(h);
    CHECK(e.l1 >= e.l2);
    check_close(from_eigen(e.l1, e.l2, e.cs, e.sn), h, 1e-13);
    // H v = l1 v
    CHECK(std::fabs(h.a * e.cs + h.b * e.sn - e.l1 * e.cs) < 1e-12 * (1 + std::fabs(e.l1)));
    const Sym2 s = sqrt_psd(abs(h));
    check_close(square(s), abs(h), 1e-12);
  }
}

TEST_CASE("L^p P1: h_pi = |[pi]|, inclusion with contact, diameter constraint") {
  // x^2 + y^2 and x^2 - y^2 give the identity
  check_close(shape_lp_p1(Quadratic{1, 0, 1}), Sym2::identity(), 1e-15);
  check_close(shape_lp_p1(Quadratic{1, 0, -1}), Sym2::identity(), 1e-15);
  for (int i = 0; i < 100; ++i) {
    const Quadratic pi = random_quadratic();
    const Sym2 h = shape_lp_p1(pi);
    double min_ratio = 1e300;
    for (int k = 0; k < 720; ++k) {
      const double t = M_PI * k / 720;
      const double x = std::cos(t), y = std::sin(t);
      const double val = std::fabs(pi(x, y));
      if (val > 1e-12) min_ratio = std::fmin(min_ratio, h.quad(x, y) / val);
    }
    CHECK(min_ratio >= 1 - 1e-12);
    CHECK(min_ratio <= 1 + 1e-4);  // contact
    CHECK(h.det() == doctest::Approx(std::fabs(pi.det())).epsilon(1e-10));
    const double alpha = uniform(0.1, 3);
    const Sym2 ha = shape_lp_p1(pi, alpha);
    const Eigen2 ea = eigen(ha);
    CHECK(ea.l2 >= alpha * (1 - 1e-12));
    CHECK(ea.l1 == doctest::Approx(std::fmax(eigen(h).l1, alpha)));
  }
}

TEST_CASE("L^p P1 covariance for positive definite pi: h_{pi o phi} = phi^T h_pi phi") {
  for (int i = 0; i < 50; ++i) {
    const Quadratic pi{uniform(1, 3), uniform(-0.5, 0.5), uniform(1, 3)};
    const Mat2 phi{uniform(-2, 2), uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)};
    if (std::fabs(phi.det()) < 0.1) continue;
    check_close(shape_lp_p1(compose(pi, phi)), congruence(shape_lp_p1(pi), phi), 1e-12);
  }
}

TEST_CASE("W^{1,p} P1: z^T M_2 z = |grad pi(z)|^2") {
  for (int i = 0; i < 100; ++i) {
    const Quadratic pi = random_quadratic();
    const Sym2 m = shape_w1p_p1(pi);
    for (int k = 0; k < 16; ++k) {
      const double x = uniform(-1, 1), y = uniform(-1, 1);
      const double gx = 2 * (pi.a * x + pi.b * y), gy = 2 * (pi.b * x + pi.c * y);
      CHECK(m.quad(x, y) == doctest::Approx(gx * gx + gy * gy).epsilon(1e-12));
    }
  }
}

TEST_CASE("W^{1,p} P2: closed form, |grad pi|^2 <= 2 (z^T M_3 z)^2, det formula detMPi") {
  for (int i = 0; i < 100; ++i) {
    const Cubic pi = random_cubic();
    const Sym2 m = shape_w1p_p2(pi);
    // M_3^2 = [d_x pi]^2 + [d_y pi]^2
    check_close(square(m), square(pi.dx_matrix()) + square(pi.dy_matrix()), 1e-12);
    const double a = pi.a, b = pi.b, c = pi.c, d = pi.d;
    const double det = 9 * std::sqrt((a * a + 2 * b * b + c * c) * (b * b + 2 * c * c + d * d) -
                                     std::pow(a * b + 2 * b * c + c * d, 2));
    CHECK(m.det() == doctest::Approx(det).epsilon(1e-10));
    for (int k = 0; k < 64; ++k) {
      const double t = 2 * M_PI * k / 64;
      const Vec2 z{std::cos(t), std::sin(t)};
      const Vec2 g = gradient(pi, z);
      CHECK(g.x * g.x + g.y * g.y <= 2 * std::pow(m.quad(z), 2) * (1 + 1e-12));
    }
  }
  // x^3 - 3 x y^2: d_x pi = 3(x^2 - y^2), d_y pi = -6xy; [dx]^2 + [dy]^2 = 9 Id + 9 Id -> M_3 = 3 sqrt2 Id
  check_close(shape_w1p_p2(Cubic{1, 0, -1, 0}), Sym2::identity(3 * std::sqrt(2.0)), 1e-14);
}

TEST_CASE("anisotropy cap M^(alpha): cond <= alpha^2, M^(alpha) >= M, unchanged when already bounded") {
  for (int i = 0; i < 200; ++i) {
    const Quadratic pi = random_quadratic();
    const Sym2 m = shape_w1p_p1(pi);
    const double alpha = uniform(1, 50);
    const Sym2 ma = cap_anisotropy(m, alpha);
    const Eigen2 e = eigen(ma);
    CHECK(e.l1 / e.l2 <= alpha * alpha * (1 + 1e-10));
    const Eigen2 diff = eigen(ma - m);
    CHECK(diff.l2 >= -1e-12 * e.l1);  // M^(alpha) - M is positive semi-definite
    CHECK(e.l1 == doctest::Approx(eigen(m).l1));
  }
  const Sym2 iso = Sym2::identity(2);
  check_close(cap_anisotropy(iso, 3), iso, 0);
  // rank one: x^2 -> diag(1, 1/alpha^2) * 4
  check_close(cap_anisotropy(shape_w1p_p1(Quadratic{1, 0, 0}), 10), Sym2{4, 0, 0.04}, 1e-15);
}

TEST_CASE("rotation equivariance of P1 and W^{1,p} generators and of the cap (Proposition propInvMRot)") {
  for (int i = 0; i < 100; ++i) {
    const Mat2 u = Mat2::rotation(uniform(0, 2 * M_PI));
    const Quadratic q = random_quadratic();
    check_close(shape_lp_p1(compose(q, u)), congruence(shape_lp_p1(q), u), 1e-12);
    check_close(shape_lp_p1(compose(q, u), 0.7), congruence(shape_lp_p1(q, 0.7), u), 1e-12);
    check_close(shape_w1p_p1(compose(q, u)), congruence(shape_w1p_p1(q), u), 1e-12);
    check_close(cap_anisotropy(shape_w1p_p1(compose(q, u)), 5), congruence(cap_anisotropy(shape_w1p_p1(q), 5), u),
                1e-12);
    const Cubic c = random_cubic();
    check_close(shape_w1p_p2(c.compose(u)), congruence(shape_w1p_p2(c), u), 1e-12);
    check_close(cap_anisotropy(shape_w1p_p2(c.compose(u)), 5), congruence(cap_anisotropy(shape_w1p_p2(c), 5), u),
                1e-12);
  }
}

TEST_CASE("largest inscribed disc mu_pi = (max_{|z|=1} |pi|)^(2/3)") {
  CHECK(largest_inscribed_disc(Cubic{1, 0, -1, 0}) == doctest::Approx(1.0));  // |cos 3t| max 1
  CHECK(largest_inscribed_disc(Cubic{0, 0, 0, 0}) == 0);
  for (int i = 0; i < 100; ++i) {
    const Cubic pi = random_cubic();
    double brute = 0;
    for (int k = 0; k < 200000; ++k) {
      const double t = M_PI * k / 200000;
      brute = std::fmax(brute, std::fabs(pi(std::cos(t), std::sin(t))));
    }
    CHECK(largest_inscribed_disc(pi) == doctest::Approx(std::cbrt(brute * brute)).epsilon(1e-9));
  }
}

namespace {

// |grad(pi - I pi)|^2 integrated over T (exact: the integrand is quadratic, the edge-midpoint
// rule), divided by |T|, for the P1 interpolant I on the triangle z0 z1 z2.
double gradient_error_density(const Quadratic& pi, const Vec2 z[3]) {
  const auto value = [&](Vec2 z) { return pi.a * z.x * z.x + 2 * pi.b * z.x * z.y + pi.c * z.y * z.y; };
  const Vec2 e1{z[1].x - z[0].x, z[1].y - z[0].y}, e2{z[2].x - z[0].x, z[2].y - z[0].y};
  const double det = e1.x * e2.y - e1.y * e2.x, d1 = value(z[1]) - value(z[0]), d2 = value(z[2]) - value(z[0]);
  const double gx = (d1 * e2.y - d2 * e1.y) / det, gy = (e1.x * d2 - e2.x * d1) / det;  // grad I pi
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec2 m{0.5 * (z[i].x + z[(i + 1) % 3].x), 0.5 * (z[i].y + z[(i + 1) % 3].y)};
    const double ex = 2 * (pi.a * m.x + pi.b * m.y) - gx, ey = 2 * (pi.b * m.x + pi.c * m.y) - gy;
    sum += (ex * ex + ey * ey) / 3;
  }
  return sum;
}

// The least and the largest error density over the orientations of the unit equilateral
// triangle of the metric m (T = m^-1/2 R_theta T_eq), every 0.5 degree.
std::pair<double, double> error_over_orientations(const Quadratic& pi, const Sym2& m) {
  const Sym2 root = spectral_map(m, [](double l) { return 1 / std::sqrt(l); });  // m^-1/2
  double lo = INFINITY, hi = 0;
  for (int k = 0; k < 360; ++k) {
    Vec2 z[3];
    for (int i = 0; i < 3; ++i) {
      const double t = M_PI * k / 360 + 2 * M_PI * i / 3, x = std::cos(t), y = std::sin(t);
      z[i] = {root.a * x + root.b * y, root.b * x + root.c * y};
    }
    const double e = gradient_error_density(pi, z);
    lo = std::fmin(lo, e), hi = std::fmax(hi, e);
  }
  return {lo, hi};
}

}  // namespace

TEST_CASE("W^{1,p} P1 for any orientation: 4 ||pi|| |[pi]|, the least worst-orientation gradient error") {
  // closed form: pi = 3x^2 - y^2 -> |[pi]| = diag(3, 1), times 4 * 3
  check_close(shape_w1p_p1_any_orientation(Quadratic{3, 0, -1}), Sym2{36, 0, 12}, 1e-15);
  check_close(shape_w1p_p1_any_orientation(Quadratic{0, 0, 0}), Sym2{0, 0, 0}, 0);
  for (int i = 0; i < 100; ++i) {
    const Mat2 u = Mat2::rotation(uniform(0, 2 * M_PI));
    const Quadratic q = random_quadratic();
    const Sym2 m = shape_w1p_p1_any_orientation(q), thesis = shape_w1p_p1(q);
    check_close(shape_w1p_p1_any_orientation(compose(q, u)), congruence(m, u), 1e-12);
    const Eigen2 e = eigen(m), t = eigen(thesis), a = eigen(abs(q.matrix()));
    CHECK(e.l1 == doctest::Approx(t.l1).epsilon(1e-12));       // the same strong direction
    CHECK(e.l2 >= t.l2 * (1 - 1e-12));                          // >= 4 [pi]^2
    CHECK(e.l2 * a.l1 == doctest::Approx(e.l1 * a.l2).epsilon(1e-9));  // cond = cond |[pi]|
  }
  // isotropic pi: both shapes agree
  check_close(shape_w1p_p1_any_orientation(Quadratic{-2, 0, -2}), shape_w1p_p1(Quadratic{-2, 0, -2}), 1e-15);
  // At the same det (the same number of triangles), over the orientations of a unit
  // triangle: 4 [pi]^2 has the least best-case error (the thesis' optimum, a well-oriented
  // triangle), 4 ||pi|| |[pi]| the least worst case, by a factor growing like cond [pi]
  // (12 at cond 10, 485 at cond 100).
  for (double c : {0.1, 0.01}) {
    const Quadratic pi{1, 0, c};
    const Sym2 any = shape_w1p_p1_any_orientation(pi);
    const Sym2 thesis = std::sqrt(any.det() / shape_w1p_p1(pi).det()) * shape_w1p_p1(pi);
    const auto [any_lo, any_hi] = error_over_orientations(pi, any);
    const auto [th_lo, th_hi] = error_over_orientations(pi, thesis);
    CHECK(th_lo < any_lo);
    CHECK(any_hi < th_hi);
    CHECK(th_hi / any_hi > 0.5 / c);
    CHECK(any_hi == doctest::Approx(any_lo).epsilon(1e-9));  // definite pi: the same in every orientation
  }
}
