#pragma once
// SUPG stabilisation for -eps Laplace(u) + b.grad u = f (Brooks-Hughes).
//
// Test functions v + tau_T b.grad v on each triangle; the added terms are
//   sum_T tau_T integral_T (-eps Laplace(u_h) + b.grad u_h - f) (b.grad v),
// with Laplace(u_h) the element-wise Laplacian (nonzero for P2). Because the exact solution
// makes the residual vanish element by element, the scheme is consistent: if u is a
// polynomial of degree <= k and f is exactly -eps Laplace(u) + b.grad u, then u_h = u.
//
// tau_T = h_b / (2 k |b|) * xi(Pe),  Pe = |b| h_b / (2 k eps),  xi(Pe) = coth(Pe) - 1/Pe,
// with h_b = 2 |b| / sum_i |b . grad lambda_i| the length of T in the streamline direction
// (= 1 / max_i |b/|b| . grad lambda_i|, the longest chord of T parallel to b, since the
// b . grad lambda_i sum to 0), so the stabilisation follows the element's extent along the
// flow on anisotropic meshes (Tezduyar's h_UGN); xi -> 1 (full upwind) when convection
// dominates and xi ~ Pe/3 -> 0 when diffusion does.
// Inputs: the convection field, the diffusion and an element size. Throws nothing.
#include "anisometric/fem/lagrange.hpp"

namespace anisometric::fem {

// The longest chord of the triangle parallel to b (b != 0).
double streamline_length(const TriangleGeometry& g, Vec2 b);
// coth(Pe) - 1/Pe, evaluated stably for small Pe; Pe >= 0.
double upwind_function(double peclet);
// The SUPG parameter tau_T above; 0 when b = 0.
double supg_tau(const TriangleGeometry& g, Vec2 b, double eps, int degree);

}  // namespace anisometric::fem
