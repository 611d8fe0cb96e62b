#pragma once
// Real roots of low-degree polynomials, used by the P2 shape matrices (shape_lp_p2.cpp).
// Header-only and allocation-free so that the per-vertex cost stays a few hundred ns.
//
// poly_roots_in(c, deg, lo, hi, out): all real roots of sum_i c[i] x^i in [lo, hi] (deg <= 4),
// found by recursive isolation: the roots of the derivative split [lo, hi] into monotone
// pieces, each containing at most one root, found by safeguarded Newton (bisection fallback).
// A critical point where |P| is at rounding level is reported as a (double) root, so that
// tangential roots are not lost to rounding.
// Inputs: polynomial coefficients and an interval. Throws nothing.
#include <algorithm>
#include <cmath>

namespace anisometric::detail {

// Fixed-degree kernels (unrolled by the compiler); the runtime-degree entry points dispatch once.
template <int D>
inline double poly_eval_t(const double* c, double x) {
  double v = c[D];
  for (int i = D - 1; i >= 0; --i) v = v * x + c[i];
  return v;
}
template <int D>
inline void poly_eval2_t(const double* c, double x, double& v, double& dv) {
  v = c[D];
  dv = 0;
  for (int i = D - 1; i >= 0; --i) {
    dv = dv * x + v;
    v = v * x + c[i];
  }
}
template <int D>
inline double poly_scale_t(const double* c, double x) {
  const double ax = std::fabs(x);
  double v = std::fabs(c[D]);
  for (int i = D - 1; i >= 0; --i) v = v * ax + std::fabs(c[i]);
  return v;
}

inline double poly_eval(const double* c, int deg, double x) {
  switch (deg) {
    case 4: return poly_eval_t<4>(c, x);
    case 3: return poly_eval_t<3>(c, x);
    case 2: return poly_eval_t<2>(c, x);
    case 1: return poly_eval_t<1>(c, x);
    default: return c[0];
  }
}

// value and derivative
inline void poly_eval2(const double* c, int deg, double x, double& v, double& dv) {
  switch (deg) {
    case 4: return poly_eval2_t<4>(c, x, v, dv);
    case 3: return poly_eval2_t<3>(c, x, v, dv);
    case 2: return poly_eval2_t<2>(c, x, v, dv);
    case 1: return poly_eval2_t<1>(c, x, v, dv);
    default: v = c[0], dv = 0;
  }
}

// rounding scale of P at x: sum |c_i| |x|^i
inline double poly_scale(const double* c, int deg, double x) {
  switch (deg) {
    case 4: return poly_scale_t<4>(c, x);
    case 3: return poly_scale_t<3>(c, x);
    case 2: return poly_scale_t<2>(c, x);
    case 1: return poly_scale_t<1>(c, x);
    default: return std::fabs(c[0]);
  }
}

// The unique root of P in [a, b] given P(a) P(b) <= 0 and P monotone there: Newton from the
// secant (regula falsi) point, kept inside a shrinking bracket (bisection when it leaves it).
// Stops when the Newton step is below 1e-14 relative (the step taken then makes the error
// negligible) or when |P| is at its rounding level.
template <int D>
inline double poly_bracketed_root_t(const double* c, double a, double b, double fa, double rel_tol) {
  double lo = a, hi = b;  // invariant: sign(P(lo)) == sign(fa)
  const double fb = poly_eval_t<D>(c, b);
  double x = (fa != fb) ? a - fa * (b - a) / (fb - fa) : 0.5 * (a + b);
  if (!(x > a && x < b)) x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    double f, df;
    poly_eval2_t<D>(c, x, f, df);
    if (std::fabs(f) <= 4e-16 * poly_scale_t<D>(c, x)) return x;  // rounding level reached
    if ((f > 0) == (fa > 0))
      lo = x;
    else
      hi = x;
    double nx = (df != 0) ? x - f / df : 0.5 * (lo + hi);
    const double bmin = lo < hi ? lo : hi, bmax = lo < hi ? hi : lo;
    const bool inside = (nx > bmin) && (nx < bmax);
    if (!inside) nx = 0.5 * (lo + hi);
    if (std::fabs(nx - x) <= rel_tol * std::fabs(x) || lo == hi) return nx;
    x = nx;
    if (std::fabs(hi - lo) <= 1e-15 * (std::fabs(lo) + std::fabs(hi))) return x;
  }
  return x;
}

