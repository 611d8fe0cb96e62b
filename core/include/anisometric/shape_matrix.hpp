#pragma once
// Shape matrices: the ellipse (or metric) that the local m-th derivative pi_z asks for,
// before equidistribution and scaling. See the thesis sections
// secOptAniso4 (L^p) and subSecOptMet (W^{1,p}).
//
// Every generator is rotation-equivariant: shape(pi o U) = U^T shape(pi) U for U in O(2).
// Inputs: the homogeneous polynomial pi of the m-th derivatives, an optional constraint. Throws
// std::invalid_argument / std::domain_error where noted below (non-finite input, the unbounded
// optimum of a double root).
#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

// ---- L^p, P1 (m = 2) ------------------------------------------------------------------
// h_pi = |[pi]| (Proposition propEllipseMax, part 1): the largest ellipse in {|pi| <= 1}.
Sym2 shape_lp_p1(const Quadratic& pi);
// Diameter-constrained variant (eq. family2): eigenvalues max(|lambda_i|, alpha).
Sym2 shape_lp_p1(const Quadratic& pi, double alpha);

// ---- L^p, P2 (m = 3) ------------------------------------------------------------------
// h_pi of Proposition propEllipseMax parts 2 and 3 (disc != 0), by the change of variables
// phi_pi of Lemma lemmaChgVar. For disc = 0: pi = (ux+vy)^3 gives the bounded, degenerate
// limit mu_pi z z^T; a double root (x^2 y type) has no bounded optimum and throws
// std::domain_error; pi = 0 gives 0. Metrics use shape_lp_p2(pi, alpha).
Sym2 shape_lp_p2(const Cubic& pi);
// h_{pi,alpha}: the diameter-constrained optimum of eq. hConstrained (Proposition family3,
// four regimes). Bounded, SPD (>= alpha Id) and continuous in pi for every alpha > 0.
Sym2 shape_lp_p2(const Cubic& pi, double alpha);
// h_{pi, ratio * mu_pi}: the same with the floor relative to the largest inscribed disc
// (ratio in (0, 1]; 1/ratio = anisotropy^2), homogeneous in pi; pi = 0 gives 0.
Sym2 shape_lp_p2_relative(const Cubic& pi, double ratio);

// The change of variables of Lemma lemmaChgVar: pi o phi = x(x^2 - 3y^2) (disc > 0) or
// x(x^2 + 3y^2) (disc < 0). Precondition: disc(pi) != 0.
Mat2 change_of_variables(const Cubic& pi);

// mu_pi of Proposition family3: mu_pi^(-1/2) = min{|z| : |pi(z)| = 1}, i.e.
// mu_pi = (max_{|z|=1} |pi(z)|)^(2/3); the disc mu_pi^(-1/2) D is the largest one in Lambda_pi.
double largest_inscribed_disc(const Cubic& pi);

// ---- L^p, P3 (m = 4) ------------------------------------------------------------------
// No closed form exists for m >= 4 (thesis section secOptAniso5): h_{pi,alpha} of eq.
// hConstrained, min det H s.t. z^T H z >= |pi(z)|^(1/2) and H >= alpha Id, by a deterministic
// numerical optimum (shape_p3.cpp). Bounded, SPD (>= alpha Id) for every alpha > 0; pi = 0
// gives alpha Id. Rotation-covariant; h_{lambda pi, lambda^(1/2) alpha} = lambda^(1/2) h_{pi, alpha}.
Sym2 shape_lp_p3(const Quartic& pi, double alpha);
// The same with the floor ratio * mu_pi (ratio in (0, 1]), homogeneous in pi; pi = 0 gives 0.
Sym2 shape_lp_p3_relative(const Quartic& pi, double ratio);
// mu_pi = (max_{|z|=1} |pi(z)|)^(1/2): the disc {mu_pi |z|^2 <= 1} is the largest one in Lambda_pi.
double largest_inscribed_disc(const Quartic& pi);

// ---- W^{1,p}, P1 and P2 -----------------------------------------------------------------
// M_2(pi) = 4 [pi]^2 (eq. defMP1): |grad pi(z)|^2 = z^T M_2 z.
Sym2 shape_w1p_p1(const Quadratic& pi);
// The W^{1,p} P1 shape for triangles of any orientation: 4 ||[pi]|| |[pi]| (eigenvalues
// 4 l1 l1, 4 l1 l2 for |lambda| = l1 >= l2), the anisotropy of the L^p shape |[pi]|.
// 4 [pi]^2 is optimal for unit triangles of bounded sliverness (Proposition propSTan); a unit
// triangle of M in an arbitrary orientation has |grad(pi - I pi)| ~ sqrt(||M||) ||M^-1/2 [pi]
// M^-1/2||, whose least value at a given det M is reached at M proportional to |[pi]|, and
// M = ||[pi]|| |[pi]| makes it 1. Equal to 4 [pi]^2 when [pi] is isotropic, >= it always.
Sym2 shape_w1p_p1_any_orientation(const Quadratic& pi);
// M_3(pi) = sqrt([d_x pi]^2 + [d_y pi]^2) (eq. defMP2).
Sym2 shape_w1p_p2(const Cubic& pi);
// P3: the optimal element of A'_pi (eq. defA' with m = 4): min det M s.t.
// |grad pi(z)|^2 <= (z^T M z)^3, M >= ratio * mu Id with mu = (max_{|z|=1} |grad pi|^2)^(1/3),
// ratio in (0, 1]; numerical optimum as for shape_lp_p3. pi = 0 gives 0.
Sym2 shape_w1p_p3(const Quartic& pi, double ratio);

// ---- Anisotropy cap (eq. defMAlpha) ---------------------------------------------------
// M = R^T diag(l, mu) R, l >= mu  ->  R^T diag(l, max(l / alpha^2, mu)) R; cond <= alpha^2.
Sym2 cap_anisotropy(const Sym2& m, double alpha);

}  // namespace anisometric
