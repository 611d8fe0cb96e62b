#pragma once
// Operations on metrics (SPD 2x2 matrices) used by the regularisation of metric fields and
// by the gmsh intersection fix: simultaneous reduction, intersection, the distances
// d_x (eq. eqDTimesProd) and d_+ (eq. defDPlus) of the thesis' chapter on graded and
// quasi-acute metrics.
// Inputs: SPD 2x2 matrices. Throws nothing (degenerate input gives the closest defined result,
// never NaN from SPD input).
#include <cmath>

#include "anisometric/sym2.hpp"

namespace anisometric {

// The smallest metric >= both M and N in the Loewner order along their common eigenbasis
// (simultaneous reduction): with P = M^(-1/2) N M^(-1/2) = Q diag(mu) Q^T,
// M cap N = M^(1/2) Q diag(max(mu, 1)) Q^T M^(1/2). Symmetric in M and N. M, N SPD.
Sym2 intersect(const Sym2& m, const Sym2& n);

// Is (1 + rel_tol) M >= N in the Loewner order? No eigen-decomposition (the 2x2 test on
// the diagonal and the determinant of the difference): the fast path of the regularisation,
// where most edge constraints are already met. With rel_tol 1e-9, true implies that
// intersect(M, N) returns M (to rounding).
inline bool dominates(const Sym2& m, const Sym2& n, double rel_tol = 1e-9) {
  const double k = 1 + rel_tol;
  const double a = k * m.a - n.a, b = k * m.b - n.b, c = k * m.c - n.c;
  return a >= 0 && c >= 0 && a * c >= b * b;
}

// d_x(M, N) = ln max(||M^(-1/2) N^(1/2)||, ||N^(-1/2) M^(1/2)||)
//           = (1/2) ln max(lambda_max(M^-1 N), 1/lambda_min(M^-1 N)).
double log_distance(const Sym2& m, const Sym2& n);

// d_+(M, N) = ||M^(-1/2) - N^(-1/2)|| (spectral norm).
double size_distance(const Sym2& m, const Sym2& n);

// M^(-1/2).
Sym2 inverse_sqrt(const Sym2& m);

// eigen() (sym2.hpp) without std::hypot, and with the small eigenvalue of an SPD matrix
// from det / l1 (no cancellation at large condition numbers).
inline Eigen2 eigen_fast(const Sym2& h) {
  const double half_diff = 0.5 * (h.a - h.c);
  // sqrt instead of hypot: no overflow at these magnitudes, and hypot dominated the sweeps
  Eigen2 e = detail::eigen_with_radius(h, std::sqrt(half_diff * half_diff + h.b * h.b));
  if (e.l2 < 1e-6 * e.l1 && e.l1 > 0) {  // SPD: mean - r cancels, det / l1 does not
    const double det = h.det();
    if (det > 0) e.l2 = det / e.l1;
  }
  return e;
}

}  // namespace anisometric
