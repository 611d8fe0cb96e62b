#pragma once
// Real roots of low-degree polynomials, used by the P2 shape matrices (shape_lp_p2.cpp).
// Header-only and allocation-free so that the per-vertex cost stays a few hundred ns.
//
// poly_roots_in(c, deg, lo, hi, out): all real roots of sum_i c[i] x^i in [lo, hi] (deg <= 4),
// found by recursive isolation: the roots of the derivative split [lo, hi] into monotone
// pieces, each containing at most one root, found by safeguarded Newton (bisection fallback).
// A critical point where |P| is at rounding level is reported as a (double) root, so that
// tangential roots are not lost to rounding.
#include <algorithm>
#include <cmath>

namespace anisometric::detail {

inline double poly_eval(const double* c, int deg, double x) {
  double v = c[deg];
  for (int i = deg - 1; i >= 0; --i) v = v * x + c[i];
  return v;
}

// value and derivative
inline void poly_eval2(const double* c, int deg, double x, double& v, double& dv) {
  v = c[deg];
  dv = 0;
  for (int i = deg - 1; i >= 0; --i) {
    dv = dv * x + v;
    v = v * x + c[i];
  }
}

// rounding scale of P at x: sum |c_i| |x|^i
inline double poly_scale(const double* c, int deg, double x) {
  const double ax = std::fabs(x);
  double v = std::fabs(c[deg]);
  for (int i = deg - 1; i >= 0; --i) v = v * ax + std::fabs(c[i]);
  return v;
}

// The unique root of P in [a, b] given P(a) P(b) <= 0 and P monotone there.
inline double poly_bracketed_root(const double* c, int deg, double a, double b, double fa) {
  double lo = a, hi = b;  // invariant: sign(P(lo)) == sign(fa)
  // start from the secant (regula falsi) point: on a monotone piece Newton then converges fast
  const double fb = poly_eval(c, deg, b);
  double x = (fa != fb) ? a - fa * (b - a) / (fb - fa) : 0.5 * (a + b);
  if (!(x > a && x < b)) x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    double f, df;
    poly_eval2(c, deg, x, f, df);
    if (std::fabs(f) <= 4e-16 * poly_scale(c, deg, x)) return x;  // rounding level reached
    if ((f > 0) == (fa > 0))
      lo = x;
    else
      hi = x;
    double nx = (df != 0) ? x - f / df : 0.5 * (lo + hi);
    const bool inside = (nx > std::fmin(lo, hi)) && (nx < std::fmax(lo, hi));
    if (!inside) nx = 0.5 * (lo + hi);
    if (std::fabs(nx - x) <= 1e-15 * std::fabs(x) || lo == hi) return nx;
    x = nx;
    if (std::fabs(hi - lo) <= 1e-15 * std::fmax(std::fabs(lo), std::fabs(hi))) return x;
  }
  return x;
}

// All real roots of P = sum_{i<=deg} c[i] x^i in [lo, hi], ascending; returns their number (<= deg).
inline int poly_roots_in(const double* c, int deg, double lo, double hi, double* out) {
  while (deg > 0 && c[deg] == 0) --deg;
  if (deg <= 0) return 0;
  if (deg == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) {
      out[0] = x;
      return 1;
    }
    return 0;
  }
  double dc[4];
  for (int i = 1; i <= deg; ++i) dc[i - 1] = i * c[i];
  double crit[4];
  int nc = 0;
  if (deg == 2) {
    const double x = -dc[0] / dc[1];
    if (x > lo && x < hi) crit[nc++] = x;
  } else {
    nc = poly_roots_in(dc, deg - 1, lo, hi, crit);
  }
  double pts[6];
  int np = 0;
  pts[np++] = lo;
  for (int i = 0; i < nc; ++i)
    if (crit[i] > pts[np - 1] && crit[i] < hi) pts[np++] = crit[i];
  pts[np++] = hi;
  int n = 0;
  double fprev = poly_eval(c, deg, pts[0]);
  if (fprev == 0) out[n++] = pts[0];
  for (int i = 1; i < np; ++i) {
    const double f = poly_eval(c, deg, pts[i]);
    const double a = pts[i - 1], b = pts[i];
    if (f == 0) {
      if (n == 0 || out[n - 1] != b) out[n++] = b;
    } else if (fprev != 0 && (f > 0) != (fprev > 0)) {
      out[n++] = poly_bracketed_root(c, deg, a, b, fprev);
    } else if (i < np - 1 && std::fabs(f) <= 1e-13 * poly_scale(c, deg, b)) {
      // an extremum touching zero up to rounding: a double root
      if (n == 0 || out[n - 1] != b) out[n++] = b;
    }
    fprev = f;
    if (n >= deg) break;
  }
  return n;
}

