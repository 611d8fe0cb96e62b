#pragma once
// Internals of the P3 (m = 4) shape matrices (shape_p3.cpp), exposed for tests and benches:
// the largest ellipse {z^T H z <= 1} inside the sublevel set {|P| <= 1} of an even binary form P
// of degree 2n (n = 2: the quartic pi, L^p; n = 3: the sextic |grad pi|^2, W^{1,p}), with the
// floor H >= ratio * mu Id (mu: the largest inscribed disc is {mu |z|^2 <= 1}).
// Throws std::invalid_argument on non-finite coefficients, n not in {2, 3}, ratio not in (0, 1].
#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::detail {

// P(x, y) = sum_{i=0..deg} q[i] x^(deg-i) y^i (plain coefficients), deg <= 6.
struct EvenForm {
  int deg = 4;
  double q[7] = {0, 0, 0, 0, 0, 0, 0};
  double operator()(double x, double y) const;
  EvenForm compose(const Mat2& m) const;  // P o m
};

inline double EvenForm::operator()(double x, double y) const {
  // homogeneous Horner: v_i = v_(i-1) x + q_i y^i = sum_(j <= i) q_j x^(i-j) y^j (unrolled for
  // the quartic and the sextic: the same operations in the same order as the loop)
  if (deg == 4 || deg == 6) {
    const double y2 = y * y, y3 = y2 * y, y4 = y3 * y;
    const double v = (((q[0] * x + q[1] * y) * x + q[2] * y2) * x + q[3] * y3) * x + q[4] * y4;
    if (deg == 4) return v;
    const double y5 = y4 * y, y6 = y5 * y;
    return (v * x + q[5] * y5) * x + q[6] * y6;
  }
  double v = q[0], yp = 1;
  for (int i = 1; i <= deg; ++i) {
    yp *= y;
    v = v * x + q[i] * yp;
  }
  return v;
}

// max_{|z| = 1} |P(z)| and a direction (x, y) where it is reached (exact to rounding).
struct CircleMax {
  double value = 0, x = 1, y = 0;
};
CircleMax max_abs_on_circle(const EvenForm& f);
// The same value for a quartic (deg 4) in closed form (a trust-region problem on the circle).
double max_abs_quartic_on_circle(const EvenForm& f);

struct EllipseResult {
  Sym2 h;         // the optimal H (0 for P = 0)
  double mu = 0;  // (max_{|z|=1} |P|)^(1/n)
  double t = 0;   // log of the aspect ratio: cond(H) = e^(2t)
};
// rotate_to_max = false skips the rotation of the canonical frame (the maximum of |P| on the
// circle at e_x): for forms whose zero coefficients must stay exact.
EllipseResult max_ellipse_in_sublevel(const EvenForm& P, int n, double ratio, bool rotate_to_max = true);

EvenForm as_form(const Quartic& pi);          // pi in plain coefficients (degree 4)
EvenForm gradient_square(const Quartic& pi);  // |grad pi|^2 (degree 6)

}  // namespace anisometric::detail