inline double poly_bracketed_root(const double* c, int deg, double a, double b, double fa, double rel_tol = 1e-14) {
  switch (deg) {
    case 4: return poly_bracketed_root_t<4>(c, a, b, fa, rel_tol);
    case 3: return poly_bracketed_root_t<3>(c, a, b, fa, rel_tol);
    case 2: return poly_bracketed_root_t<2>(c, a, b, fa, rel_tol);
    default: return poly_bracketed_root_t<1>(c, a, b, fa, rel_tol);
  }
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
  double cs = 1, sn = 0;  // cos, sin of theta / 3 = phi_0
  double diff(int i, int j) const {
    return -2 * m * std::sin(0.5 * (phi[i] + phi[j])) * std::sin(0.5 * (phi[i] - phi[j]));
  }
  // d01 = r0 - r1, d02 = r0 - r2, d12 = r1 - r2 from the single (cos, sin)(theta / 3):
  // (phi_i + phi_j) / 2 = theta/3 - pi/3, theta/3 - 2pi/3, theta/3 - pi; sin((phi_i - phi_j)/2)
  // = sin(pi/3), sin(2pi/3), sin(pi/3), all sqrt(3)/2.
  void diffs(double& d01, double& d02, double& d12) const {
    constexpr double h3 = 0.86602540378443864676;  // sqrt(3) / 2
    const double s01 = 0.5 * sn - h3 * cs;          // sin(t - pi/3)
    const double s02 = -0.5 * sn - h3 * cs;         // sin(t - 2pi/3)
    const double s12 = -sn;                          // sin(t - pi)
    d01 = -2 * m * s01 * h3;
    d02 = -2 * m * s02 * h3;
    d12 = -2 * m * s12 * h3;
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
    constexpr double h3 = 0.86602540378443864676;
    s.cs = std::cos(theta / 3), s.sn = std::sin(theta / 3);
    for (int k = 0; k < 3; ++k) s.phi[k] = theta / 3 - 2 * M_PI * k / 3;
    s.r[0] = s.m * s.cs;
    s.r[1] = s.m * (-0.5 * s.cs + h3 * s.sn);  // cos(t - 2pi/3)
    s.r[2] = s.m * (-0.5 * s.cs - h3 * s.sn);  // cos(t + 2pi/3)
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

// Critical points of a quartic in (lo, hi) by the closed-form cubic, when that is safe: leading
// coefficient not negligible and the cubic's discriminant far from 0 (no pair of nearly equal
// critical points, where the closed form would lose accuracy). Returns false otherwise.
inline bool quartic_critical_points(const double* dc, double lo, double hi, double* crit, int& nc) {
  const double m = std::fabs(dc[0]) + std::fabs(dc[1]) + std::fabs(dc[2]);
  if (!(std::fabs(dc[3]) > 1e-3 * m)) return false;
  const double b1 = dc[2] / (3 * dc[3]), c1 = dc[1] / dc[3], d1 = dc[0] / dc[3];
  const double p = c1 - 3 * b1 * b1, q = 2 * b1 * b1 * b1 - b1 * c1 + d1;
  const double p3 = p / 3, q2 = q / 2, delta = q2 * q2 + p3 * p3 * p3;
  if (std::fabs(delta) <= 1e-6 * (q2 * q2 + std::fabs(p3 * p3 * p3))) return false;
  const DepressedCubicRoots r = solve_depressed_cubic(p, q);
  nc = 0;
  for (int k = r.n - 1; k >= 0; --k) {  // ascending
    double x = r.r[k] - b1;
    for (int it = 0; it < 2; ++it) {
      double v, dv;
      poly_eval2_t<3>(dc, x, v, dv);
      if (dv != 0) x -= v / dv;
    }
    if (x > lo && x < hi && (nc == 0 || x > crit[nc - 1])) crit[nc++] = x;
  }
  return true;
}

// The largest (rightmost = true) or smallest root of P in [lo, hi] (deg <= 4), with the same
// double-root rule as poly_roots_in. Lazy isolation: starting from the far end, only the critical
// points needed to reach the first sign change are computed (recursively, the same way).
inline bool poly_extreme_root(const double* c, int deg, double lo, double hi, bool rightmost, double& root,
                              double rel_tol = 1e-14) {
  while (deg > 0 && c[deg] == 0) --deg;
  if (deg <= 0 || deg > 4 || !(lo <= hi)) return false;  // deg > 4: not supported
  if (deg == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) {
      root = x;
      return true;
    }
    return false;
  }
  double dc[4];
  for (int i = 1; i <= deg; ++i) dc[i - 1] = i * c[i];
  double b = rightmost ? hi : lo;  // current end of the unexplored part
  double fb = poly_eval(c, deg, b);
  if (fb == 0) {
    root = b;
    return true;
  }
  double crit[3];
  int nc = 0;
  if (deg == 4 && quartic_critical_points(dc, lo, hi, crit, nc)) {
    // all monotone pieces at once; scan them from the far end
    for (int k = 0; k <= nc; ++k) {
      const int idx = rightmost ? nc - 1 - k : k;  // next critical point in the scan, or the end
      const double a = (idx >= 0 && idx < nc) ? crit[idx] : (rightmost ? lo : hi);
      const double fa = poly_eval_t<4>(c, a);
      if ((fa > 0) != (fb > 0) && fa != 0) {
        root = rightmost ? poly_bracketed_root_t<4>(c, a, b, fa, rel_tol) : poly_bracketed_root_t<4>(c, b, a, fb, rel_tol);
        return true;
      }
      const bool interior = idx >= 0 && idx < nc;
      if (fa == 0 || (interior && std::fabs(fa) <= 1e-13 * poly_scale_t<4>(c, a))) {
        root = a;
        return true;
      }
      b = a, fb = fa;
    }
    return false;
  }
  for (int guard = 0; guard < 8; ++guard) {
    // the critical point nearest to b inside the unexplored part, excluding b itself
    const double w = 1e-15 * std::fabs(b) + 1e-300;
    double cp = 0;
    // (critical points only split the interval and locate touching roots: P is flat there, so
    // 1e-9 relative accuracy is plenty)
    const bool have = rightmost ? (b - w > lo && poly_extreme_root(dc, deg - 1, lo, b - w, true, cp, 1e-9))
                                : (b + w < hi && poly_extreme_root(dc, deg - 1, b + w, hi, false, cp, 1e-9));
    const double a = have ? cp : (rightmost ? lo : hi);
    const double fa = poly_eval(c, deg, a);
    if ((fa > 0) != (fb > 0) && fa != 0) {
      root = rightmost ? poly_bracketed_root(c, deg, a, b, fa, rel_tol) : poly_bracketed_root(c, deg, b, a, fb, rel_tol);
      return true;
    }
    if (fa == 0 || (have && std::fabs(fa) <= 1e-13 * poly_scale(c, deg, a))) {
      root = a;
      return true;
    }
    if (!have) return false;
    b = a, fb = fa;
  }
  return false;
}

}  // namespace anisometric::detail
