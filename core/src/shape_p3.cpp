// Shape matrices for P3 elements (m = 4). The thesis (section secOptAniso5) proves that for
// m >= 4 the shape function has no closed form, only polynomial equivalents; the optimal
// ellipse itself is computed here by a robust deterministic numerical optimum of the same
// problem as for m = 2, 3 (eq. hConstrained), for a nonnegative even form P of degree 2n:
//
//   min det H  s.t.  (z^T H z)^n >= |P(z)| for all z,  H >= r Id.
//
//   L^p   (secOptAniso4, eq. hConstrained with m = 4): P = pi, n = 2, i.e. z^T H z >= |pi(z)|^(1/2).
//   W^1,p (eq. defA', the set A'_pi for m = 4):        P = |grad pi|^2 = (d_x pi)^2 + (d_y pi)^2,
//                                                      n = 3, i.e. |grad pi(z)|^2 <= (z^T M z)^3.
//
// Method (see detail/even_form_ellipse.hpp for the exposed internals):
//  1. canonical frame: rotate so that the maximum of |P| on the unit circle is at e_x and divide
//     P by that maximum (then the unit disc is the largest inscribed disc; everything below is
//     rotation-covariant by construction and homogeneous: H(lambda P) = lambda^(1/n) H(P));
//  2. write H = s G with G = exp(X), X = [[p, q], [q, -p]] (det G = 1, eigenvalues e^(+-t),
//     t = |(p, q)|); for fixed G the least admissible s is explicit:
//        s(G) = max( N(G)^(1/n), r e^t ),   N(G) = max_{|w| = 1} |P(G^(-1/2) w)|,
//     N(G) the maximum of a trigonometric polynomial of degree 2n, found by 32 samples and
//     Newton refinement on every interval where a higher peak may lie (Bernstein's inequality
//     bounds the error of the cubic Hermite interpolant, the refinement makes it exact to
//     rounding); for L^p, a square P = +-(z^T S z)^2 has the closed form H = |S| (no search);
//  3. start points, globally: the sampled relaxation (ellipse_hull.hpp) keeps the constraint on
//     64 directions only; it is linear in H while det H is concave, so its minimum is at one of
//     the vertices of the feasible polyhedron, the faces of the upper convex hull of the lifted
//     samples: all of them are known, and the ones of least det (one per set of contacts) are
//     the start points, least det first, as long as they are below the best optimum found;
//  4. from each start, Newton's method on the contact points of the ellipse (ellipse_contacts.hpp:
//     three tangent contacts, or two conjugate ones, with the KKT multipliers of min det H >= 0)
//     from the vertex's own samples, then re-centred on each improvement, with a line search along
//     the descent direction of the near-active contacts when no configuration converges. A point
//     that meets the optimality conditions (and whose exact least admissible multiple is itself)
//     is final; otherwise (rare) Nelder-Mead finishes from there. When the optimum found is far
//     above the relaxation's bound (an ellipse too elongated for 64 uniform directions), phases
//     3-4 are repeated in its frame. A relative tie-break 1e-9 t prefers the roundest of
//     (near-)equal ellipses, as Remark overfitting of the thesis advises (x^2 y^2 has a whole
//     family of optimal ellipses: the disc is returned).
// Degenerate forms (multiple roots: x^4, x^3 y, x^2 y^2) are handled by the same search: the
// floor r > 0 bounds t by log(1/r), so the result is always finite, SPD and >= r Id. A quartic
// with a root of multiplicity >= 3 up to rounding is first written in the frame of that root
// with its rounding-level coefficients set to zero (snap_multiple_root below).
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "anisometric/detail/even_form_ellipse.hpp"
#include "anisometric/shape_matrix.hpp"
#include "ellipse_contacts.hpp"
#include "ellipse_hull.hpp"

