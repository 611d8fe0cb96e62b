// Shape matrices for P1 (L^p and W^{1,p}) and P2 (W^{1,p}), and the anisotropy cap.
// The L^p P2 shape matrices live in shape_lp_p2.cpp.
#include "anisometric/shape_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "anisometric/real_roots.hpp"

namespace anisometric {

// Proposition propEllipseMax, part 1: h_pi = |[pi]|.
Sym2 shape_lp_p1(const Quadratic& pi) { return abs(pi.matrix()); }

// Eq. family2: eigenvalues max(|lambda_i|, alpha).
Sym2 shape_lp_p1(const Quadratic& pi, double alpha) {
  return spectral_map(pi.matrix(), [alpha](double l) { return std::fmax(std::fabs(l), alpha); });
}

// Eq. defMP1: M_2(pi) = 4 [pi]^2.
Sym2 shape_w1p_p1(const Quadratic& pi) { return 4.0 * square(pi.matrix()); }

// Eq. defMP2: M_3(pi) = sqrt([d_x pi]^2 + [d_y pi]^2)
//           = 3 sqrt([[a^2+2b^2+c^2, ab+2bc+cd], [ab+2bc+cd, b^2+2c^2+d^2]]).
Sym2 shape_w1p_p2(const Cubic& pi) {
  const double a = pi.a, b = pi.b, c = pi.c, d = pi.d;
  const Sym2 s{a * a + 2 * b * b + c * c, a * b + 2 * b * c + c * d, b * b + 2 * c * c + d * d};
  return 3.0 * sqrt_psd(s);
}

// Eq. defMAlpha: raise the small eigenvalue to at least l / alpha^2.
Sym2 cap_anisotropy(const Sym2& m, double alpha) {
  const Eigen2 e = eigen(m);
  const double floor = e.l1 / (alpha * alpha);
  if (e.l2 >= floor) return m;
  return from_eigen(e.l1, floor, e.cs, e.sn);
}

// max over the unit circle of |pi(z)|: at a maximum grad pi(z) is parallel to z, i.e.
// x pi_y - y pi_x = 3 [b x^3 + (2c - a) x^2 y + (d - 2b) x y^2 - c y^3] = 0, a cubic in t = y/x.
// Its real roots (closed form, real_roots.hpp) plus the two axes are the candidates; the
// value is insensitive to first-order errors in a root (critical point), so this is exact.
double largest_inscribed_disc(const Cubic& pi) {
  auto on_circle = [&](double x, double y) {
    const double r = std::hypot(x, y);
    return std::fabs(pi(x / r, y / r));
  };
  double best = std::fmax(std::fabs(pi.a), std::fabs(pi.d));  // directions (1,0), (0,1)
  double roots[3];
  const int n = real_roots_cubic(-pi.c, pi.d - 2 * pi.b, 2 * pi.c - pi.a, pi.b, roots);
  for (int i = 0; i < n; ++i) best = std::fmax(best, on_circle(1.0, roots[i]));
  return std::cbrt(best * best);
}

}  // namespace anisometric
