#pragma once
// Truncated bivariate Taylor arithmetic ("jets"): exact derivatives up to total order N <= 3
// of any function written once as a template f(T x, T y).
//
// A Jet<N> at a point z0 stores the Taylor coefficients t_ij of
//   f(z0 + (dx, dy)) = sum_{i+j <= N} t_ij dx^i dy^j + O(|d|^(N+1)),
// so d^(i+j) f / dx^i dy^j (z0) = i! j! t_ij. Arithmetic is the truncated Cauchy product;
// an elementary function g is applied by composing its univariate Taylor polynomial at the
// value a0 with the nilpotent part h = a - a0:  g(a) = sum_k g^(k)(a0)/k! h^k  (k <= N).
// The results are exact up to rounding (no step size, unlike finite differences).
// Inputs: a template f(T x, T y) and a point. Throws nothing of its own.
#include <array>
#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

#include "anisometric/smooth_function.hpp"

namespace anisometric {

template <int N>
struct Jet {
  static_assert(N >= 0 && N <= 3, "Jet<N>: orders 0..3 are supported");
  static constexpr int size = (N + 1) * (N + 2) / 2;
  // Graded index of the coefficient of dx^i dy^j (degree d = i + j stored at d(d+1)/2 + j).
  static constexpr int index(int i, int j) { return (i + j) * (i + j + 1) / 2 + j; }

  std::array<double, size> c{};

  constexpr Jet() = default;
  constexpr Jet(double v) { c[0] = v; }  // NOLINT: constants mix freely with jets

  static constexpr Jet constant(double v) { return Jet(v); }
  // The coordinate functions x and y at the point (x0, y0).
  static constexpr Jet variable_x(double x0) {
    Jet r(x0);
    if constexpr (N >= 1) r.c[index(1, 0)] = 1;
    return r;
  }
  static constexpr Jet variable_y(double y0) {
    Jet r(y0);
    if constexpr (N >= 1) r.c[index(0, 1)] = 1;
    return r;
  }

  constexpr double value() const { return c[0]; }
  constexpr double coefficient(int i, int j) const { return c[index(i, j)]; }
  // d^(i+j) f / dx^i dy^j at the base point (i + j <= N).
  constexpr double derivative(int i, int j) const {
    constexpr double fact[4] = {1, 1, 2, 6};
    return c[index(i, j)] * fact[i] * fact[j];
  }

  // ---- arithmetic -------------------------------------------------------------------
  friend constexpr Jet operator+(const Jet& a) { return a; }
  friend constexpr Jet operator-(const Jet& a) {
    Jet r;
    for (int k = 0; k < size; ++k) r.c[k] = -a.c[k];
    return r;
  }
  friend constexpr Jet operator+(const Jet& a, const Jet& b) {
    Jet r;
    for (int k = 0; k < size; ++k) r.c[k] = a.c[k] + b.c[k];
    return r;
  }
  friend constexpr Jet operator-(const Jet& a, const Jet& b) {
    Jet r;
    for (int k = 0; k < size; ++k) r.c[k] = a.c[k] - b.c[k];
    return r;
  }
  friend constexpr Jet operator+(const Jet& a, double s) {
    Jet r = a;
    r.c[0] += s;
    return r;
  }
  friend constexpr Jet operator+(double s, const Jet& a) { return a + s; }
  friend constexpr Jet operator-(const Jet& a, double s) {
    Jet r = a;
    r.c[0] -= s;
    return r;
  }
  friend constexpr Jet operator-(double s, const Jet& a) {
    Jet r = -a;
    r.c[0] += s;
    return r;
  }
  friend constexpr Jet operator*(const Jet& a, double s) {
    Jet r;
    for (int k = 0; k < size; ++k) r.c[k] = a.c[k] * s;
    return r;
  }
  friend constexpr Jet operator*(double s, const Jet& a) { return a * s; }
  friend constexpr Jet operator/(const Jet& a, double s) { return a * (1.0 / s); }
  // Truncated Cauchy product: (ab)_{ij} = sum_{p<=i, q<=j} a_{pq} b_{i-p, j-q}.
  friend constexpr Jet operator*(const Jet& a, const Jet& b) {
    Jet r;
    for (int d = 0; d <= N; ++d)
      for (int j = 0; j <= d; ++j) {
        const int i = d - j;
        double s = 0;
        for (int p = 0; p <= i; ++p)
          for (int q = 0; q <= j; ++q) s += a.c[index(p, q)] * b.c[index(i - p, j - q)];
        r.c[index(i, j)] = s;
      }
    return r;
  }
  friend Jet operator/(const Jet& a, const Jet& b) { return a * reciprocal(b); }
  friend Jet operator/(double s, const Jet& b) { return s * reciprocal(b); }
  Jet& operator+=(const Jet& b) { return *this = *this + b; }
  Jet& operator-=(const Jet& b) { return *this = *this - b; }
  Jet& operator*=(const Jet& b) { return *this = *this * b; }
  Jet& operator/=(const Jet& b) { return *this = *this / b; }
  Jet& operator+=(double s) { return *this = *this + s; }
  Jet& operator-=(double s) { return *this = *this - s; }
  Jet& operator*=(double s) { return *this = *this * s; }
  Jet& operator/=(double s) { return *this = *this / s; }