namespace anisometric {
namespace detail {
namespace {

constexpr int kSamples = 32;     // samples of [0, pi) for the maximum on the circle
constexpr int kRays = 6;        // directions of the long axis in the ray scan (every 30 degrees)
constexpr int kHullStarts = 8;  // vertices of the sampled relaxation kept as start points
// det of the optimum over the relaxation's least det beyond which the frame is refined
constexpr double kRelaxationGap = 0.02;
// vertices up to this much above the best optimum found are refined too (two optima closer than
// the sampling, e.g. a contact on either of two close peaks of the sextic, may swap their order)
constexpr double kPolishMargin = 0.0;
constexpr double kTieBreak = 1e-9;
constexpr double kPi = 3.14159265358979323846;

// |(a, b)| without hypot's overflow care (slow in glibc): every argument here is below 1e150
// (canonical coefficients times stretches e^(3t) <= 1e90, t <= log 1e30).
double norm(double a, double b) { return std::sqrt(a * a + b * b); }

struct SampleTable {
  double cs[kSamples], sn[kSamples];
  SampleTable() {
    for (int k = 0; k < kSamples; ++k) cs[k] = std::cos(kPi * k / kSamples), sn[k] = std::sin(kPi * k / kSamples);
  }
};
const SampleTable& samples() {
  static const SampleTable table;
  return table;
}

}  // namespace

namespace {

// P o m for a form of degree D (plain coefficients q): the powers of the two linear forms
// m00 x + m01 y and m10 x + m11 y as coefficient arrays, then the sum of q_i X^(D-i) Y^i
// (the same products in the same order for every degree; D a constant: no loop bounds to test).
template <int D>
void compose_degree(const double* q, const Mat2& m, double* r) {
  double X[D + 1][D + 1], Y[D + 1][D + 1];
  X[0][0] = Y[0][0] = 1;
#pragma GCC unroll 7
  for (int k = 1; k <= D; ++k) {
    X[k][0] = X[k - 1][0] * m.m00, Y[k][0] = Y[k - 1][0] * m.m10;
#pragma GCC unroll 7
    for (int j = 1; j < k; ++j) {
      X[k][j] = X[k - 1][j] * m.m00 + X[k - 1][j - 1] * m.m01;
      Y[k][j] = Y[k - 1][j] * m.m10 + Y[k - 1][j - 1] * m.m11;
    }
    X[k][k] = X[k - 1][k - 1] * m.m01, Y[k][k] = Y[k - 1][k - 1] * m.m11;
  }
  for (int i = 0; i <= D; ++i) r[i] = 0;
#pragma GCC unroll 7
  for (int i = 0; i <= D; ++i) {
    if (q[i] == 0) continue;
    const int a = D - i, b = i;  // q_i X^a Y^b
#pragma GCC unroll 7
    for (int j = 0; j <= a; ++j) {
      const double qx = q[i] * X[a][j];
#pragma GCC unroll 7
      for (int k = 0; k <= b; ++k) r[j + k] += qx * Y[b][k];
    }
  }
}

}  // namespace

EvenForm EvenForm::compose(const Mat2& m) const {
  EvenForm r;
  r.deg = deg;
  if (deg == 4) {
    compose_degree<4>(q, m, r.q);
    return r;
  }
  if (deg == 6) {
    compose_degree<6>(q, m, r.q);
    return r;
  }
  // other degrees (not used by the P3 shapes): the same construction with runtime bounds
  double X[7][7] = {}, Y[7][7] = {};
  X[0][0] = Y[0][0] = 1;
  for (int k = 1; k <= deg; ++k)
    for (int j = 0; j <= k; ++j) {
      X[k][j] = (j < k ? X[k - 1][j] * m.m00 : 0.0) + (j > 0 ? X[k - 1][j - 1] * m.m01 : 0.0);
      Y[k][j] = (j < k ? Y[k - 1][j] * m.m10 : 0.0) + (j > 0 ? Y[k - 1][j - 1] * m.m11 : 0.0);
    }
  for (int i = 0; i <= deg; ++i) {
    if (q[i] == 0) continue;
    const int a = deg - i, b = i;
    for (int j = 0; j <= a; ++j)
      for (int k = 0; k <= b; ++k) r.q[j + k] += q[i] * X[a][j] * Y[b][k];
  }
  return r;
}

namespace {

// Newton on T'(phi) = 0 from phi (T = f on the circle), best updated with every iterate (c, s,
// t0: the point phi and T there, reused by the next step). Where |T| is not concave (a start
// between two close peaks, or at the foot of a narrow one) a quarter-spacing step up the slope
// of |T| replaces the Newton step.
void refine_peak(const EvenForm& f, const EvenForm& d1, const EvenForm& d2, double phi, CircleMax& best) {
  double c = std::cos(phi), s = std::sin(phi), t0 = f(c, s);
  if (std::fabs(t0) > best.value) best = {std::fabs(t0), c, s};
  for (int it = 0; it < 6; ++it) {
    const double t1 = d1(c, s), t2 = d2(c, s);
    const double step = t2 * t0 < 0 ? std::clamp(-t1 / t2, -kPi / kSamples, kPi / kSamples)
                                    : std::copysign(0.25 * kPi / kSamples, t1 * t0);
    phi += step;
    c = std::cos(phi), s = std::sin(phi), t0 = f(c, s);
    if (std::fabs(t0) > best.value) best = {std::fabs(t0), c, s};
    if (std::fabs(step) < 1e-15) break;
  }
}

// The largest |p| on [0, h] of the cubic Hermite interpolant p of the values v0, v1 and the
// slopes g0, g1 at the ends, and where it is reached (value, position in [0, h]).
struct HermiteMax {
  double value, at;
};
HermiteMax hermite_max_abs(double v0, double v1, double g0, double g1, double h) {
  const double delta = (v1 - v0) / h, c2 = (3 * delta - 2 * g0 - g1) / h, c3 = (g0 + g1 - 2 * delta) / (h * h);
  HermiteMax best = std::fabs(v0) >= std::fabs(v1) ? HermiteMax{std::fabs(v0), 0} : HermiteMax{std::fabs(v1), h};
  auto consider = [&](double x) {
    if (!(x > 0 && x < h)) return;
    const double p = std::fabs(v0 + x * (g0 + x * (c2 + x * c3)));
    if (p > best.value) best = {p, x};
  };
  // p'(x) = g0 + 2 c2 x + 3 c3 x^2 = 0
  const double qa = 3 * c3, qb = 2 * c2, disc = qb * qb - 4 * qa * g0;
  if (qa == 0) {
    if (qb != 0) consider(-g0 / qb);
  } else if (disc >= 0) {
    const double r = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));  // no cancellation
    if (r != 0) consider(r / qa), consider(g0 / r);
  }
  return best;
}

}  // namespace

// T is a trigonometric polynomial of degree deg <= 6 and period pi, |T''| <= deg^2 M and
// |T''''| <= deg^4 M (Bernstein, M = max |T|). On each interval between samples (h = pi/32) the
// cubic Hermite interpolant of T and T' is within deg^4 M h^4 / 384 of T, so an interval whose
// interpolant stays below best - deg^4 M h^4 / 384 holds no higher peak (M <= max_k |v_k| /
// (1 - deg^2 h^2 / 8) by the bound on T''). The interval of the highest interpolant is refined
// first (Newton from the interpolant's maximum), then every interval that may hold a higher
// peak. (Intervals, not only the sampled local maxima: two peaks closer than h, as the contacts
// of an optimal ellipse can be, may show as one.)
CircleMax max_abs_on_circle(const EvenForm& f) {
  const SampleTable& tab = samples();
  const EvenForm d1 = angular_derivative(f), d2 = angular_derivative(d1);
  double v[kSamples + 1], g[kSamples + 1];
  int top = 0;
  for (int k = 0; k < kSamples; ++k) {
    v[k] = f(tab.cs[k], tab.sn[k]), g[k] = HUGE_VAL;  // the slopes only where needed (below)
    if (std::fabs(v[k]) > std::fabs(v[top])) top = k;
  }
  v[kSamples] = v[0];  // T(phi + pi) = T(phi): the even degree
  auto slope = [&](int k) {  // T'(phi_k), k <= kSamples
    const int i = k == kSamples ? 0 : k;
    if (g[i] == HUGE_VAL) g[i] = d1(tab.cs[i], tab.sn[i]);
    return g[i];
  };
  CircleMax best{std::fabs(v[top]), tab.cs[top], tab.sn[top]};
  if (v[top] == 0) return best;
  const double h = kPi / kSamples, d2h2 = f.deg * f.deg * h * h;
  const double error = d2h2 * d2h2 / 384 * best.value / (1 - d2h2 / 8);
  // by the bound on T'' first (an interval's maximum is within deg^2 M h^2 / 8 of its higher
  // end): the interpolant only where that leaves room for a peak above the highest sample
  const double coarse = d2h2 / 8 * best.value / (1 - d2h2 / 8);
  HermiteMax in[kSamples];
  int first = top;  // the interval after the highest sample is never skipped
  for (int k = 0; k < kSamples; ++k) {
    const bool skip = std::fmax(std::fabs(v[k]), std::fabs(v[k + 1])) + coarse < best.value;
    in[k] = skip ? HermiteMax{-1, 0} : hermite_max_abs(v[k], v[k + 1], slope(k), slope(k + 1), h);
  }
  for (int k = 0; k < kSamples; ++k)
    if (in[k].value > in[first].value) first = k;
  refine_peak(f, d1, d2, h * first + in[first].at, best);
  for (int k = 0; k < kSamples; ++k)
    if (k != first && !(in[k].value + error <= best.value)) refine_peak(f, d1, d2, h * k + in[k].at, best);
  return best;
}

