// L^p shape matrices for P2 elements (m = 3): Proposition propEllipseMax (parts 2, 3),
// Lemma lemmaChgVar and the diameter-constrained family of Proposition family3 (proof in the
// chapter appendix). Everything is algebraic (equations of degree <= 4), no optimisation loop.
//
// Pipeline, shared by all entry points:
//  1. scale pi by max |coefficient| (homogeneity: h_{t pi, t^(2/3) alpha} = t^(2/3) h_{pi, alpha});
//  2. find z_pi, the direction where |pi| is maximal on the unit circle: the critical directions
//     are the roots of the cubic form x pi_y - y pi_x (closed-form cubic + one Newton step);
//  3. rotate so that z_pi = e_x and divide by pi(z_pi): the canonical form
//        p = x^3 + 3 C x y^2 + D y^3,   max_{|z|=1} |p| = p(1, 0) = 1,  i.e. mu_p = 1,
//     whose dehomogenisation t^3 + 3C t + D is a depressed cubic (roots by the trigonometric
//     form or Cardano, with root differences computed without cancellation);
//  4. solve in the canonical frame, rotate back and rescale (all steps are exact symmetries).
//
// Method per regime of Proposition family3 (canonical frame, mu_p = 1):
//  1 (alpha >= mu):          alpha Id, exact.
//  4 (alpha <= beta):        h_p: closed form of the remark after propEllipseMax (disc > 0),
//                            2^(1/3) Psi^T Psi from the roots (disc < 0); beta = lambda_min(h_p).
//  2 (alpha_pi <= alpha):    diag(1, alpha); admissibility decided exactly: (x^2 + alpha y^2)^3 -
//                            p^2 = y^2 Phi with Phi a quartic form, Phi >= 0 tested at the roots of
//                            its derivative (closed-form cubic).
//  3 (beta <= alpha <= alpha_pi): quadri-tangent family pulled back by phi_p, lambda the root of
//                            the quartic det(H_lambda - alpha Id) = 0 (a cubic for x^2 y) nearest
//                            the unconstrained optimum, by lazy root isolation + safeguarded Newton
//                            (exact to rounding; no optimisation loop).
// Near disc = 0 the family is evaluated from root differences computed without cancellation, so
// x^2 y-like and x^3-like polynomials give bounded answers continuous with the exact ones.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "anisometric/detail/cubic_roots.hpp"
#include "anisometric/detail/cubic_shape.hpp"
#include "anisometric/shape_matrix.hpp"

