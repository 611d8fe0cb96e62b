#pragma once
// Real roots of polynomials of degree <= 3, closed form (Cardano / trigonometric) followed by
// one Newton polish step. Degenerate leading coefficients reduce the degree.
#include <cmath>

namespace anisometric {

// Roots of c2 x^2 + c1 x + c0 (degree reduced when c2 == 0). Returns the number of roots.
inline int real_roots_quadratic(double c2, double c1, double c0, double roots[2]) {
  if (c2 == 0) {
    if (c1 == 0) return 0;
    roots[0] = -c0 / c1;
    return 1;
  }
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < 0) return 0;
  // stable form: q = -(c1 + sign(c1) sqrt(disc)) / 2, roots q/c2 and c0/q
  const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
  roots[0] = q / c2;
  roots[1] = q != 0 ? c0 / q : roots[0];
  return 2;
}

// Roots of c3 x^3 + c2 x^2 + c1 x + c0. Returns the number of real roots (1 to 3, or fewer
// when the degree drops). Roots of multiplicity > 1 may be returned once or several times.
inline int real_roots_cubic(double c3, double c2, double c1, double c0, double roots[3]) {
  const double scale = std::fmax(std::fmax(std::fabs(c2), std::fabs(c1)), std::fabs(c0));
  if (std::fabs(c3) <= 1e-14 * scale) return real_roots_quadratic(c2, c1, c0, roots);
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  // depressed cubic x = t - a/3: t^3 + p t + q = 0
  const double a3 = a / 3;
  const double p = b - a * a3, q = 2 * a3 * a3 * a3 - a3 * b + c;
  const double delta = (q / 2) * (q / 2) + (p / 3) * (p / 3) * (p / 3);
  int n;
  if (delta > 0) {
    const double s = std::sqrt(delta);
    const double u = std::cbrt(-q / 2 + (q > 0 ? -s : s));  // avoid cancellation
    const double t = u != 0 ? u - p / (3 * u) : 0;
    roots[0] = t - a3;
    n = 1;
  } else {
    // three real roots (trigonometric form); p <= 0 here
    const double r = std::sqrt(std::fmax(-p / 3, 0.0));
    const double cosarg = r > 0 ? std::fmax(-1.0, std::fmin(1.0, (-q / 2) / (r * r * r))) : 0.0;
    const double phi = std::acos(cosarg) / 3;
    roots[0] = 2 * r * std::cos(phi) - a3;
    roots[1] = 2 * r * std::cos(phi - 2 * M_PI / 3) - a3;
    roots[2] = 2 * r * std::cos(phi + 2 * M_PI / 3) - a3;
    n = 3;
  }
  for (int i = 0; i < n; ++i) {  // one Newton polish step on the monic cubic
    const double x = roots[i];
    const double f = ((x + a) * x + b) * x + c, df = (3 * x + 2 * a) * x + b;
    if (df != 0) {
      const double nx = x - f / df;
      const double nf = ((nx + a) * nx + b) * nx + c;
      if (std::fabs(nf) < std::fabs(f)) roots[i] = nx;
    }
  }
  return n;
}

}  // namespace anisometric