namespace {

// max_{|w|=1} (w^T A w + g.w) for A = [[c, s], [s, -c]] (eigenvalues +-rho): the boundary
// trust-region problem. Stationarity (l Id - A) w = g / 2 gives, in A's eigenbasis,
// w = (g1 / (2 (l - rho)), g2 / (2 (l + rho))) with l the root in (rho, rho + |g|/2] of |w(l)| = 1
// (|w| decreases there): safeguarded Newton on 1/|w(l)| - 1. When that root is closer to rho
// than rounding resolves (g1 ~ 0, the "hard case"), l = rho and w1 completes w to the circle.
double max_quadratic_on_circle(double c, double s, double gx, double gy) {
  const double rho = norm(c, s);
  double ex = 1, ey = 0;  // eigenvector of +rho: half the angle of (c, s)
  if (rho > 0) {
    const double c2 = c / rho, s2 = s / rho;
    if (c2 >= 0) ex = std::sqrt(0.5 * (1 + c2)), ey = s2 / (2 * ex);
    else ey = std::copysign(std::sqrt(0.5 * (1 - c2)), s2), ex = s2 / (2 * ey);
  }
  const double g1 = ex * gx + ey * gy, g2 = -ey * gx + ex * gy;
  const double gn = norm(g1, g2);
  if (gn == 0) return rho;
  auto value = [&](double w1, double w2) { return rho * (w1 * w1 - w2 * w2) + g1 * w1 + g2 * w2; };
  // unknown d = l - rho in (0, |g|/2] (no cancellation in l - rho near the hard case)
  const double d0 = 1e-300 + 1e-30 * gn;
  const double a0 = std::fabs(g1) / d0, b0 = std::fabs(g2) / (d0 + 2 * rho);  // 2 |w(d0)|
  if (rho > 0 && a0 <= 2 && b0 <= 2 && a0 * a0 + b0 * b0 <= 4) {                 // hard case
    const double w2 = g2 / (4 * rho);
    return value(std::copysign(std::sqrt(std::fmax(0.0, 1 - w2 * w2)), g1), w2);
  }
  // 1/|w(d)| - 1 is concave and increasing in d: Newton from the left of the root (d = |g1|/2,
  // where |w| >= 1) increases monotonically to it; the bracket only guards rounding.
  double lo = 0, hi = 0.5 * gn, d = std::fmax(0.5 * std::fabs(g1), d0);
  for (int it = 0; it < 40 && hi - lo > 1e-15 * hi; ++it) {
    const double a = g1 / d, b = g2 / (d + 2 * rho), n = 0.5 * std::sqrt(a * a + b * b);
    (n > 1 ? lo : hi) = d;
    if (std::fabs(n - 1) <= 4e-16) break;  // |w| = 1 to rounding: w / |w| below is exact enough
    // dn/dd = -(a^2 / d + b^2 / (d + 2 rho)) / (4 n); Newton on 1/n - 1
    const double dn = -(a * a / d + b * b / (d + 2 * rho)) / (4 * n);
    double next = d + (1 / n - 1) * n * n / dn;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::fabs(next - d) <= 1e-15 * d;
    d = next;
    if (done) break;
  }
  const double w1 = g1 / (2 * d), w2 = g2 / (2 * (d + 2 * rho)), nw = std::sqrt(w1 * w1 + w2 * w2);
  return value(w1 / nw, w2 / nw);
}

}  // namespace

// max_{|z|=1} |P(z)| for a quartic in closed form: with psi = 2 phi, P(cos phi, sin phi) =
// c0 + c1 cos psi + s1 sin psi + c2 cos 2psi + s2 sin 2psi, a quadratic function of
// w = (cos psi, sin psi) on the unit circle.
// The extremum on the side of c0's sign is solved first: with |Q| <= rho + |g| for the harmonic
// part Q = P - c0 (rho = |(c2, s2)|, g = (c1, s1)), it is the answer whenever it bounds the
// other side, and the second trust-region problem is skipped.
double max_abs_quartic_on_circle(const EvenForm& f) {
  const double* q = f.q;
  const double c0 = (3 * q[0] + q[2] + 3 * q[4]) / 8, c1 = (q[0] - q[4]) / 2, s1 = (q[1] + q[3]) / 4;
  const double c2 = (q[0] - q[2] + q[4]) / 8, s2 = (q[1] - q[3]) / 8;
  const double bound = std::fabs(c0) + norm(c2, s2) + norm(c1, s1);  // |c0| + rho + |g|
  if (c0 >= 0) {
    const double top = c0 + max_quadratic_on_circle(c2, s2, c1, s1);  // max P
    if (top >= 0 && top >= bound - 2 * c0) return top;                 // -min P <= -c0 + rho + |g|
    return std::fmax(std::fabs(top), std::fabs(c0 - max_quadratic_on_circle(-c2, -s2, -c1, -s1)));
  }
  const double bottom = c0 - max_quadratic_on_circle(-c2, -s2, -c1, -s1);  // min P
  if (bottom <= 0 && -bottom >= bound + 2 * c0) return -bottom;              // max P <= c0 + rho + |g|
  return std::fmax(std::fabs(bottom), std::fabs(c0 + max_quadratic_on_circle(c2, s2, c1, s1)));
}