  // Comparisons look at the value only (for branches such as abs, max, piecewise functions).
  friend constexpr bool operator<(const Jet& a, const Jet& b) { return a.c[0] < b.c[0]; }
  friend constexpr bool operator>(const Jet& a, const Jet& b) { return a.c[0] > b.c[0]; }
  friend constexpr bool operator<=(const Jet& a, const Jet& b) { return a.c[0] <= b.c[0]; }
  friend constexpr bool operator>=(const Jet& a, const Jet& b) { return a.c[0] >= b.c[0]; }

  // g(a) from g's Taylor coefficients g[k] = g^(k)(a0) / k! at a0 = a.value() (Horner in h).
  static constexpr Jet compose(const Jet& a, const std::array<double, 4>& g) {
    if constexpr (N == 0) {
      return Jet(g[0]);
    } else {
      Jet h = a;
      h.c[0] = 0;
      Jet r = h * g[N];
      r.c[0] += g[N - 1];
      for (int k = N - 2; k >= 0; --k) {
        r = r * h;
        r.c[0] += g[k];
      }
      return r;
    }
  }

  friend Jet reciprocal(const Jet& b) {
    const double i = 1.0 / b.c[0];
    return compose(b, {i, -i * i, i * i * i, -i * i * i * i});
  }
};

// ---- elementary functions (found by ADL; write `using std::sin;` in generic code) -------
template <int N>
Jet<N> exp(const Jet<N>& a) {
  const double e = std::exp(a.value());
  return Jet<N>::compose(a, {e, e, e / 2, e / 6});
}
template <int N>
Jet<N> log(const Jet<N>& a) {
  const double i = 1.0 / a.value();
  return Jet<N>::compose(a, {std::log(a.value()), i, -i * i / 2, i * i * i / 3});
}
template <int N>
Jet<N> sqrt(const Jet<N>& a) {
  const double s = std::sqrt(a.value()), i = 1.0 / s;
  return Jet<N>::compose(a, {s, i / 2, -i * i * i / 8, i * i * i * i * i / 16});
}
template <int N>
Jet<N> cbrt(const Jet<N>& a) {
  const double s = std::cbrt(a.value()), i = 1.0 / a.value();
  return Jet<N>::compose(a, {s, s * i / 3, -s * i * i / 9, 5 * s * i * i * i / 81});
}
template <int N>
Jet<N> sin(const Jet<N>& a) {
  const double s = std::sin(a.value()), c = std::cos(a.value());
  return Jet<N>::compose(a, {s, c, -s / 2, -c / 6});
}
template <int N>
Jet<N> cos(const Jet<N>& a) {
  const double s = std::sin(a.value()), c = std::cos(a.value());
  return Jet<N>::compose(a, {c, -s, -c / 2, s / 6});
}
template <int N>
Jet<N> tan(const Jet<N>& a) {
  const double t = std::tan(a.value()), q = 1 + t * t;
  return Jet<N>::compose(a, {t, q, t * q, q * (1 + 3 * t * t) / 3});
}
template <int N>
Jet<N> sinh(const Jet<N>& a) {
  const double s = std::sinh(a.value()), c = std::cosh(a.value());
  return Jet<N>::compose(a, {s, c, s / 2, c / 6});
}
template <int N>
Jet<N> cosh(const Jet<N>& a) {
  const double s = std::sinh(a.value()), c = std::cosh(a.value());
  return Jet<N>::compose(a, {c, s, c / 2, s / 6});
}
template <int N>
Jet<N> tanh(const Jet<N>& a) {
  const double t = std::tanh(a.value()), q = 1 - t * t;
  return Jet<N>::compose(a, {t, q, -t * q, q * (3 * t * t - 1) / 3});
}
template <int N>
Jet<N> atan(const Jet<N>& a) {
  const double v = a.value(), i = 1.0 / (1 + v * v);
  return Jet<N>::compose(a, {std::atan(v), i, -v * i * i, (3 * v * v - 1) * i * i * i / 3});
}
template <int N>
Jet<N> asin(const Jet<N>& a) {
  const double v = a.value(), r = 1.0 / std::sqrt(1 - v * v), r3 = r * r * r;
  return Jet<N>::compose(a, {std::asin(v), r, v * r3 / 2, (1 + 2 * v * v) * r3 * r * r / 6});
}
template <int N>
Jet<N> acos(const Jet<N>& a) {
  const double v = a.value(), r = 1.0 / std::sqrt(1 - v * v), r3 = r * r * r;
  return Jet<N>::compose(a, {std::acos(v), -r, -v * r3 / 2, -(1 + 2 * v * v) * r3 * r * r / 6});
}
template <int N>
Jet<N> asinh(const Jet<N>& a) {
  const double v = a.value(), r = 1.0 / std::sqrt(1 + v * v), r3 = r * r * r;
  return Jet<N>::compose(a, {std::asinh(v), r, -v * r3 / 2, (2 * v * v - 1) * r3 * r * r / 6});
}
template <int N>
Jet<N> acosh(const Jet<N>& a) {
  const double v = a.value(), r = 1.0 / std::sqrt(v * v - 1), r3 = r * r * r;
  return Jet<N>::compose(a, {std::acosh(v), r, -v * r3 / 2, (2 * v * v + 1) * r3 * r * r / 6});
}
template <int N>
Jet<N> atanh(const Jet<N>& a) {
  const double v = a.value(), i = 1.0 / (1 - v * v);
  return Jet<N>::compose(a, {std::atanh(v), i, v * i * i, (1 + 3 * v * v) * i * i * i / 3});
}
template <int N>
Jet<N> abs(const Jet<N>& a) {
  return a.value() < 0 ? -a : a;
}
template <int N>
Jet<N> fabs(const Jet<N>& a) {
  return abs(a);
}
// Integer power by repeated squaring: exact for polynomials even where a0 = 0.
template <int N>
Jet<N> pow(const Jet<N>& a, int n) {
  if (n < 0) return reciprocal(pow(a, -n));
  Jet<N> r(1.0), b = a;
  for (unsigned k = static_cast<unsigned>(n); k; k >>= 1) {
    if (k & 1u) r = r * b;
    if (k > 1) b = b * b;
  }
  return r;
}
template <int N>
Jet<N> pow(const Jet<N>& a, double p) {
  if (p == std::nearbyint(p) && std::fabs(p) <= 1024) return pow(a, static_cast<int>(p));
  if (p == 0.5) return sqrt(a);
  const double v = a.value(), v0 = std::pow(v, p), i = 1.0 / v;
  return Jet<N>::compose(a, {v0, p * v0 * i, p * (p - 1) / 2 * v0 * i * i, p * (p - 1) * (p - 2) / 6 * v0 * i * i * i});
}
template <int N>
Jet<N> pow(const Jet<N>& a, const Jet<N>& b) {
  return exp(b * log(a));
}
template <int N>
Jet<N> pow(double s, const Jet<N>& b) {
  return exp(b * std::log(s));
}
// atan2(y, x): the derivatives of atan(y/x) (or of -atan(x/y), whichever is better
// conditioned) with the value of the two-argument arctangent.
template <int N>
Jet<N> atan2(const Jet<N>& y, const Jet<N>& x) {
  Jet<N> r = std::fabs(x.value()) >= std::fabs(y.value()) ? atan(y / x) : -atan(x / y);
  r.c[0] = std::atan2(y.value(), x.value());
  return r;
}
template <int N>
Jet<N> hypot(const Jet<N>& x, const Jet<N>& y) {
  return sqrt(x * x + y * y);
}

// Fill Taylor3 from a jet of order N (derivatives above N stay zero).
template <int N>
Taylor3 to_taylor3(const Jet<N>& j) {
  Taylor3 t;
  t.f = j.value();
  if constexpr (N >= 1) t.d1 = {j.derivative(1, 0), j.derivative(0, 1)};
  if constexpr (N >= 2) t.d2 = {j.derivative(2, 0), j.derivative(1, 1), j.derivative(0, 2)};
  if constexpr (N >= 3) t.d3 = {j.derivative(3, 0), j.derivative(2, 1), j.derivative(1, 2), j.derivative(0, 3)};
  return t;
}

// A SmoothFunction from a generic callable f(T x, T y) (T = Jet<N>); the derivatives are
// exact to rounding. taylor(x, y, order) evaluates with the smallest jet that carries
// `order` derivatives and that f accepts (Jet<3> is always used as the fallback).
template <class F>
class AnalyticFunction : public SmoothFunction {
 public:
  explicit AnalyticFunction(F f) : f_(std::move(f)) {}

  template <int N>
  Jet<N> jet(double x, double y) const {
    return Jet<N>(f_(Jet<N>::variable_x(x), Jet<N>::variable_y(y)));
  }

  Taylor3 taylor(double x, double y, int order) const override {
    switch (order <= 0 ? 0 : order) {
      case 0: return eval<0>(x, y);
      case 1: return eval<1>(x, y);
      case 2: return eval<2>(x, y);
      default: return eval<3>(x, y);
    }
  }

  const F& callable() const { return f_; }

 private:
  template <int N>
  Taylor3 eval(double x, double y) const {
    if constexpr (std::is_invocable_v<const F&, Jet<N>, Jet<N>>)
      return to_taylor3(jet<N>(x, y));
    else
      return to_taylor3(jet<3>(x, y));
  }
  F f_;
};

template <class F>
std::unique_ptr<SmoothFunction> make_analytic(F f) {
  return std::make_unique<AnalyticFunction<F>>(std::move(f));
}

}  // namespace anisometric
