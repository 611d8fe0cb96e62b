// Shape matrices for P1 (L^p and W^{1,p}) and P2 (W^{1,p}), and the anisotropy cap.
// The L^p P2 shape matrices live in shape_lp_p2.cpp.
#include "anisometric/shape_matrix.hpp"

#include <algorithm>
#include <cmath>

namespace anisometric {

// Proposition propEllipseMax, part 1: h_pi = |[pi]|.
Sym2 shape_lp_p1(const Quadratic& pi) { return abs(pi.matrix()); }

// Eq. family2: eigenvalues max(|lambda_i|, alpha).
Sym2 shape_lp_p1(const Quadratic& pi, double alpha) {
  return spectral_map(pi.matrix(), [alpha](double l) { return std::fmax(std::fabs(l), alpha); });
}

// Eq. defMP1: M_2(pi) = 4 [pi]^2.
Sym2 shape_w1p_p1(const Quadratic& pi) { return 4.0 * square(pi.matrix()); }

// 4 ||[pi]|| |[pi]|: a unit triangle of it has a gradient error of order 1 in every orientation.
Sym2 shape_w1p_p1_any_orientation(const Quadratic& pi) {
  const Sym2 a = abs(pi.matrix());
  return (4.0 * eigen(a).l1) * a;
}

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

}  // namespace anisometric