namespace {

struct Problem {
  EvenForm P;  // canonical: max |P| on the unit circle = 1
  int n = 2;
  double r = 0;  // floor H >= r Id (canonical units), 0 < r <= 1
  bool snapped = false;  // P has exact zero coefficients (a root of multiplicity >= 3 on an axis)
};

double root_n(double v, int n) { return n == 2 ? std::sqrt(v) : std::cbrt(v); }

// The unit eigenvector u = (cos theta, sin theta) of X = [[p, q], [q, -p]] for the eigenvalue +t
// (half-angle formulas, as in sym2.hpp's eigen): G = exp(X) = e^t u u^T + e^-t v v^T.
void axis_of(double p, double q, double t, double& cs, double& sn) {
  if (t == 0) {
    cs = 1, sn = 0;
    return;
  }
  const double c2 = p / t, s2 = q / t;
  if (c2 >= 0) {
    cs = std::sqrt(0.5 * (1 + c2));
    sn = s2 / (2 * cs);
  } else {
    sn = std::copysign(std::sqrt(0.5 * (1 - c2)), s2);
    cs = s2 / (2 * sn);
  }
}

// The same for a quartic, without trigonometric calls: on the circle, with psi = 2 phi,
// P = c0 + c1 cos psi + s1 sin psi + c2 cos 2psi + s2 sin 2psi; the rotation R(theta) shifts
// psi by 2 theta, and (cos 2theta, sin 2theta) = (p, q) / t. Back to plain coefficients
// (q0 = c0 + c1 + c2, q1 = 2 s1 + 4 s2, q2 = 2 (c0 - 3 c2), q3 = 2 s1 - 4 s2, q4 = c0 - c1 + c2),
// stretch q_i by e^((i - 2) t), and the circle maximum in closed form.
double stretched_max_quartic(const EvenForm& P, double p, double q, double t, double e) {
  const double* a = P.q;
  const double c0 = (3 * a[0] + a[2] + 3 * a[4]) / 8, c1 = (a[0] - a[4]) / 2, s1 = (a[1] + a[3]) / 4;
  const double c2 = (a[0] - a[2] + a[4]) / 8, s2 = (a[1] - a[3]) / 8;
  const double k2 = t > 0 ? p / t : 1, n2 = t > 0 ? q / t : 0;  // cos, sin of 2 theta
  const double k4 = k2 * k2 - n2 * n2, n4 = 2 * k2 * n2;
  const double r1 = c1 * k2 + s1 * n2, u1 = s1 * k2 - c1 * n2;  // harmonics of P o R
  const double r2 = c2 * k4 + s2 * n4, u2 = s2 * k4 - c2 * n4;
  const double ie = 1 / e;
  EvenForm f;
  f.q[0] = (c0 + r1 + r2) * ie * ie;
  f.q[1] = (2 * u1 + 4 * u2) * ie;
  f.q[2] = 2 * (c0 - 3 * r2);
  f.q[3] = (2 * u1 - 4 * u2) * e;
  f.q[4] = (c0 - r1 + r2) * e * e;
  return max_abs_quartic_on_circle(f);
}

// N(G) = max_{|w|=1} |P(G^(-1/2) w)| = max_{|w|=1} |(P o R o D)(w)| with R = [u v] and
// D = diag(e^(-t/2), e^(t/2)): the rotation back is absorbed by the circle, and D multiplies
// the coefficient q_i of P o R by e^((i - deg/2) t) exactly (no cancellation at large t).
// rough: for the sextic, the largest of 16 samples without refinement (a lower bound within a
// few percent, for ranking the scan's points only). t = |(p, q)| and e = e^t are the caller's.
double stretched_max(const Problem& pb, double p, double q, double t, double e, bool rough) {
  // The harmonic form loses ~1e-16 e^(2t) to cancellation in the coefficients that the stretch
  // amplifies: used up to t = 4 (3e-13), the direct composition beyond.
  if (pb.P.deg == 4 && t <= 4) return stretched_max_quartic(pb.P, p, q, t, e);
  double cs, sn;
  axis_of(p, q, t, cs, sn);
  EvenForm f = pb.P.compose({cs, -sn, sn, cs});
  double w = std::pow(e, -0.5 * f.deg);
  for (int i = 0; i <= f.deg; ++i, w *= e) f.q[i] *= w;
  if (f.deg == 4) return max_abs_quartic_on_circle(f);
  if (!rough) return max_abs_on_circle(f).value;
  const SampleTable& tab = samples();
  double m = 0;
  for (int k = 0; k < kSamples; k += 2) m = std::fmax(m, std::fabs(f(tab.cs[k], tab.sn[k])));
  return m;
}

double scale_of(const Problem& pb, double p, double q, bool rough = false) {
  const double t = norm(p, q), e = std::exp(t);
  return std::fmax(root_n(stretched_max(pb, p, q, t, e, rough), pb.n), pb.r * e);
}

double objective(const Problem& pb, double p, double q, bool rough = false) {
  return scale_of(pb, p, q, rough) * (1 + kTieBreak * norm(p, q));
}

struct Point {
  double p = 0, q = 0, f = HUGE_VAL;
  bool certified = false;  // meets the local optimality conditions (ellipse_contacts.hpp)
};

Point nelder_mead(const Problem& pb, Point start, double size) {
  Point s[3] = {start, {start.p + size, start.q, 0}, {start.p, start.q + size, 0}};
  s[1].f = objective(pb, s[1].p, s[1].q);
  s[2].f = objective(pb, s[2].p, s[2].q);
  auto at = [&](double p, double q) { return Point{p, q, objective(pb, p, q)}; };
  for (int it = 0; it < 150; ++it) {
    std::sort(s, s + 3, [](const Point& a, const Point& b) { return a.f < b.f; });
    const double d1p = s[1].p - s[0].p, d1q = s[1].q - s[0].q, d2p = s[2].p - s[0].p, d2q = s[2].q - s[0].q;
    const double diam2 = std::fmax(d1p * d1p + d1q * d1q, d2p * d2p + d2q * d2q);
    // det H = s^2 known to 2e-12 relative, or the simplex below 1e-10
    if (s[2].f - s[0].f <= 1e-12 * s[0].f || diam2 < 1e-20) break;
    const double cp = 0.5 * (s[0].p + s[1].p), cq = 0.5 * (s[0].q + s[1].q);
    const Point refl = at(2 * cp - s[2].p, 2 * cq - s[2].q);
    if (refl.f < s[0].f) {
      const Point exp = at(3 * cp - 2 * s[2].p, 3 * cq - 2 * s[2].q);
      s[2] = exp.f < refl.f ? exp : refl;
    } else if (refl.f < s[1].f) {
      s[2] = refl;
    } else {
      const bool outside = refl.f < s[2].f;
      const Point con = outside ? at(cp + 0.5 * (refl.p - cp), cq + 0.5 * (refl.q - cq))
                                : at(cp + 0.5 * (s[2].p - cp), cq + 0.5 * (s[2].q - cq));
      if (con.f < (outside ? refl.f : s[2].f)) {
        s[2] = con;
      } else {  // shrink towards the best
        for (int k = 1; k < 3; ++k) s[k] = at(0.5 * (s[0].p + s[k].p), 0.5 * (s[0].q + s[k].q));
      }
    }
  }
  return *std::min_element(s, s + 3, [](const Point& a, const Point& b) { return a.f < b.f; });
}


// The problem seen from a start point G = exp(X), X = [[p, q], [q, -p]]: with z = R D w
// (R = [u v] the axes of G, D = diag(e^(-t/2), e^(t/2))), the form is F = P o R o D (the
// coefficient q_i of P o R times e^((i - deg/2) t), as in stretched_max) and the floor
// r |z|^2 = w^T (r D^2) w.
ContactProblem problem_at(const Problem& pb, double p, double q, double& cs, double& sn) {
  const double t = norm(p, q);
  axis_of(p, q, t, cs, sn);
  ContactProblem cp;
  cp.n = pb.n;
  cp.F = pb.P.compose({cs, -sn, sn, cs});
  const double e = std::exp(t);
  double w = std::pow(e, -0.5 * cp.F.deg);
  for (int i = 0; i <= cp.F.deg; ++i, w *= e) cp.F.q[i] *= w;
  cp.d1 = angular_derivative(cp.F);
  cp.d2 = angular_derivative(cp.d1);
  cp.K = {pb.r / e, 0, pb.r * e};
  tabulate(cp);
  return cp;
}

// Starting contacts in the working frame: the sampled local maxima of |F|^(1/n) and the floor's
// maximum w = (0, 1), the strongest first.
// (the samples pi k / kSamples are the even directions of the tabulated ones)
int contact_guesses(const ContactProblem& cp, ContactGuess* out) {
  static_assert(kDirections == 2 * kSamples);
  double v[kSamples];
  for (int k = 0; k < kSamples; ++k) v[k] = cp.form_abs[2 * k];
  int n = 0;
  for (int k = 0; k < kSamples; ++k) {
    const double prev = v[(k + kSamples - 1) % kSamples], next = v[(k + 1) % kSamples];
    if (v[k] > 0 && v[k] >= prev && v[k] > next) out[n++] = {kPi * k / kSamples, false, root_n(v[k], cp.n)};
  }
  out[n++] = {0.5 * kPi, true, cp.K.c};
  for (int i = 1; i < n; ++i)  // insertion sort by decreasing value
    for (int j = i; j > 0 && out[j].value > out[j - 1].value; --j) std::swap(out[j], out[j - 1]);
  return n;
}

// A matrix H~ of the working frame back to the parameters (p, q) of the canonical frame:
// H = R D^(-1) H~ D^(-1) R^T, det H = det H~ (no cancellation), the axis of D^(-1) H~ D^(-1)
// rotated by R (angles doubled).
bool parameters_of(const Sym2& h, double p, double q, Point& out) {
  const double t = norm(p, q), e = std::exp(0.5 * t);
  const Sym2 m{h.a * e * e, h.b, h.c / (e * e)};
  const double det = h.det(), half = 0.5 * (m.a - m.c), rad = norm(half, m.b);
  if (!(det > 0) || !std::isfinite(rad)) return false;
  const double l1 = 0.5 * (m.a + m.c) + rad, l2 = det / l1;
  const double tn = 0.5 * std::log(l1 / l2);
  if (!(tn >= 0) || !std::isfinite(tn)) return false;
  const double c2 = rad > 0 ? half / rad : 1, s2 = rad > 0 ? m.b / rad : 0;
  const double k2 = t > 0 ? p / t : 1, n2 = t > 0 ? q / t : 0;
  out.p = tn * (c2 * k2 - s2 * n2), out.q = tn * (c2 * n2 + s2 * k2);
  return true;
}

// A certified candidate (optimality conditions met on the 64 directions of its frame) whose
// exact least admissible multiple is larger than itself has a contact between those directions
// (two close peaks of |F| seen as one): it is not a local optimum, the search goes on.
bool exactly_admissible(const Point& pt, const Sym2& h) {
  const double s = pt.f / (1 + kTieBreak * norm(pt.p, pt.q));
  return s * s <= h.det() * (1 + 1e-9);
}

// When Newton finds no better configuration (the start is far from the optimum: contacts that
// are not yet local maxima), a line search along the descent direction of the near-active
// contacts: in the working frame, log(W_j / q_j) for G~ = exp(X~) decreases at the rate
// (cos 2phi_j, sin 2phi_j) . X~; the directions are weighted by (W_j / W_max)^30.
Point descend(const Problem& pb, const Point& start, const ContactGuess* g, int ng) {
  double dx = 0, dy = 0, top = 0;
  for (int k = 0; k < ng; ++k) top = std::fmax(top, g[k].value);
  for (int k = 0; k < ng; ++k) {
    const double w = std::pow(g[k].value / top, 30);
    dx += w * std::cos(2 * g[k].phi), dy += w * std::sin(2 * g[k].phi);
  }
  const double len = norm(dx, dy);
  if (!(len > 0.05)) return start;
  dx /= len, dy /= len;
  Point best = start;
  for (double step = 0.05; step <= 4; step *= 2) {
    const double ch = std::cosh(step), sh = std::sinh(step);
    Point pt;
    if (!parameters_of({ch + sh * dx, sh * dy, ch - sh * dx}, start.p, start.q, pt)) break;
    pt.f = objective(pb, pt.p, pt.q);
    if (!(pt.f < best.f)) break;
    best = pt;
  }
  return best;
}

// Phase 4: Newton on the contacts (ellipse_contacts.hpp) from a start point; every candidate
// is rescaled to its least admissible multiple by the objective, the best is kept.
Point refine_once(const Problem& pb, const Point& start) {
  double cs, sn;
  const ContactProblem cp = problem_at(pb, start.p, start.q, cs, sn);
  ContactGuess guesses[kSamples + 1];
  const int ng = contact_guesses(cp, guesses);
  Sym2 cand[kMaxCandidates];
  int certified = -1;
  const int nc = contact_candidates(cp, guesses, ng, cand, certified);
  Point best{0, 0, HUGE_VAL};
  for (int k = 0; k < nc; ++k) {
    Point pt;
    if (!parameters_of(cand[k], start.p, start.q, pt)) continue;
    pt.f = objective(pb, pt.p, pt.q);
    pt.certified = k == certified && exactly_admissible(pt, cand[k]);
    if (pt.f < best.f || (pt.certified && pt.f <= best.f * (1 + 1e-12))) best = pt;
  }
  if (best.certified && best.f <= start.f * (1 + 1e-12)) return best;
  return best.f < start.f ? best : descend(pb, start, guesses, ng);
}

Point refine(const Problem& pb, Point start) {
  for (int round = 0; round < 6 && !start.certified; ++round) {
    const Point next = refine_once(pb, start);
    const bool done = !(next.f < start.f * (1 - 1e-13));
    start = next;
    if (done) break;
  }
  if (!start.certified) {  // fallback: Nelder-Mead from there
    start = nelder_mead(pb, start, std::fmax(0.1, 0.25 * norm(start.p, start.q)));
  }
  return start;
}

// Newton on the contacts in the working frame of cp (the start point (p0, q0)) from the three
// samples on a vertex's plane (a sample is a floor contact where the floor is the larger
// constraint), then refine from the best candidate met (or from the vertex itself).
Point polish_vertex(const Problem& pb, const ContactProblem& cp, double p0, double q0, const HullVertex& v) {
  ContactGuess g[3];
  int ng = 0;
  for (int i = 0; i < 3; ++i) {
    // at[] increasing: two neighbouring samples (next = k + 1, or wrapping) stand for one contact
    // between them
    const int k = v.at[i], next = v.at[(i + 1) % 3];
    const bool pair = (next - k + kDirections) % kDirections == 1;
    if (i > 0 && (k - v.at[i - 1]) == 1) continue;                                   // merged with the previous
    if (i == 0 && (v.at[0] - v.at[2] + kDirections) % kDirections == 1) continue;  // with the last
    g[ng++] = {kPi * (k + (pair ? 0.5 : 0.0)) / kDirections, cp.floor_quad[k] > root_n(cp.form_abs[k], pb.n), 1.0};
  }
  Sym2 cand[kMaxCandidates];
  int certified = -1;
  const int nc = contact_candidates(cp, g, ng, cand, certified);
  Point best;
  if (parameters_of(v.h, p0, q0, best)) best.f = objective(pb, best.p, best.q);
  for (int k = 0; k < nc; ++k) {
    Point pt;
    if (!parameters_of(cand[k], p0, q0, pt)) continue;
    pt.f = objective(pb, pt.p, pt.q);
    pt.certified = k == certified && exactly_admissible(pt, cand[k]);
    if (pt.f < best.f || (pt.certified && pt.f <= best.f * (1 + 1e-12))) best = pt;
  }
  return best.f < HUGE_VAL ? refine(pb, best) : best;
}

// Directions d where |P| has a sampled local minimum on the circle (the (near-)roots of P): an
// ellipse elongated along d is where multiple roots allow large aspect ratios (x^4, x^3 y).
// Returned as the angle beta = 2 angle(d_perp) of the ray in the (p, q) plane.
int root_rays(const EvenForm& f, double* beta) {
  const SampleTable& tab = samples();
  double v[kSamples];
  for (int k = 0; k < kSamples; ++k) v[k] = std::fabs(f(tab.cs[k], tab.sn[k]));
  const EvenForm d1 = angular_derivative(f), d2 = angular_derivative(d1);
  int n = 0;
  for (int k = 0; k < kSamples && n < 6; ++k) {
    const double prev = v[(k + kSamples - 1) % kSamples], next = v[(k + 1) % kSamples];
    if (!(v[k] <= prev && v[k] <= next) || v[k] >= 0.5) continue;
    // Newton on T'(phi) = 0 (a root of T is also a critical point of T^2: use T itself there)
    double phi = kPi * k / kSamples;
    for (int it = 0; it < 6; ++it) {
      const double c = std::cos(phi), s = std::sin(phi);
      const double t0 = f(c, s), t1 = d1(c, s), t2 = d2(c, s);
      // minimise T^2: (T^2)' = 2 T T', (T^2)'' = 2 (T'^2 + T T'')
      const double g = t0 * t1, h = t1 * t1 + t0 * t2;
      if (!(h > 0)) break;
      const double step = std::clamp(-g / h, -kPi / kSamples, kPi / kSamples);
      phi += step;
      if (std::fabs(step) < 1e-16) break;
    }
    beta[n++] = 2 * (phi + 0.5 * kPi);
  }
  return n;
}

// The local search of the first implementation, for the forms where the relaxation's vertices
// are far out (see minimise): a ray scan (fixed rays and rays along the near-roots of P), then
// Newton on the contacts from the best ray points.
Point ray_search(const Problem& pb) {
  const double tmax = std::log(1 / pb.r);
  Point center{0, 0, objective(pb, 0, 0)};
  double betas[kRays + 6];
  for (int j = 0; j < kRays; ++j) betas[j] = 2 * kPi * j / kRays;
  const int nrays = std::min(kRays + root_rays(pb.P, betas + kRays), kRays + 6);
  Point best_on_ray[kRays + 6];
  for (int j = 0; j < nrays; ++j) {
    const double beta = betas[j], cb = std::cos(beta), sb = std::sin(beta);
    double prev = center.f;
    int rises = 0;
    for (double t = 0.25;; t = std::fmin(2 * t, tmax)) {
      const Point pt{t * cb, t * sb, objective(pb, t * cb, t * sb, true)};
      if (pt.f < best_on_ray[j].f) best_on_ray[j] = pt;
      rises = pt.f > prev ? rises + 1 : 0;
      prev = pt.f;
      if (rises >= 2 || t >= tmax) break;
    }
  }
  for (int i = 1; i < nrays; ++i)  // insertion sort by increasing objective
    for (int j = i; j > 0 && best_on_ray[j].f < best_on_ray[j - 1].f; --j) std::swap(best_on_ray[j], best_on_ray[j - 1]);
  // Newton on the contacts from the best ray point (its objective now exact: the quartic's scan
  // values are exact already); the centre and the next two ray points are refined too when they
  // lie below that local optimum (another basin). The sextic's rough value is a lower bound of
  // the exact one (16 of the 32 samples that max_abs_on_circle refines): a point whose rough
  // value is not below the optimum found needs no exact value.
  auto exact = [&](Point& s) {
    if (pb.P.deg != 4) s.f = objective(pb, s.p, s.q);
  };
  exact(best_on_ray[0]);
  Point best = refine(pb, best_on_ray[0]);
  for (int j = -1; j < 2; ++j) {
    Point s = j < 0 ? center : best_on_ray[j + 1];
    if (!(s.f < best.f)) continue;
    if (j >= 0) exact(s);
    if (s.f < best.f) {
      const Point r = refine(pb, s);
      if (r.f < best.f) best = r;
    }
  }
  return center.f <= best.f ? center : best;
}

// The objective at t loses about eps e^(n t) relative to rounding: a rounding-level coefficient
// of P o R is multiplied by the stretch e^(n t) (n = deg / 2). A point replaces the best one only
// when it is lower by more than that: for the families of equal optima (x^2 y^2, (x^2 - y^2)^2)
// the rounding of a far member would otherwise beat the tie-break's preference for the roundest.
double rounding_allowance(const Problem& pb, const Point& pt) {
  return 1e-15 * std::exp(pb.n * norm(pt.p, pt.q));
}

// Phases 3 and 4 of the method: the global minimum of the sampled relaxation (ellipse_hull.hpp:
// the least det over the vertices of the polyhedron {z_i^T H z_i >= W(z_i)} of the 64 directions
// of a working frame), then Newton on the contacts from those vertices, the least det first; a
// vertex whose det is not below the best optimum refined so far starts no refinement (the
// relaxation only drops constraints: its vertices are not above the optima near them, up to
// sampling). The first frame is the canonical one. An optimum too anisotropic for 64 uniform
// directions shows as a gap between the relaxation's least det and the optimum found (or as no
// certified optimum): the relaxation is then solved again in the frame of that optimum, where
// the directions are uniform for its ellipse, at most twice.
Point hull_search(const Problem& pb, bool& far) {
  Point best{0, 0, objective(pb, 0, 0)};
  double p0 = 0, q0 = 0;
  for (int round = 0; round < 3; ++round) {
    double cs, sn;
    const ContactProblem cp = problem_at(pb, p0, q0, cs, sn);
    double w[kDirections];
    for (int i = 0; i < kDirections; ++i) w[i] = std::fmax(root_n(cp.form_abs[i], pb.n), cp.floor_quad[i]);
    HullVertex v[kHullStarts];
    // the floor is r Id in the canonical frame only (elsewhere it is kept by the samples alone)
    const int nv = sampled_vertices(w, round == 0 ? pb.r : 0.0, v, kHullStarts);
    for (int k = 0; k < nv && v[k].det < best.f * best.f * (1 + kPolishMargin); ++k) {
      const Point r = polish_vertex(pb, cp, p0, q0, v[k]);
      if (r.f < best.f * (1 - rounding_allowance(pb, r))) {
        best = r;
      } else if (r.f < best.f) {  // not conclusive: the ray search decides
        far = true;
        return best;
      }
    }
    const bool resolved = nv > 0 && best.certified && best.f * best.f <= v[0].det * (1 + kRelaxationGap);
    if (resolved || (best.p == p0 && best.q == q0)) break;
    p0 = best.p, q0 = best.q;
  }
  return best;
}

// The relaxation's optimum, completed by the ray search where it is not conclusive: no certified
// optimum (the disc kept, a degenerate form), or a far candidate lower only by rounding. A form
// with a root of multiplicity >= 3 (snapped) has its optimum elongated along that root, out of
// the relaxation's reach: the ray search alone (its rays along the near-roots of P).
Point minimise(const Problem& pb) {
  if (pb.snapped) return ray_search(pb);
  bool far = false;
  Point best = hull_search(pb, far);
  if (far || !best.certified) {
    const Point ray = ray_search(pb);
    if (ray.f < best.f) best = ray;
  }
  return best;
}

// The closed form for a square (L^p): P = +-Q^2 with Q(z) = z^T S z a quadratic form. Then
// |P|^(1/2) = |Q| and the optimum is H = |S| (the matrix absolute value). For S definite the
// constraint is H >= S. For S indefinite, with eigenvalues s1 > 0 > -s2, Q = 2 a b in the
// coordinates a, b = (s1^(1/2) x' -+ s2^(1/2) y') / 2^(1/2) of S's eigenbasis; there
// alpha a^2 + 2 beta a b + gamma b^2 >= 2 |a b| needs (alpha gamma)^(1/2) >= 1 + |beta|, so
// det H >= 1 with equality exactly on the family diag(s, 1/s) (x^2 y^2: Remark overfitting's
// whole family of optimal ellipses), whose roundest member s = 1 is diag(s1, s2) = |S|.
// Recognised to rounding (the canonical coefficients are O(1), |q0| = max |P| = 1), S not near
// singular (a quadruple root), and only where |S| meets the floor; otherwise false.
bool square_of_quadratic(const Problem& pb, Sym2& hc) {
  if (pb.n != 2 || pb.snapped) return false;
  const double* q = pb.P.q;
  const double sign = q[0] > 0 ? 1.0 : -1.0, a = std::sqrt(std::fabs(q[0]));
  if (!(a > 0.5)) return false;  // |q0| = 1 in the canonical frame
  // Q = a x^2 + b xy + c y^2: Q^2 = a^2 x^4 + 2ab x^3 y + (b^2 + 2ac) x^2 y^2 + 2bc x y^3 + c^2 y^4
  const double b = sign * q[1] / (2 * a), c = (sign * q[2] - b * b) / (2 * a);
  constexpr double kRounding = 1e-13;
  if (!(std::fabs(sign * q[3] - 2 * b * c) <= kRounding && std::fabs(sign * q[4] - c * c) <= kRounding)) return false;
  const Sym2 S{a, 0.5 * b, c};
  if (!(std::fabs(S.det()) > 1e-6)) return false;
  hc = abs(S);
  return eigen(hc).l2 >= pb.r;
}

}  // namespace

