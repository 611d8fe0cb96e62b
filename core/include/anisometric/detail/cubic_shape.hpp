#pragma once
// Internals of the L^p P2 shape matrices (shape_lp_p2.cpp), exposed for tests and diagnostics.
// Inputs: a cubic pi and the constraint alpha. Throws as shape_lp_p2 (shape_matrix.hpp).
#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::detail {

// Which case of Proposition family3 h_{pi,alpha} falls in:
// 1: alpha >= mu_pi (alpha Id); 2: alpha_pi <= alpha <= mu_pi (U^T diag(mu_pi, alpha) U);
// 3: beta_pi <= alpha <= alpha_pi (quadri-tangent family); 4: alpha <= beta_pi (h_pi).
struct P2Result {
  Sym2 h;
  int regime = 0;
};
P2Result shape_lp_p2_detail(const Cubic& pi, double alpha);

}  // namespace anisometric::detail
