#pragma once
// Homogeneous polynomials pi_z = d^m f(z) / m! of degree m = 2 (P1), m = 3 (P2) and m = 4 (P3).
// Taylor convention (thesis eq. dmfHmW1P):
//   pi(x, y) = sum_{i=0..m} (d^m f / dx^(m-i) dy^i) x^(m-i) y^i / ((m-i)! i!).
// Inputs: the coefficients (or the m-th derivatives). Throws nothing.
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

// pi = a x^4 + 4 b x^3 y + 6 c x^2 y^2 + 4 d x y^3 + e y^4 (a = f_xxxx/24, b = f_xxxy/24,
// c = f_xxyy/24, d = f_xyyy/24, e = f_yyyy/24): the form of the thesis' section secOptAniso5.
struct Quartic {
  double a = 0, b = 0, c = 0, d = 0, e = 0;
  static constexpr Quartic from_derivatives(double fxxxx, double fxxxy, double fxxyy, double fxyyy, double fyyyy) {
    return {fxxxx / 24, fxxxy / 24, fxxyy / 24, fxyyy / 24, fyyyy / 24};
  }
  constexpr double operator()(double x, double y) const {
    const double x2 = x * x, y2 = y * y;
    return a * x2 * x2 + 4 * b * x2 * x * y + 6 * c * x2 * y2 + 4 * d * x * y2 * y + e * y2 * y2;
  }
  // The generators of the invariants (section secOptAniso5): I(pi o phi) = det(phi)^4 I(pi),
  // J(pi o phi) = det(phi)^6 J(pi); K_4(pi) is equivalent to (|I|^3 + J^2)^(1/6).
  constexpr double invariant_i() const { return a * e - 4 * b * d + 3 * c * c; }
  constexpr double invariant_j() const {
    return a * (c * e - d * d) - b * (b * e - c * d) + c * (b * d - c * c);
  }
  // d_x pi = 4 (a x^3 + 3b x^2 y + 3c x y^2 + d y^3), d_y pi = 4 (b x^3 + 3c x^2 y + 3d x y^2 + e y^3).
  constexpr Cubic dx() const { return {4 * a, 4 * b, 4 * c, 4 * d}; }
  constexpr Cubic dy() const { return {4 * b, 4 * c, 4 * d, 4 * e}; }
  // pi o phi for a linear change of variables phi.
  Quartic compose(const Mat2& phi) const;
};

inline Quartic Quartic::compose(const Mat2& phi) const {
  // pi is the symmetric 4-tensor T with T_{uuuu} = a, T_{uuuv} = b, T_{uuvv} = c, T_{uvvv} = d,
  // T_{vvvv} = e (the entry depends on the number of v indices); the new entries are
  // contractions with the columns p = (m00, m10), q = (m01, m11) of phi.
  const double t[5] = {a, b, c, d, e};
  const double col[2][2] = {{phi.m00, phi.m10}, {phi.m01, phi.m11}};
  auto entry = [&](int nq) {  // T(p, .., p, q, .., q) with nq copies of q
    double sum = 0;
    for (int mask = 0; mask < 16; ++mask) {
      double w = 1;
      int nv = 0;
      for (int k = 0; k < 4; ++k) {
        const int bit = (mask >> k) & 1;
        w *= col[k < 4 - nq ? 0 : 1][bit];
        nv += bit;
      }
      sum += t[nv] * w;
    }
    return sum;
  };
  return {entry(0), entry(1), entry(2), entry(3), entry(4)};
}

inline Quadratic compose(const Quadratic& pi, const Mat2& phi) {
  const Sym2 h = congruence(pi.matrix(), phi);
  return {h.a, h.b, h.c};
}

}  // namespace anisometric