EllipseResult max_ellipse_in_sublevel(const EvenForm& P_in, int n, double ratio, bool rotate_to_max) {
  if (n != 2 && n != 3) throw std::invalid_argument("max_ellipse_in_sublevel: n must be 2 or 3");
  if (!(ratio > 0) || !(ratio <= 1))
    throw std::invalid_argument(fmt::format("max_ellipse_in_sublevel: ratio must be in (0, 1], got {}", ratio));
  for (int i = 0; i <= P_in.deg; ++i)
    if (!std::isfinite(P_in.q[i])) throw std::invalid_argument("max_ellipse_in_sublevel: non-finite coefficient");
  // Phase 1: scale by the largest coefficient (no overflow in the powers), then the canonical frame.
  double big = 0;
  for (int i = 0; i <= P_in.deg; ++i) big = std::fmax(big, std::fabs(P_in.q[i]));
  EllipseResult res;
  if (big == 0) return res;  // P = 0: every ellipse fits, mu = 0, H = 0
  EvenForm P = P_in;
  for (int i = 0; i <= P.deg; ++i) P.q[i] /= big;
  const CircleMax m0 = max_abs_on_circle(P);
  // R e_x = argmax (or R = Id: a snapped form keeps its exact zero coefficients)
  const Mat2 R = rotate_to_max ? Mat2{m0.x, -m0.y, m0.y, m0.x} : Mat2{};
  Problem pb;
  pb.P = rotate_to_max ? P.compose(R) : P;
  for (int i = 0; i <= pb.P.deg; ++i) pb.P.q[i] /= m0.value;
  pb.n = n;
  // Below 1e-30 the floor is raised to 1e-30 (cond(H) <= 1e60): the result stays >= ratio mu Id
  // and the stretch factors e^(3t) of the search stay far from overflow.
  pb.r = std::fmax(ratio, 1e-30);
  pb.snapped = !rotate_to_max;
  res.mu = root_n(big * m0.value, n);
  if (ratio >= 1) {
    res.h = Sym2::identity(res.mu);
    return res;
  }
  Sym2 Hc;
  if (square_of_quadratic(pb, Hc)) {
    const Eigen2 e = eigen(Hc);
    res.t = 0.5 * std::log(e.l1 / e.l2);
  } else {
    const Point opt = minimise(pb);
    res.t = norm(opt.p, opt.q);
    const double s = scale_of(pb, opt.p, opt.q);
    double cs, sn;
    axis_of(opt.p, opt.q, res.t, cs, sn);
    Hc = from_eigen(s * std::exp(res.t), s * std::exp(-res.t), cs, sn);
  }
  res.h = res.mu * congruence(Hc, R.transpose());  // H = R Hc R^T
  return res;
}

