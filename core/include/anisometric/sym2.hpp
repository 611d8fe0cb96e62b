#pragma once
// Symmetric 2x2 matrices [[a, b], [b, c]] with closed-form spectral calculus.
// Metrics, shape matrices and quadratic forms are all of this type; the closed forms
// keep per-vertex metric computation branch-light and allocation-free.
// Inputs: the three coefficients. Throws nothing (functions of a matrix assume SPD where they say
// so).
#include <array>
#include <cmath>

namespace anisometric {

struct Vec2 {
  double x = 0, y = 0;
};

struct Sym2 {
  double a = 0, b = 0, c = 0;  // [[a, b], [b, c]]

  static constexpr Sym2 identity(double s = 1.0) { return {s, 0.0, s}; }
  constexpr double det() const { return a * c - b * b; }
  constexpr double trace() const { return a + c; }
  constexpr double quad(double x, double y) const { return a * x * x + 2 * b * x * y + c * y * y; }
  constexpr double quad(Vec2 z) const { return quad(z.x, z.y); }
  bool finite() const { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

  friend constexpr Sym2 operator+(Sym2 p, Sym2 q) { return {p.a + q.a, p.b + q.b, p.c + q.c}; }
  friend constexpr Sym2 operator-(Sym2 p, Sym2 q) { return {p.a - q.a, p.b - q.b, p.c - q.c}; }
  friend constexpr Sym2 operator*(double s, Sym2 p) { return {s * p.a, s * p.b, s * p.c}; }
};

// A general 2x2 matrix [[m00, m01], [m10, m11]], used for linear changes of variables phi.
struct Mat2 {
  double m00 = 1, m01 = 0, m10 = 0, m11 = 1;
  constexpr double det() const { return m00 * m11 - m01 * m10; }
  constexpr Vec2 apply(Vec2 z) const { return {m00 * z.x + m01 * z.y, m10 * z.x + m11 * z.y}; }
  constexpr Mat2 transpose() const { return {m00, m10, m01, m11}; }
  Mat2 inverse() const {
    const double d = det();
    return {m11 / d, -m01 / d, -m10 / d, m00 / d};
  }
  static Mat2 rotation(double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c, -s, s, c};
  }
  friend constexpr Mat2 operator*(Mat2 p, Mat2 q) {
    return {p.m00 * q.m00 + p.m01 * q.m10, p.m00 * q.m01 + p.m01 * q.m11,
            p.m10 * q.m00 + p.m11 * q.m10, p.m10 * q.m01 + p.m11 * q.m11};
  }
};

// phi^T H phi (the pull-back of the quadratic form H by phi).
constexpr Sym2 congruence(const Sym2& h, const Mat2& phi) {
  // H phi
  const double p00 = h.a * phi.m00 + h.b * phi.m10, p01 = h.a * phi.m01 + h.b * phi.m11;
  const double p10 = h.b * phi.m00 + h.c * phi.m10, p11 = h.b * phi.m01 + h.c * phi.m11;
  return {phi.m00 * p00 + phi.m10 * p10, phi.m00 * p01 + phi.m10 * p11, phi.m01 * p01 + phi.m11 * p11};
}

// Spectral decomposition H = R(theta) diag(l1, l2) R(theta)^T, l1 >= l2, with the first
// eigenvector (cos theta, sin theta).
struct Eigen2 {
  double l1 = 0, l2 = 0;  // l1 >= l2
  double cs = 1, sn = 0;  // unit eigenvector of l1
};

namespace detail {
// Eigen-decomposition given the radius r = |((a - c)/2, b)| (however it was computed).
inline Eigen2 eigen_with_radius(const Sym2& h, double r) {
  const double half_diff = 0.5 * (h.a - h.c);
  const double mean = 0.5 * (h.a + h.c);
  Eigen2 e;
  e.l1 = mean + r;
  e.l2 = mean - r;
  if (r == 0.0) return e;  // multiple of identity: any basis
  // eigenvector of l1: angle theta with tan(2 theta) = 2b / (a - c)
  const double cos2 = half_diff / r, sin2 = h.b / r;
  // half-angle formulas, stable for both signs of cos2
  if (cos2 >= 0) {
    e.cs = std::sqrt(0.5 * (1 + cos2));
    e.sn = sin2 / (2 * e.cs);
  } else {
    e.sn = std::copysign(std::sqrt(0.5 * (1 - cos2)), sin2);
    e.cs = sin2 / (2 * e.sn);
  }
  return e;
}
}  // namespace detail

inline Eigen2 eigen(const Sym2& h) { return detail::eigen_with_radius(h, std::hypot(0.5 * (h.a - h.c), h.b)); }

// R diag(l1, l2) R^T for the eigenvector (cs, sn) of l1.
constexpr Sym2 from_eigen(double l1, double l2, double cs, double sn) {
  return {l1 * cs * cs + l2 * sn * sn, (l1 - l2) * cs * sn, l1 * sn * sn + l2 * cs * cs};
}

// Apply a scalar function to the eigenvalues.
template <class F>
Sym2 spectral_map(const Sym2& h, F&& f) {
  const Eigen2 e = eigen(h);
  return from_eigen(f(e.l1), f(e.l2), e.cs, e.sn);
}

inline Sym2 abs(const Sym2& h) {
  return spectral_map(h, [](double l) { return std::fabs(l); });
}

// Square root of a positive semi-definite matrix, closed form:
// sqrt(H) = (H + sqrt(det H) Id) / sqrt(trace H + 2 sqrt(det H)).
inline Sym2 sqrt_psd(const Sym2& h) {
  const double s = std::sqrt(std::fmax(h.det(), 0.0));
  const double t = std::sqrt(std::fmax(h.trace() + 2 * s, 0.0));
  if (t == 0.0) return {};
  return {(h.a + s) / t, h.b / t, (h.c + s) / t};
}

constexpr Sym2 square(const Sym2& h) {
  return {h.a * h.a + h.b * h.b, h.b * (h.a + h.c), h.b * h.b + h.c * h.c};
}

}  // namespace anisometric