// The largest (rightmost = true) or smallest root of P in [lo, hi], with the same isolation and
// double-root rule as poly_roots_in, but only the piece holding that root is refined.
inline bool poly_extreme_root(const double* c, int deg, double lo, double hi, bool rightmost, double& root) {
  while (deg > 0 && c[deg] == 0) --deg;
  if (deg <= 2) {
    double r[2];
    const int n = poly_roots_in(c, deg, lo, hi, r);
    if (n == 0) return false;
    root = rightmost ? r[n - 1] : r[0];
    return true;
  }
  double dc[4];
  for (int i = 1; i <= deg; ++i) dc[i - 1] = i * c[i];
  double crit[4];
  const int nc = poly_roots_in(dc, deg - 1, lo, hi, crit);
  double pts[6];
  int np = 0;
  pts[np++] = lo;
  for (int i = 0; i < nc; ++i)
    if (crit[i] > pts[np - 1] && crit[i] < hi) pts[np++] = crit[i];
  pts[np++] = hi;
  double fv[6];
  for (int i = 0; i < np; ++i) fv[i] = poly_eval(c, deg, pts[i]);
  const int first = rightmost ? np - 1 : 0, step = rightmost ? -1 : 1;
  if (fv[first] == 0) {
    root = pts[first];
    return true;
  }
  for (int i = first + step; i >= 0 && i < np; i += step) {
    const int j = i - step;  // the previous breakpoint in the scan
    if (fv[i] == 0) {
      root = pts[i];
      return true;
    }
    if ((fv[i] > 0) != (fv[j] > 0)) {
      const int a = std::min(i, j), b = std::max(i, j);
      root = poly_bracketed_root(c, deg, pts[a], pts[b], fv[a]);
      return true;
    }
    if (i > 0 && i < np - 1 && std::fabs(fv[i]) <= 1e-13 * poly_scale(c, deg, pts[i])) {
      root = pts[i];
      return true;
    }
  }
  return false;
}

// Depressed cubic t^3 + p t + q. Returns 3 (three real roots r[0] >= r[1] >= r[2]) or 1 (one
// real root r[0] and the complex pair u +- i v, v >= 0). Accurate differences are provided
// separately by the callers through the trigonometric / Cardano parametrisations.
struct DepressedCubicRoots {
  int n = 1;
  double r[3] = {0, 0, 0};
  double u = 0, v = 0;  // complex pair (n == 1)
  // n == 3: r_k = m cos(phi_k), phi_k = theta/3 - 2 pi k/3; exact differences from
  // r_i - r_j = -2 m sin((phi_i + phi_j)/2) sin((phi_i - phi_j)/2).
  double m = 0, phi[3] = {0, 0, 0};
  double diff(int i, int j) const {
    return -2 * m * std::sin(0.5 * (phi[i] + phi[j])) * std::sin(0.5 * (phi[i] - phi[j]));
  }
};

inline DepressedCubicRoots solve_depressed_cubic(double p, double q) {
  DepressedCubicRoots s;
  const double p3 = p / 3, q2 = q / 2;
  const double delta = q2 * q2 + p3 * p3 * p3;
  if (delta < 0) {  // three distinct real roots (p < 0): trigonometric form
    s.n = 3;
    const double sq = std::sqrt(-p3);
    s.m = 2 * sq;
    const double arg = std::clamp(-q2 / (sq * sq * sq), -1.0, 1.0);
    const double theta = std::acos(arg);
    for (int k = 0; k < 3; ++k) {
      s.phi[k] = theta / 3 - 2 * M_PI * k / 3;
      s.r[k] = s.m * std::cos(s.phi[k]);
    }
    return s;
  }
  // one real root and a complex pair (or a multiple root): Cardano
  const double sd = std::sqrt(delta);
  const double A = -std::cbrt(q2 + std::copysign(sd, q2));
  const double B = (A != 0) ? -p3 / A : 0.0;
  s.n = 1;
  s.r[0] = A + B;
  s.u = -0.5 * s.r[0];
  // A - B = (A^3 - B^3) / (A^2 + AB + B^2) with |A^3 - B^3| = 2 sqrt(delta): no cancellation
  const double den = A * A + A * B + B * B;
  s.v = (den > 0) ? std::sqrt(3.0) * sd / den : 0.0;
  return s;
}

}  // namespace anisometric::detail