EvenForm gradient_square(const Quartic& pi) {
  // d_x pi = 4 (a, 3b, 3c, d), d_y pi = 4 (b, 3c, 3d, e) in plain coefficients
  const double u[4] = {4 * pi.a, 12 * pi.b, 12 * pi.c, 4 * pi.d};
  const double v[4] = {4 * pi.b, 12 * pi.c, 12 * pi.d, 4 * pi.e};
  EvenForm g;
  g.deg = 6;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) g.q[i + j] += u[i] * u[j] + v[i] * v[j];
  return g;
}

EvenForm as_form(const Quartic& pi) {
  EvenForm f;
  f.deg = 4;
  f.q[0] = pi.a, f.q[1] = 4 * pi.b, f.q[2] = 6 * pi.c, f.q[3] = 4 * pi.d, f.q[4] = pi.e;
  return f;
}

}  // namespace detail

namespace {
void check_finite(const Quartic& pi, const char* who) {
  if (!(std::isfinite(pi.a) && std::isfinite(pi.b) && std::isfinite(pi.c) && std::isfinite(pi.d) && std::isfinite(pi.e)))
    throw std::invalid_argument(std::string(who) + ": non-finite coefficient in the quartic pi");
}

// pi in a frame where its multiple roots are exact. A quartic with a root of multiplicity >= 3
// (I = J = 0, the forms where K_4 ~ (|I|^3 + J^2)^(1/6) vanishes, section secOptAniso5) has an
// unbounded optimum that only the floor bounds, and a rounding-level perturbation (a rotated
// x^4 or x^3 y) moves its roots by eps^(1/3) and the optimum far: such a pi, |I| <= 1e-12 |pi|^2
// and |J| <= 1e-12 |pi|^3, is written in the frame R = [u, u_perp] of its multiple linear factor
// u.z, pi o R = x^3 (a x + 4 b y), and its other coefficients are set to zero. u is read from a
// rank-one form l (u.z)^4, exactly to rounding: [[A + C, B + D], [B + D, C + E]] = l u u^T for
// (A, .., E) its coefficients; the form is the Hessian covariant (pi_xx pi_yy - pi_xy^2 ~ (u.z)^4
// for a triple root) or, for a quadruple root (covariant = 0), pi itself.
struct Framed {
  Quartic pi;
  Mat2 R;  // identity when pi is kept as it is
  bool snapped = false;
};
Framed snap_multiple_root(const Quartic& pi) {
  const double m = std::fmax(std::fmax(std::fabs(pi.a), std::fabs(pi.b)), std::fmax(std::fmax(std::fabs(pi.c), std::fabs(pi.d)), std::fabs(pi.e)));
  if (m == 0 || std::fabs(pi.invariant_i()) > 1e-12 * m * m || std::fabs(pi.invariant_j()) > 1e-12 * m * m * m) return {pi, {}, false};
  const Quartic p{pi.a / m, pi.b / m, pi.c / m, pi.d / m, pi.e / m};
  Quartic h{p.a * p.c - p.b * p.b, 0.5 * (p.a * p.d - p.b * p.c), (p.a * p.e + 2 * p.b * p.d - 3 * p.c * p.c) / 6,
            0.5 * (p.b * p.e - p.c * p.d), p.c * p.e - p.d * p.d};
  const bool quadruple = std::fmax(std::fabs(h.a), std::fabs(h.e)) + std::fabs(h.c) < 1e-8;
  if (quadruple) h = p;
  const Eigen2 ev = eigen(Sym2{h.a + h.c, h.b + h.d, h.c + h.e});
  // the eigenvalue of largest modulus carries u (l may be negative)
  const bool first = std::fabs(ev.l1) >= std::fabs(ev.l2);
  const double ux = first ? ev.cs : -ev.sn, uy = first ? ev.sn : ev.cs;
  const Mat2 R{ux, -uy, uy, ux};
  Quartic q = pi.compose(R);
  q.c = q.d = q.e = 0;
  if (quadruple) q.b = 0;
  return {q, R, true};
}

// H for pi from H' for pi o R: z^T H' z >= W(R z) for all z gives H = R H' R^T.
Sym2 unframe(const Sym2& h, const Framed& f) { return f.snapped ? congruence(h, f.R.transpose()) : h; }

}  // namespace

