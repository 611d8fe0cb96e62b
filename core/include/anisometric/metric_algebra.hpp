#pragma once
// Operations on metrics (SPD 2x2 matrices) used by the regularisation of metric fields and
// by the gmsh intersection fix: simultaneous reduction, intersection, the distances
// d_x (eq. eqDTimesProd) and d_+ (eq. defDPlus) of the thesis' chapter on graded and
// quasi-acute metrics.
#include "anisometric/sym2.hpp"

namespace anisometric {

// The smallest metric >= both M and N in the Loewner order along their common eigenbasis
// (simultaneous reduction): with P = M^(-1/2) N M^(-1/2) = Q diag(mu) Q^T,
// M cap N = M^(1/2) Q diag(max(mu, 1)) Q^T M^(1/2). Symmetric in M and N. M, N SPD.
Sym2 intersect(const Sym2& m, const Sym2& n);

// d_x(M, N) = ln max(||M^(-1/2) N^(1/2)||, ||N^(-1/2) M^(1/2)||)
//           = (1/2) ln max(lambda_max(M^-1 N), 1/lambda_min(M^-1 N)).
double log_distance(const Sym2& m, const Sym2& n);

// d_+(M, N) = ||M^(-1/2) - N^(-1/2)|| (spectral norm).
double size_distance(const Sym2& m, const Sym2& n);

// M^(-1/2) and its inverse map, S^(-2).
Sym2 inverse_sqrt(const Sym2& m);
Sym2 inverse_square(const Sym2& s);

}  // namespace anisometric