namespace anisometric {
namespace {

constexpr double kCbrt2 = 1.2599210498948731648;  // 2^(1/3)
constexpr double kSqrt3 = 1.7320508075688772935;

struct CanonicalFrame {
  bool zero = false;
  double C = 0, D = 0;  // canonical p = x^3 + 3 C x y^2 + D y^3
  double cs = 1, sn = 0;  // z_pi (unit); R = [[cs, -sn], [sn, cs]] and pi o R = sigma amp p
  double amp = 0;         // max_{|z|=1} |pi(z)| (original units), > 0
  double sigma = 1;       // sign of pi(z_pi)
  Mat2 rotation() const { return {cs, -sn, sn, cs}; }
};

void check_finite(const Cubic& pi, const char* who) {
  if (!(std::isfinite(pi.a) && std::isfinite(pi.b) && std::isfinite(pi.c) && std::isfinite(pi.d)))
    throw std::invalid_argument(std::string(who) + ": non-finite coefficient in the cubic pi");
}

// pi o R for the rotation R = [[c, -s], [s, c]] (columns u = (c, s), v = (-s, c)): the symmetric
// tensor contractions T(u,u,u), T(u,u,v), T(u,v,v), T(v,v,v), written out.
Cubic rotate_cubic(const Cubic& p, double c, double s) {
  auto T = [&](double x1, double y1, double x2, double y2, double x3, double y3) {
    return p.a * x1 * x2 * x3 + p.b * (x1 * x2 * y3 + x1 * y2 * x3 + y1 * x2 * x3) +
           p.c * (x1 * y2 * y3 + y1 * x2 * y3 + y1 * y2 * x3) + p.d * y1 * y2 * y3;
  };
  return {T(c, s, c, s, c, s), T(c, s, c, s, -s, c), T(c, s, -s, c, -s, c), T(-s, c, -s, c, -s, c)};
}

CanonicalFrame canonical_frame(const Cubic& pi_in) {
  CanonicalFrame f;
  const double m1 = std::fabs(pi_in.a) > std::fabs(pi_in.b) ? std::fabs(pi_in.a) : std::fabs(pi_in.b);
  const double m2 = std::fabs(pi_in.c) > std::fabs(pi_in.d) ? std::fabs(pi_in.c) : std::fabs(pi_in.d);
  const double s = m1 > m2 ? m1 : m2;
  if (s == 0) {
    f.zero = true;
    return f;
  }
  const double is = 1 / s;
  const Cubic pi{pi_in.a * is, pi_in.b * is, pi_in.c * is, pi_in.d * is};
  // g = (x pi_y - y pi_x) / 3 = b x^3 + (2c - a) x^2 y + (d - 2b) x y^2 - c y^3: its real root
  // lines are the critical directions of pi on the unit circle. The map pi -> g is injective
  // on cubics (no nonzero rotation-invariant cubic), so g != 0.
  const Cubic g{pi.b, (2 * pi.c - pi.a) / 3, (pi.d - 2 * pi.b) / 3, -pi.c};
  // Dehomogenise along a direction w where |g| is large (max over 4 directions, a norm on
  // cubics): then g o R_w (t, 1) has a leading coefficient comparable to the others.
  constexpr double h = 0.70710678118654752440;
  const double ws[4][2] = {{1, 0}, {0, 1}, {h, h}, {h, -h}};
  int best = 0;
  double gbest = -1;
  for (int i = 0; i < 4; ++i) {
    const double v = std::fabs(g(ws[i][0], ws[i][1]));
    if (v > gbest) gbest = v, best = i;
  }
  const double wx = ws[best][0], wy = ws[best][1];
  const Cubic gw = rotate_cubic(g, wx, wy);
  // gw(t, 1) = A t^3 + 3B t^2 + 3C t + D, A = g(w) != 0; t = x - B/A depresses it.
  const double b1 = gw.b / gw.a, c1 = gw.c / gw.a, d1 = gw.d / gw.a;
  const double p = 3 * c1 - 3 * b1 * b1;
  const double q = 2 * b1 * b1 * b1 - 3 * b1 * c1 + d1;
  const detail::DepressedCubicRoots roots = detail::solve_depressed_cubic(p, q);
  // the critical direction of largest |pi| (compared without normalising: pi^2 / |z|^6) ...
  double best_val = -1, x = 1, y = 0;
  for (int k = 0; k < roots.n; ++k) {
    const double t = roots.r[k] - b1;
    const double xk = wx * t - wy, yk = wy * t + wx;  // direction R_w (t, 1)
    const double n2 = xk * xk + yk * yk, pv = pi(xk, yk);
    const double v = pv * pv / (n2 * n2 * n2);
    if (v > best_val) best_val = v, x = xk, y = yk;
  }
  // ... normalised, then one Newton step on the angle for g(z(theta)) = 0, d/dtheta g = x g_y - y g_x
  const double nrm = std::sqrt(x * x + y * y);
  x /= nrm, y /= nrm;
  {
    const double gx = 3 * (g.a * x * x + 2 * g.b * x * y + g.c * y * y);
    const double gy = 3 * (g.b * x * x + 2 * g.c * x * y + g.d * y * y);
    const double dg = x * gy - y * gx;
    if (dg != 0) {
      const double dt = std::clamp(-g(x, y) / dg, -1e-3, 1e-3);
      const double nx = x - dt * y, ny = y + dt * x, nn = std::sqrt(nx * nx + ny * ny);
      x = nx / nn, y = ny / nn;
    }
  }
  const double zx = x, zy = y;
  f.cs = zx, f.sn = zy;
  const Cubic pr = rotate_cubic(pi, f.cs, f.sn);  // pr.b = 0 up to rounding (z_pi is critical)
  const double A = pr.a;
  f.sigma = (A >= 0) ? 1.0 : -1.0;
  f.amp = s * std::fabs(A);
  f.C = pr.c / A;
  f.D = pr.d / A;
  return f;
}

// The family of ellipses of Lemma lemmaChgVar / appendix of Proposition family3 in the canonical
// frame: rows psi1, psi2 of Psi = phi_p^(-1) (so that p o Psi^(-1) is the reference cubic and
// the reference ellipse diag(l1, l2) pulls back to l1 psi1 psi1^T + l2 psi2 psi2^T).
struct Family {
  // +1: disc > 0, three orderings of the roots = the three rotations V by 0/120/240 degrees;
  // -1: disc < 0; 0: double root (p o Psi^(-1) = x^2 y); 2: triple root (p = x^3).
  int kind = 2;
  int count = 1;
  Vec2 psi1[3], psi2[3];
  double g = 0;  // (det Psi)^2, the same for every ordering
  double disc_abs = 0;  // |disc p| (plain-coefficient discriminant, = |Cubic::disc|)
};

Family make_family(double C, double D) {
  Family fam;
  const detail::DepressedCubicRoots r = detail::solve_depressed_cubic(3 * C, D);
  if (r.n == 3) {
    double d01, d02, d12;
    r.diffs(d01, d02, d12);
    if (d01 != 0 && d02 != 0 && d12 != 0) {
      fam.kind = 1;
      fam.count = 3;
      const double disc = (d01 * d02 * d12) * (d01 * d02 * d12);
      fam.disc_abs = disc;
      const double s13 = std::cbrt(2 * disc);
      fam.g = s13 * s13 * s13 * s13 / (12 * disc);
      // thesis ordering (r1, r2, r3) -> cyclic permutations of the roots
      const int ord[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};
      const double dm[3][3] = {{0, d01, d02}, {-d01, 0, d12}, {-d02, -d12, 0}};
      auto dif = [&](int i, int j) { return dm[i][j]; };
      for (int o = 0; o < 3; ++o) {
        const int i = ord[o][0], j = ord[o][1], k = ord[o][2];
        const double dij = dif(i, j), dik = dif(i, k), djk = dif(j, k);
        const double f1 = s13 / (2 * dij * dik);
        fam.psi1[o] = {-f1, f1 * r.r[i]};
        const double f2 = s13 / (2 * kSqrt3 * djk * dij * dik);
        fam.psi2[o] = {f2 * (dik + dij), -f2 * (dik * r.r[j] + dij * r.r[k])};
      }
      return fam;
    }
    // a vanishing difference: double root, handled below
    int i = 0, j = 1, k = 2;
    if (d02 == 0) i = 0, j = 2, k = 1;
    if (d12 == 0) i = 1, j = 2, k = 0;
    const double u = 0.5 * (r.r[i] + r.r[j]), r1 = r.r[k];
    if (u == r1) return fam;  // triple
    fam.kind = 0;
    fam.psi1[0] = {1, -u};
    fam.psi2[0] = {1, -r1};
    fam.g = (u - r1) * (u - r1);
    return fam;
  }
  const double r1 = r.r[0], u = r.u, v = r.v;
  if (v == 0) {
    if (u == r1) return fam;  // triple root: p = x^3
    fam.kind = 0;
    fam.psi1[0] = {1, -u};
    fam.psi2[0] = {1, -r1};
    fam.g = (u - r1) * (u - r1);
    return fam;
  }
  fam.kind = -1;
  const double e = r1 - u, N = e * e + v * v;
  const double disc = 4 * v * v * N * N;
  fam.disc_abs = disc;
  const double s13 = std::cbrt(2 * disc);
  fam.g = s13 * s13 * s13 * s13 / (12 * disc);
  // (2 disc)^(-1/3) < 0 here: the overall sign -1 makes p o Psi^(-1) = +x(x^2 + 3y^2)
  const double f1 = -s13 / (2 * N);
  fam.psi1[0] = {-f1, f1 * r1};
  const double f2 = -s13 / (2 * kSqrt3 * v * N);
  fam.psi2[0] = {-f2 * e, f2 * (u * e - v * v)};
  return fam;
}

// smallest eigenvalue, without the hypot of eigen()
double lambda_min(const Sym2& h) {
  const double hd = 0.5 * (h.a - h.c);
  return 0.5 * (h.a + h.c) - std::sqrt(hd * hd + h.b * h.b);
}

Sym2 outer(Vec2 w, double s) { return {s * w.x * w.x, s * w.x * w.y, s * w.y * w.y}; }

Sym2 family_member(const Family& fam, int o, double l1, double l2) {
  return outer(fam.psi1[o], l1) + outer(fam.psi2[o], l2);
}

// Unconstrained h_p in the canonical frame (Proposition propEllipseMax).
// kind +1: closed form of the remark after the proposition (a = 1, b = 0, c = C, d = D):
//   h = 2^(-1/3) |4C^3 + D^2|^(-1/3) [[-2C, -D], [-D, 2C^2]];
// kind -1: h = 2^(1/3) Psi^T Psi.
Sym2 canonical_unconstrained(double C, double D, const Family& fam) {
  if (fam.kind == 1) {
    const double s = 1.0 / (kCbrt2 * std::cbrt(std::fabs(4 * C * C * C + D * D)));
    return {-2 * C * s, -D * s, 2 * C * C * s};
  }
  return family_member(fam, 0, kCbrt2, kCbrt2);
}

// Is H2 = diag(1, alpha) (the ellipse through +-z_p containing the unit disc D_p) inside
// Lambda_p? (x^2 + alpha y^2)^3 - p(x, y)^2 = y^2 Phi(x, y) with the quartic form
//   Phi = (3a - 6C) x^4 - 2D x^3 y + (3a^2 - 9C^2) x^2 y^2 - 6CD x y^3 + (a^3 - D^2) y^4,
// so H2 is admissible iff Phi >= 0: check its two end coefficients and its minimum along the
// critical points (roots of a cubic), dehomogenised on the side of the larger end coefficient.
bool h2_admissible(double C, double D, double al) {
  const double q4 = 3 * al - 6 * C, q0 = al * al * al - D * D;
  if (q4 < 0 || q0 < 0) return false;
  double c[5] = {q0, -6 * C * D, 3 * al * al - 9 * C * C, -2 * D, q4};  // Phi(s, 1)
  if (q0 > q4) std::reverse(c, c + 5);                                  // Phi(1, u)
  if (c[4] == 0) return c[3] == 0 && c[2] >= 0 && c[1] == 0;  // (only for al = 0 degenerate)
  const double dc[4] = {c[1], 2 * c[2], 3 * c[3], 4 * c[4]};
  if (std::fabs(dc[3]) >= 1e-6 * (std::fabs(dc[0]) + std::fabs(dc[1]) + std::fabs(dc[2]))) {
    // critical points by the closed-form cubic + two Newton steps: an error d in a critical
    // point changes Phi there by O(d^2), so no isolation is needed for the minimum
    const double b1 = dc[2] / (3 * dc[3]), c1 = dc[1] / dc[3], d1 = dc[0] / dc[3];
    const detail::DepressedCubicRoots r = detail::solve_depressed_cubic(c1 - 3 * b1 * b1, 2 * b1 * b1 * b1 - b1 * c1 + d1);
    for (int k = 0; k < r.n; ++k) {
      double x = r.r[k] - b1;
      for (int it = 0; it < 2; ++it) {
        double v, dv;
        detail::poly_eval2(dc, 3, x, v, dv);
        if (dv != 0) x -= v / dv;
      }
      const double v = detail::poly_eval(c, 4, x);
      if (v < -1e-13 * detail::poly_scale(c, 4, x)) return false;
    }
    return true;
  }
  double bound = 0;
  for (int i = 0; i < 3; ++i) bound = std::fmax(bound, std::fabs(dc[i] / dc[3]));
  bound = 1 + bound;
  double crit[3];
  const int n = detail::poly_roots_in(dc, 3, -bound, bound, crit);
  for (int i = 0; i < n; ++i) {
    const double v = detail::poly_eval(c, 4, crit[i]);
    if (v < -1e-13 * detail::poly_scale(c, 4, crit[i])) return false;
  }
  return true;
}

// Regime 3 (Proposition family3, part 3): the quadri-tangent family, lambda from
// det(H_lambda - alpha Id) = 0, a quartic (a cubic for x^2 y) solved by (lazy) root isolation +
// safeguarded Newton. The reference ellipses (Proposition propEllipseMax's proof: k(h) is the
// x-coefficient, h the y-one) are diag((4 -+ l^3) / (3 l^2), l) for x(x^2 -+ 3y^2) and
// diag(l, 4 / (27 l^2)) for x^2 y. Every root where H_lambda - alpha Id is PSD is an admissible
// ellipse; the optimum is the one of least det H_lambda = g l1 l2. With n_i = |psi_i|^2:
// det(l1 A1 + l2 A2 - al Id) = g l1 l2 - al (l1 n1 + l2 n2) + al^2.
//
// Every family member lies in Lambda_p, so its largest eigenvalue is >= mu_p = 1 > alpha and
// sign det(H_lambda - alpha Id) = sign(lambda_min(H_lambda) - alpha): the admissible lambdas are
// where the polynomial is >= 0, and it is < 0 at the unconstrained optimum (regime 4 excluded).
// det H_lambda is monotone on each side of that optimum, so the answer is the root closest to
// it on each side: the largest root in (0, 1] (x(x^2 - 3y^2), for each of the three V), the
// largest in (0, hi] (x^2 y), the largest in (0, 2^(1/3)] and the smallest in [2^(1/3), 2]
// (x(x^2 + 3y^2)). Only those roots are refined. If rounding defeats the PSD guard, all roots
// are examined instead (the second pass of quadri_tangent).
struct FamilyPolynomial {
  double c[5] = {0, 0, 0, 0, 0};
  int deg = 4;
  double hi = 1;  // lambda in (0, hi]
};

// det(H_lambda - al Id) as a polynomial in lambda for the member V with n1 = |psi1|^2, n2 = |psi2|^2.
FamilyPolynomial family_polynomial(const Family& fam, double al, double n1, double n2) {
  const double g = fam.g;
  FamilyPolynomial p;
  double* c = p.c;
  if (fam.kind == 1) {  // x(x^2 - 3y^2): diag((4 - l^3) / (3 l^2), l), 0 < l <= 1
    c[0] = -4 * al * n1, c[1] = 4 * g, c[2] = 3 * al * al, c[3] = al * (n1 - 3 * n2), c[4] = -g;
    p.hi = 1;
  } else if (fam.kind == -1) {  // x(x^2 + 3y^2): diag((4 + l^3) / (3 l^2), l), 0 < l <= 2
    c[0] = -4 * al * n1, c[1] = 4 * g, c[2] = 3 * al * al, c[3] = -al * (3 * n2 + n1), c[4] = g;
    p.hi = 2;
  } else {  // x^2 y: diag(l, 4 / (27 l^2)), l > 0; lambda_min(H) <= 4 g / (27 l^2 n1)
    c[0] = -4 * al * n2, c[1] = 4 * g, c[2] = 27 * al * al, c[3] = -27 * al * n1;
    p.deg = 3;
    p.hi = 2 * std::sqrt(4 * g / (27 * al * n1));
  }
  return p;
}

// The candidate roots: pass 0 the one closest to the unconstrained optimum on each side
// (x(x^2 + 3y^2): the right side [2^(1/3), 2], where 1 <= k <= 2^(1/3), is skipped when an
// interval bound shows det(H - al Id) < 0 on all of it); pass 1 every root in (0, hi].
int candidate_roots(const Family& fam, const FamilyPolynomial& p, double al, double n1, double n2, int pass,
                    double roots[4]) {
  if (pass != 0) return detail::poly_roots_in(p.c, p.deg, 0, p.hi, roots);
  int nr = 0;
  if (fam.kind == -1) {
    if (detail::poly_extreme_root(p.c, p.deg, 0, kCbrt2, true, roots[nr])) ++nr;
    const double tmax = 2 * fam.g - al * n1;
    const bool skip_right = (tmax <= 0 ? tmax : kCbrt2 * tmax) - al * kCbrt2 * n2 + al * al < 0;
    if (!skip_right && detail::poly_extreme_root(p.c, p.deg, kCbrt2, 2, false, roots[nr])) ++nr;
  } else if (detail::poly_extreme_root(p.c, p.deg, 0, p.hi, true, roots[nr])) {
    ++nr;
  }
  return nr;
}

// x(x^2 - 3y^2): V cannot beat the best lambda* found so far: for lambda in [lambda*, 1],
// lambda_min(H) >= alpha needs trace H <= 2 det H / alpha, while trace H >= n1 + lambda* n2
// (k >= 1) and det H <= det H_{lambda*}; and the interval bound of the polynomial on
// [lambda*, 1]: det(H - al Id) = k (g l - al n1) - al l n2 + al^2 with 1 <= k <= k(lambda*),
// lambda* <= l <= 1; < 0 means no admissible l.
bool cannot_beat(const Family& fam, double al, double n1, double n2, double best_l, double best_det) {
  if (n1 + best_l * n2 > 2 * best_det / al) return true;
  const double kmax = (4 - best_l * best_l * best_l) / (3 * best_l * best_l);
  const double tmax = fam.g - al * n1;
  return (tmax <= 0 ? tmax : kmax * tmax) - al * best_l * n2 + al * al < 0;
}

// The least-det admissible member of the family, or false when rounding left none.
bool quadri_tangent(const Family& fam, double al, Sym2& best) {
  double best_det = HUGE_VAL;
  // x(x^2 - 3y^2): the three V are tried by increasing |psi1|^2 (a heuristic for the winner)
  int order[3] = {0, 1, 2};
  double nn1[3], nn2[3];
  for (int o = 0; o < fam.count; ++o) {
    nn1[o] = fam.psi1[o].x * fam.psi1[o].x + fam.psi1[o].y * fam.psi1[o].y;
    nn2[o] = fam.psi2[o].x * fam.psi2[o].x + fam.psi2[o].y * fam.psi2[o].y;
  }
  if (fam.count == 3) std::sort(order, order + 3, [&](int i, int j) { return nn1[i] < nn1[j]; });
  for (int pass = 0; pass < 2 && best_det == HUGE_VAL; ++pass) {
    double best_l = 0;
    for (int oi = 0; oi < fam.count; ++oi) {
      const int o = order[oi];
      const double n1 = nn1[o], n2 = nn2[o];
      if (pass == 0 && fam.kind == 1 && best_det < HUGE_VAL && cannot_beat(fam, al, n1, n2, best_l, best_det)) continue;
      const FamilyPolynomial p = family_polynomial(fam, al, n1, n2);
      double roots[4];
      const int nr = candidate_roots(fam, p, al, n1, n2, pass, roots);
      for (int i = 0; i < nr; ++i) {
        const double l = roots[i];
        if (!(l > 0)) continue;
        // (x-coefficient, y-coefficient) of the reference ellipse
        const double k = (fam.kind == 1) ? (4 - l * l * l) / (3 * l * l) : (4 + l * l * l) / (3 * l * l);
        const double e1 = (fam.kind == 0) ? l : k, e2 = (fam.kind == 0) ? 4 / (27 * l * l) : l;
        const Sym2 H = family_member(fam, o, e1, e2);
        if (H.trace() - 2 * al < -1e-9 * H.trace()) continue;  // the other eigenvalue is < alpha
        const double det = fam.g * e1 * e2;
        if (det < best_det) best_det = det, best = H, best_l = l;
      }
    }
  }
  return best_det < HUGE_VAL;
}

detail::P2Result canonical_constrained(double C, double D, double al) {
  // Regime 1 (Proposition family3, part 1): alpha >= mu_p = 1 -> alpha Id. Exact.
  if (al >= 1) return {Sym2::identity(al), 1};
  // Regime 4 (part 4) for disc > 0: alpha <= beta_p = lambda_min(h_p) -> h_p, by the closed
  // form, before any root is computed.
  const double delta0 = 4 * C * C * C + D * D;  // = -disc / 27
  if (delta0 < 0) {
    const double s = 1.0 / (kCbrt2 * std::cbrt(-delta0));
    const Sym2 h{-2 * C * s, -D * s, 2 * C * C * s};
    if (lambda_min(h) >= al) return {h, 4};
  }
  // Regime 2 (part 2): alpha_p <= alpha -> diag(mu_p, alpha) = diag(1, alpha) in this frame.
  // Exact algebraic admissibility test (quartic form, minimum via a cubic).
  const Sym2 h2{1, 0, al};
  const bool h2_ok = h2_admissible(C, D, al);
  if (delta0 < 0 && h2_ok) return {h2, 2};  // (regime 4 was excluded above)
  const Family fam = make_family(C, D);
  // Regime 4 (part 4) for disc < 0: alpha <= beta_p = lambda_min(h_p) -> h_p (Lemma lemmaChgVar).
  if (fam.kind == -1) {
    const Sym2 h = canonical_unconstrained(C, D, fam);
    if (lambda_min(h) >= al) return {h, 4};
  }
  if (fam.kind == 2 || h2_ok) return {h2, 2};
  Sym2 best{};
  if (quadri_tangent(fam, al, best)) return {best, 3};
  // No admissible root found: only possible at rounding level next to alpha = alpha_p, where
  // the family meets regime 2; return that limit.
  return {h2, 2};
}

double mu_of(const CanonicalFrame& f) {
  const double ca = std::cbrt(f.amp);
  return ca * ca;
}

// scale = amp^(2/3) = mu_pi
Sym2 to_original(const Sym2& h, const CanonicalFrame& f, double scale) {
  const Mat2 Rt = f.rotation().transpose();
  return scale * congruence(h, Rt);  // h_pi = R h_p R^T, rescaled
}

}  // namespace

namespace detail {

P2Result shape_lp_p2_detail(const Cubic& pi, double alpha) {
  check_finite(pi, "shape_lp_p2");
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw std::invalid_argument(fmt::format("shape_lp_p2: alpha must be a positive finite number, got {}", alpha));
  const CanonicalFrame f = canonical_frame(pi);
  if (f.zero) return {Sym2::identity(alpha), 1};  // pi = 0: Lambda_pi = R^2, only the disc binds
  const double ca = std::cbrt(f.amp), mu = ca * ca;
  P2Result r = canonical_constrained(f.C, f.D, alpha / mu);
  if (r.regime == 1) {
    r.h = Sym2::identity(alpha);  // exact
    return r;
  }
  r.h = to_original(r.h, f, mu);
  return r;
}

}  // namespace detail

Sym2 shape_lp_p2(const Cubic& pi, double alpha) { return detail::shape_lp_p2_detail(pi, alpha).h; }

// In the canonical frame mu = 1, so the floor mu_pi * ratio is the canonical alpha itself.
Sym2 shape_lp_p2_relative(const Cubic& pi, double ratio) {
  check_finite(pi, "shape_lp_p2_relative");
  if (!(ratio > 0) || !(ratio <= 1))
    throw std::invalid_argument(fmt::format("shape_lp_p2_relative: ratio must be in (0, 1], got {}", ratio));
  const CanonicalFrame f = canonical_frame(pi);
  if (f.zero) return {};
  const double mu = mu_of(f);
  const detail::P2Result r = canonical_constrained(f.C, f.D, ratio);
  if (r.regime == 1) return Sym2::identity(mu * ratio);
  return to_original(r.h, f, mu);
}

// mu_pi = |pi(z_pi)|^(2/3) at the critical direction of largest |pi| found by canonical_frame.
double largest_inscribed_disc(const Cubic& pi) {
  check_finite(pi, "largest_inscribed_disc");
  const CanonicalFrame f = canonical_frame(pi);
  return f.zero ? 0.0 : mu_of(f);
}

// Unconstrained h_pi. disc != 0: Proposition propEllipseMax (closed form for disc > 0,
// 2^(1/3) (phi^-1)^T phi^-1 for disc < 0). disc = 0 (detected exactly, after normalisation):
//  - pi = lambda (ux + vy)^3: the limit of h_{pi,alpha} as alpha -> 0, mu_pi z z^T (z the unit
//    direction of the maximum of |pi|), degenerate but bounded;
//  - a double root (x^2 y type): no bounded limit (minimising sequences diag(1/e, e^2)), throws
//    std::domain_error. Near disc = 0 the result is that of a polynomial within rounding of pi
//    and has a huge eigenvalue, as the mathematics says.
//  - pi = 0: Lambda_pi = R^2, returns the zero matrix.
Sym2 shape_lp_p2(const Cubic& pi) {
  check_finite(pi, "shape_lp_p2");
  const CanonicalFrame f = canonical_frame(pi);
  if (f.zero) return {};
  const Family fam = make_family(f.C, f.D);
  if (fam.kind == 2) return to_original(Sym2{1, 0, 0}, f, mu_of(f));
  if (fam.kind == 0)
    throw std::domain_error("shape_lp_p2: pi has a double root (disc = 0, x^2 y type): no bounded optimal ellipse, use shape_lp_p2(pi, alpha)");
  return to_original(canonical_unconstrained(f.C, f.D, fam), f, mu_of(f));
}

// Lemma lemmaChgVar: phi = R Psi^(-1) kappa with kappa = (sigma amp)^(-1/3), so that
// pi o phi = x(x^2 - 3y^2) (disc > 0) or x(x^2 + 3y^2) (disc < 0).
Mat2 change_of_variables(const Cubic& pi) {
  check_finite(pi, "change_of_variables");
  const CanonicalFrame f = canonical_frame(pi);
  if (f.zero) throw std::domain_error("change_of_variables: pi = 0 has no change of variables to a reference cubic");
  const Family fam = make_family(f.C, f.D);
  if (fam.kind != 1 && fam.kind != -1)
    throw std::domain_error("change_of_variables: disc(pi) = 0, pi is not equivalent to x(x^2 -+ 3y^2)");
  const Mat2 Psi{fam.psi1[0].x, fam.psi1[0].y, fam.psi2[0].x, fam.psi2[0].y};
  const double kappa = std::cbrt(f.sigma * f.amp);
  const Mat2 phi = f.rotation() * Psi.inverse();
  return {phi.m00 / kappa, phi.m01 / kappa, phi.m10 / kappa, phi.m11 / kappa};
}

}  // namespace anisometric