Sym2 shape_lp_p3_relative(const Quartic& pi, double ratio) {
  check_finite(pi, "shape_lp_p3_relative");
  const Framed f = snap_multiple_root(pi);
  return unframe(detail::max_ellipse_in_sublevel(detail::as_form(f.pi), 2, ratio, !f.snapped).h, f);
}

Sym2 shape_lp_p3(const Quartic& pi, double alpha) {
  check_finite(pi, "shape_lp_p3");
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw std::invalid_argument(fmt::format("shape_lp_p3: alpha must be a positive finite number, got {}", alpha));
  const Framed f = snap_multiple_root(pi);
  const double mu = largest_inscribed_disc(f.pi);
  if (alpha >= mu) return Sym2::identity(alpha);  // also pi = 0
  return unframe(detail::max_ellipse_in_sublevel(detail::as_form(f.pi), 2, alpha / mu, !f.snapped).h, f);
}

double largest_inscribed_disc(const Quartic& pi) {
  check_finite(pi, "largest_inscribed_disc");
  return std::sqrt(detail::max_abs_on_circle(detail::as_form(pi)).value);
}

Sym2 shape_w1p_p3(const Quartic& pi, double ratio) {
  check_finite(pi, "shape_w1p_p3");
  const Framed f = snap_multiple_root(pi);
  return unframe(detail::max_ellipse_in_sublevel(detail::gradient_square(f.pi), 3, ratio, !f.snapped).h, f);
}

}  // namespace anisometric
