#pragma once
// Homogeneous polynomials pi_z = d^m f(z) / m! of degree m = 2 (P1) and m = 3 (P2).
// Taylor convention (thesis eq. dmfHmW1P, spec "Notation"):
//   pi(x, y) = sum_{i=0..m} (d^m f / dx^(m-i) dy^i) x^(m-i) y^i / ((m-i)! i!).
#include <array>
#include <span>

#include "anisometric/sym2.hpp"

namespace anisometric {

// pi = a x^2 + 2 b xy + c y^2; [pi] = [[a, b], [b, c]] = Hessian / 2.
struct Quadratic {
  double a = 0, b = 0, c = 0;
  static constexpr Quadratic from_derivatives(double fxx, double fxy, double fyy) {
    return {fxx / 2, fxy / 2, fyy / 2};
  }
  constexpr double operator()(double x, double y) const { return a * x * x + 2 * b * x * y + c * y * y; }
  constexpr Sym2 matrix() const { return {a, b, c}; }
  constexpr double det() const { return a * c - b * b; }
};

// pi = a x^3 + 3 b x^2 y + 3 c x y^2 + d y^3  (a = f_xxx/6, b = f_xxy/6, c = f_xyy/6, d = f_yyy/6).
struct Cubic {
  double a = 0, b = 0, c = 0, d = 0;
  static constexpr Cubic from_derivatives(double fxxx, double fxxy, double fxyy, double fyyy) {
    return {fxxx / 6, fxxy / 6, fxyy / 6, fyyy / 6};
  }
  constexpr double operator()(double x, double y) const {
    return a * x * x * x + 3 * b * x * x * y + 3 * c * x * y * y + d * y * y * y;
  }
  // disc = 27 (4 (ac - b^2)(bd - c^2) - (ad - bc)^2): the thesis' discriminant of the plain
  // coefficients (a, 3b, 3c, d). disc(x^3 - 3xy^2) = 108, disc(x^3 + 3xy^2) = -108.
  constexpr double disc() const {
    const double p = a * c - b * b, q = b * d - c * c, r = a * d - b * c;
    return 27 * (4 * p * q - r * r);
  }
  // [d_x pi] and [d_y pi] as quadratic forms: d_x pi = 3 (a x^2 + 2 b xy + c y^2),
  // d_y pi = 3 (b x^2 + 2 c xy + d y^2).
  constexpr Sym2 dx_matrix() const { return {3 * a, 3 * b, 3 * c}; }
  constexpr Sym2 dy_matrix() const { return {3 * b, 3 * c, 3 * d}; }
  // pi o phi for a linear change of variables phi.
  Cubic compose(const Mat2& phi) const;
};

inline Cubic Cubic::compose(const Mat2& phi) const {
  // (pi o phi)(x, y) = pi(p x + q y, r x + s y); expand the symmetric tensor.
  const double p = phi.m00, q = phi.m01, r = phi.m10, s = phi.m11;
  // pi(u, v) = a u^3 + 3b u^2 v + 3c u v^2 + d v^3 is the symmetric 3-tensor T with
  // T_uuu = a, T_uuv = b, T_uvv = c, T_vvv = d. The new tensor entries are contractions.
  auto T = [&](double u1, double v1, double u2, double v2, double u3, double v3) {
    // sum over indices of T_{ijk} w1_i w2_j w3_k
    const double w1[2] = {u1, v1}, w2[2] = {u2, v2}, w3[2] = {u3, v3};
    const double t[2][2][2] = {{{a, b}, {b, c}}, {{b, c}, {c, d}}};
    double sum = 0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) sum += t[i][j][k] * w1[i] * w2[j] * w3[k];
    return sum;
  };
  // columns of phi: e_x -> (p, r), e_y -> (q, s)
  return {T(p, r, p, r, p, r), T(p, r, p, r, q, s), T(p, r, q, s, q, s), T(q, s, q, s, q, s)};
}

inline Quadratic compose(const Quadratic& pi, const Mat2& phi) {
  const Sym2 h = congruence(pi.matrix(), phi);
  return {h.a, h.b, h.c};
}

}  // namespace anisometric
