#pragma once
// Local optimum of the largest-ellipse problem of shape_p3.cpp by Newton's method on its contact
// points (internal to the core). In a working frame, the constraint on H is
//
//   z^T H z >= W(z) := max( |F(z)|^(1/n), z^T K z )   for every unit z,
//
// with F an even form of degree 2n (the quartic pi or the sextic |grad pi|^2, composed with the
// start point's stretch) and K the floor H >= r Id seen in that frame. With z = (cos phi, sin phi)
// and q(phi) = z^T H z, a contact is a direction where q = W (equality) and q' = W' (tangency).
// By the KKT conditions of min det H (the constraints are linear in H), an optimum has
// H^(-1) = sum_i lambda_i z_i z_i^T, lambda_i >= 0, over its contacts z_i: either
//  - three contacts: H solves the 3x3 linear system q(phi_i) = W(phi_i), and the tangencies
//    W'(phi_i) = q'(phi_i) are solved by Newton; as dH/dphi_i vanishes with the tangency
//    residual, the Jacobian is diagonal at the solution (quadratic convergence of the
//    decoupled steps phi_i -= (W' - q')/(W'' - q'')), or
//  - two H-conjugate contacts: H = Z^(-T) diag(W_1, W_2) Z^(-1), Z = [z_1 z_2], with
//    det H = W_1 W_2 / sin^2(phi_1 - phi_2); the tangencies are exactly the critical points of
//    log det H in (phi_1, phi_2) (2x2 Newton).
// Each contact is of the form F or of the floor K. The candidates returned are not checked for
// admissibility: the caller rescales each to the least admissible multiple and keeps the best.
// Throws nothing; configurations that degenerate (coincident contacts, no convergence) are dropped.
#include "anisometric/detail/even_form_ellipse.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::detail {

// Admissibility is checked on the directions phi_i = pi i / kDirections of [0, pi).
constexpr int kDirections = 64;

struct ContactProblem {
  EvenForm F, d1, d2;  // the form and its first two derivatives in phi
  int n = 2;
  Sym2 K;  // the floor: z^T H z >= z^T K z
  // |F| and z^T K z at the directions phi_i (set by tabulate: F and K are fixed, the candidate
  // ellipses change)
  double form_abs[kDirections] = {}, floor_quad[kDirections] = {};
};

// Fills cp.form_abs and cp.floor_quad from cp.F and cp.K.
void tabulate(ContactProblem& cp);

// Angular derivative of a form on the unit circle: (x d_y - y d_x) f, same degree.
EvenForm angular_derivative(const EvenForm& f);

// A starting contact: direction phi and whether it is a contact with the floor.
struct ContactGuess {
  double phi = 0;
  bool floor = false;
  double value = 0;  // W(phi) / q(phi) at the start
};

// Active-set Newton from the three strongest guesses: up to kMaxCandidates matrices (every
// configuration solved) written to out, their number returned; certified is the index of one
// that meets the local optimality conditions (tangent contacts, KKT multipliers >= 0,
// admissible to 1e-9), or -1.
constexpr int kMaxCandidates = 8;
int contact_candidates(const ContactProblem& cp, const ContactGuess* guesses, int nguess, Sym2* out, int& certified);

}  // namespace anisometric::detail
