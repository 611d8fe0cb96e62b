// Newton's method on the contact points of the largest ellipse (see ellipse_contacts.hpp).
#include "ellipse_contacts.hpp"

#include <algorithm>
#include <cmath>

namespace anisometric::detail {

EvenForm angular_derivative(const EvenForm& f) {
  EvenForm d;
  d.deg = f.deg;
  for (int j = 0; j <= f.deg; ++j) {
    const double up = j + 1 <= f.deg ? (j + 1) * f.q[j + 1] : 0.0;
    const double down = j >= 1 ? (f.deg - j + 1) * f.q[j - 1] : 0.0;
    d.q[j] = up - down;
  }
  return d;
}

namespace {

constexpr int kIterations = 30;
constexpr double kMaxStep = 0.25;  // radians: Newton steps are clamped far from the solution
// A residual (relative tangency) this small is converged: a Newton step that fails to lower it
// meets rounding, and no halving of that step is tried.
constexpr double kRoundingResidual = 1e-12;

// W and its first two derivatives in phi at one contact, and (cos 2phi, sin 2phi).
struct Weight {
  double w = 0, d1 = 0, d2 = 0, c2 = 1, s2 = 0;
};

// A quadratic form z^T H z = m + d cos 2phi + b sin 2phi (H = [[m + d, b], [b, m - d]]).
struct Harmonic {
  double m = 0, d = 0, b = 0;
  double value(double c2, double s2) const { return m + d * c2 + b * s2; }
  double d1(double c2, double s2) const { return 2 * (b * c2 - d * s2); }
  double d2(double c2, double s2) const { return -4 * (d * c2 + b * s2); }
  Sym2 matrix() const { return {m + d, b, m - d}; }
};

Harmonic harmonic_of(const Sym2& k) { return {0.5 * (k.a + k.c), 0.5 * (k.a - k.c), k.b}; }

Weight weight(const ContactProblem& cp, bool floor, double phi) {
  const double c = std::cos(phi), s = std::sin(phi), c2 = c * c - s * s, s2 = 2 * c * s;
  if (floor) {
    const Harmonic k = harmonic_of(cp.K);
    return {k.value(c2, s2), k.d1(c2, s2), k.d2(c2, s2), c2, s2};
  }
  const double t0 = cp.F(c, s);
  if (t0 == 0) return {0, 0, 0, c2, s2};
  const double u = cp.d1(c, s) / t0, v = cp.d2(c, s) / t0, in = 1.0 / cp.n;
  const double w = cp.n == 2 ? std::sqrt(std::fabs(t0)) : std::cbrt(std::fabs(t0));
  // w = |T|^(1/n): w' = w u / n, w'' = w (v / n + (1/n)(1/n - 1) u^2), u = T'/T, v = T''/T
  return {w, w * u * in, w * (v * in + in * (in - 1) * u * u), c2, s2};
}

// The quadratic form through three contacts: m + d cos 2phi_i + b sin 2phi_i = w_i (Cramer).
bool through_three(const double* c2, const double* s2, const double* w, Harmonic& h) {
  const double det = (c2[1] * s2[2] - c2[2] * s2[1]) - (c2[0] * s2[2] - c2[2] * s2[0]) + (c2[0] * s2[1] - c2[1] * s2[0]);
  if (!(std::fabs(det) > 1e-12)) return false;
  const double dm = w[0] * (c2[1] * s2[2] - c2[2] * s2[1]) - w[1] * (c2[0] * s2[2] - c2[2] * s2[0]) +
                    w[2] * (c2[0] * s2[1] - c2[1] * s2[0]);
  const double dd = (w[1] * s2[2] - w[2] * s2[1]) - (w[0] * s2[2] - w[2] * s2[0]) + (w[0] * s2[1] - w[1] * s2[0]);
  const double db = (c2[1] * w[2] - c2[2] * w[1]) - (c2[0] * w[2] - c2[2] * w[0]) + (c2[0] * w[1] - c2[1] * w[0]);
  h = {dm / det, dd / det, db / det};
  return true;
}

// Residuals R_i = W'(phi_i) - q'(phi_i) of three contacts and their Jacobian: with A h = W the
// 3x3 system, A dh/dphi_j = R_j e_j, so dR_i/dphi_j = delta_ij (W''_i - q''_i) - R_j q'_(c_j)(phi_i)
// for c_j the j-th column of A^(-1).
struct TripleState {
  Harmonic h;
  double res[3] = {}, jac[3][3] = {};
  double norm() const { return std::fmax(std::fmax(std::fabs(res[0]), std::fabs(res[1])), std::fabs(res[2])) / h.m; }
};
bool triple_state(const ContactProblem& cp, const ContactGuess* g, const double* phi, TripleState& st) {
  double c2[3], s2[3], w[3];
  Weight wt[3];
  for (int i = 0; i < 3; ++i) {
    wt[i] = weight(cp, g[i].floor, phi[i]);
    c2[i] = wt[i].c2, s2[i] = wt[i].s2, w[i] = wt[i].w;
    if (!(w[i] > 0)) return false;
    // coincident contacts: the triple degenerates to a pair
    for (int j = 0; j < i; ++j)  // 1 - cos 2(phi_i - phi_j) = 2 sin^2(phi_i - phi_j)
      if (1 - (c2[i] * c2[j] + s2[i] * s2[j]) < 2e-8) return false;
  }
  if (!through_three(c2, s2, w, st.h) || !(st.h.m > std::sqrt(st.h.d * st.h.d + st.h.b * st.h.b))) return false;
  for (int i = 0; i < 3; ++i) st.res[i] = wt[i].d1 - st.h.d1(c2[i], s2[i]);
  // the columns of A^(-1): through_three of the unit vectors, its cofactors written out
  const double det = (c2[1] * s2[2] - c2[2] * s2[1]) - (c2[0] * s2[2] - c2[2] * s2[0]) + (c2[0] * s2[1] - c2[1] * s2[0]);
  const Harmonic cols[3] = {
      {(c2[1] * s2[2] - c2[2] * s2[1]) / det, (s2[1] - s2[2]) / det, (c2[2] - c2[1]) / det},
      {-(c2[0] * s2[2] - c2[2] * s2[0]) / det, (s2[2] - s2[0]) / det, (c2[0] - c2[2]) / det},
      {(c2[0] * s2[1] - c2[1] * s2[0]) / det, (s2[0] - s2[1]) / det, (c2[1] - c2[0]) / det}};
  for (int j = 0; j < 3; ++j) {
    const Harmonic& col = cols[j];
    for (int i = 0; i < 3; ++i)
      st.jac[i][j] = (i == j ? wt[i].d2 - st.h.d2(c2[i], s2[i]) : 0.0) - st.res[j] * col.d1(c2[i], s2[i]);
  }
  return true;
}

// 3x3 linear solve by Cramer's rule; false when singular.
bool solve3(const double (&m)[3][3], const double* r, double* x) {
  auto det3 = [](double a00, double a01, double a02, double a10, double a11, double a12, double a20, double a21, double a22) {
    return a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) + a02 * (a10 * a21 - a11 * a20);
  };
  const double d = det3(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]);
  if (!(d != 0) || !std::isfinite(d)) return false;
  x[0] = det3(r[0], m[0][1], m[0][2], r[1], m[1][1], m[1][2], r[2], m[2][1], m[2][2]) / d;
  x[1] = det3(m[0][0], r[0], m[0][2], m[1][0], r[1], m[1][2], m[2][0], r[2], m[2][2]) / d;
  x[2] = det3(m[0][0], m[0][1], r[0], m[1][0], m[1][1], r[1], m[2][0], m[2][1], r[2]) / d;
  return true;
}

// Three contacts: Newton on the tangencies, the step scaled to at most kMaxStep and halved
// until the residual decreases.
bool newton_three(const ContactProblem& cp, const ContactGuess* g, Sym2& out, double* phi_out) {
  double phi[3] = {g[0].phi, g[1].phi, g[2].phi};
  TripleState st;
  if (!triple_state(cp, g, phi, st)) return false;
  for (int it = 0; it < kIterations && st.norm() > 1e-14; ++it) {
    double step[3];
    if (!solve3(st.jac, st.res, step)) return false;
    const double big = std::fmax(std::fmax(std::fabs(step[0]), std::fabs(step[1])), std::fabs(step[2]));
    if (big > kMaxStep)
      for (double& v : step) v *= kMaxStep / big;
    TripleState next;
    double trial[3];
    int halvings = 0;
    for (; halvings <= 8; ++halvings) {
      for (int i = 0; i < 3; ++i) trial[i] = phi[i] - step[i];
      if (triple_state(cp, g, trial, next) && next.norm() < st.norm()) break;
      if (st.norm() <= kRoundingResidual) halvings = 8;  // converged to rounding: no halving helps
      for (double& v : step) v *= 0.5;
    }
    if (halvings > 8) break;  // no decrease: converged to rounding, or failed (tested below)
    for (int i = 0; i < 3; ++i) phi[i] = trial[i];
    st = next;
    if (big < 1e-14) break;
  }
  if (!(st.norm() <= 1e-10)) return false;
  out = st.h.matrix();
  for (int i = 0; i < 3; ++i) phi_out[i] = phi[i];
  return true;
}

// H = Z^(-T) diag(w_1, w_2) Z^(-1): the rows of Z^(-1) are (s_2, -c_2) / dz and (-s_1, c_1) / dz.
Sym2 conjugate_pair(double p1, double p2, double w1, double w2) {
  const double c1 = std::cos(p1), s1 = std::sin(p1), c2 = std::cos(p2), s2 = std::sin(p2);
  const double dz = c1 * s2 - s1 * c2, k1 = w1 / (dz * dz), k2 = w2 / (dz * dz);
  return {k1 * s2 * s2 + k2 * s1 * s1, -k1 * s2 * c2 - k2 * s1 * c1, k1 * c2 * c2 + k2 * c1 * c1};
}

// Two conjugate contacts: the gradient (f1, f2) and Hessian of log det H = log w_1 + log w_2 -
// 2 log|sin(phi_1 - phi_2)| at (p1, p2); false where it is undefined.
struct PairState {
  double f1 = 0, f2 = 0, j11 = 0, j12 = 0, j22 = 0;
  double norm() const { return std::fmax(std::fabs(f1), std::fabs(f2)); }
};
bool pair_state(const ContactProblem& cp, const ContactGuess& g1, const ContactGuess& g2, double p1, double p2,
                PairState& st) {
  const Weight a = weight(cp, g1.floor, p1), b = weight(cp, g2.floor, p2);
  const double sd = std::sin(p1 - p2), cd = std::cos(p1 - p2);
  if (!(a.w > 0 && b.w > 0) || !(std::fabs(sd) > 1e-9)) return false;
  const double cot = cd / sd, csc2 = 1 / (sd * sd);
  const double ga = a.d1 / a.w, gb = b.d1 / b.w;
  st = {ga - 2 * cot, gb + 2 * cot, a.d2 / a.w - ga * ga + 2 * csc2, -2 * csc2, b.d2 / b.w - gb * gb + 2 * csc2};
  return std::isfinite(st.f1 + st.f2 + st.j11 + st.j22);
}

// Newton on the critical point (a saddle in general), the step scaled to at most kMaxStep and
// halved until the gradient decreases.
bool newton_two(const ContactProblem& cp, const ContactGuess& g1, const ContactGuess& g2, Sym2& out, double* phi_out) {
  double p1 = g1.phi, p2 = g2.phi;
  PairState st;
  if (!pair_state(cp, g1, g2, p1, p2, st)) {
    out = {};
    return false;
  }
  for (int it = 0; it < kIterations && st.norm() > 1e-13; ++it) {
    const double det = st.j11 * st.j22 - st.j12 * st.j12;
    if (!(det != 0)) break;
    double d1 = (st.j22 * st.f1 - st.j12 * st.f2) / det, d2 = (st.j11 * st.f2 - st.j12 * st.f1) / det;
    const double big = std::fmax(std::fabs(d1), std::fabs(d2));
    if (big > kMaxStep) d1 *= kMaxStep / big, d2 *= kMaxStep / big;
    PairState next;
    int halvings = 0;
    while (!pair_state(cp, g1, g2, p1 - d1, p2 - d2, next) || next.norm() >= st.norm()) {
      if (++halvings > 8 || st.norm() <= kRoundingResidual) {  // (converged to rounding)
        halvings = 9;
        break;
      }
      d1 *= 0.5, d2 *= 0.5;
    }
    if (halvings > 8) break;
    p1 -= d1, p2 -= d2, st = next;
    if (std::fabs(d1) + std::fabs(d2) < 1e-15) break;
  }
  const Weight a = weight(cp, g1.floor, p1), b = weight(cp, g2.floor, p2);
  out = conjugate_pair(p1, p2, a.w, b.w);
  phi_out[0] = p1, phi_out[1] = p2;
  return st.norm() <= 1e-9 && out.finite();
}

}  // namespace

namespace {

// KKT multipliers of three contacts: H^(-1) = sum lambda_i z_i z_i^T (angles doubled, the same
// 3x3 system transposed); all >= 0 at a local optimum. Returns the index of the most negative
// one, or -1.
int negative_multiplier(const Sym2& h, const double* phi) {
  const double det = h.det();
  const Harmonic inv = harmonic_of(Sym2{h.c / det, -h.b / det, h.a / det});
  // lambda solves sum_i lambda_i (1, cos 2phi_i, sin 2phi_i) / 2 = (m, d, b) of H^(-1)
  double c2[3], s2[3];
  for (int i = 0; i < 3; ++i) c2[i] = std::cos(2 * phi[i]), s2[i] = std::sin(2 * phi[i]);
  const double tri = (c2[1] * s2[2] - c2[2] * s2[1]) - (c2[0] * s2[2] - c2[2] * s2[0]) + (c2[0] * s2[1] - c2[1] * s2[0]);
  int worst = -1;
  double most = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    // Cramer: lambda_i / 2 = det of the columns j, k with (m, d, b), oriented like tri
    const double num = inv.m * (c2[j] * s2[k] - c2[k] * s2[j]) - inv.d * (s2[k] - s2[j]) + inv.b * (c2[k] - c2[j]);
    const double lam = num / tri;
    if (lam < most) most = lam, worst = i;
  }
  return worst;
}

// The direction where W / q is largest (sampled, 64 directions): the contact an ellipse misses.
struct Violation {
  ContactGuess at;
  double ratio = 0;
};
struct DirectionTable {
  double cs[kDirections], sn[kDirections];
  DirectionTable() {
    for (int i = 0; i < kDirections; ++i)
      cs[i] = std::cos(3.14159265358979323846 * i / kDirections), sn[i] = std::sin(3.14159265358979323846 * i / kDirections);
  }
};
const DirectionTable& directions() {
  static const DirectionTable table;
  return table;
}

// The form's ratio |F|^(1/n) / q is compared as |F| / q^n (one root at the end, not per direction).
Violation worst_violation(const ContactProblem& cp, const Sym2& h) {
  const DirectionTable& tab = directions();
  double form_max = 0, floor_max = 0;
  int form_at = 0, floor_at = 0;
  for (int i = 0; i < kDirections; ++i) {
    const double q = h.quad(tab.cs[i], tab.sn[i]);
    const double f = cp.form_abs[i] / (cp.n == 2 ? q * q : q * q * q), k = cp.floor_quad[i] / q;
    if (f > form_max) form_max = f, form_at = i;
    if (k > floor_max) floor_max = k, floor_at = i;
  }
  const double form_ratio = cp.n == 2 ? std::sqrt(form_max) : std::cbrt(form_max);
  // the first direction of the largest ratio, the form before the floor at the same direction
  const bool floor = floor_max > form_ratio || (floor_max == form_ratio && floor_at < form_at);
  const int at = floor ? floor_at : form_at;
  return {{3.14159265358979323846 * at / kDirections, floor}, floor ? floor_max : form_ratio};
}

// The state of the active-set iteration: the current contacts (two or three), the matrices met
// so far and the index of a certified one.
struct ActiveSet {
  ContactGuess set[3];
  int size = 0;
  ContactGuess failed[3];  // the last triple whose Newton failed
  bool has_failed = false;
  Sym2* out = nullptr;
  int k = 0, certified = -1;
  bool full() const { return k >= kMaxCandidates; }
  void record(const Sym2& h) { out[k++] = h; }
};
enum class Next { iterate, stop };

bool same_contacts(const ContactGuess* a, const ContactGuess* b) {
  for (int i = 0; i < 3; ++i)
    if (a[i].phi != b[i].phi || a[i].floor != b[i].floor) return false;
  return true;
}

bool admissible(const ContactProblem& cp, const Sym2& h) { return !(worst_violation(cp, h).ratio > 1 + 1e-9); }

// Exchange: the violated direction replaces the contact whose removal keeps the other two and it
// around the centre (the first triple that converges with multipliers >= 0).
Next exchange(const ContactProblem& cp, const ContactGuess& violated, ActiveSet& as) {
  for (int i = 0; i < 3 && !as.full(); ++i) {
    ContactGuess trial[3] = {as.set[0], as.set[1], as.set[2]};
    trial[i] = violated;
    double phi[3];
    Sym2 h;
    if (!newton_three(cp, trial, h, phi) || negative_multiplier(h, phi) >= 0) continue;
    as.record(h);
    for (int j = 0; j < 3; ++j) as.set[j] = trial[j], as.set[j].phi = phi[j];
    if (admissible(cp, h)) as.certified = as.k - 1;
    return as.certified >= 0 ? Next::stop : Next::iterate;
  }
  return Next::stop;  // no exchange converges
}

// Three contacts: a negative multiplier drops its contact, a violated direction is exchanged for
// one of them, an admissible triple is certified.
Next step_three(const ContactProblem& cp, ActiveSet& as) {
  Sym2 h;
  double phi[3];
  if (!newton_three(cp, as.set, h, phi)) {
    for (int i = 0; i < 3; ++i) as.failed[i] = as.set[i];
    as.has_failed = true;
    as.size = 2;  // degenerate triple: its two strongest contacts
    return Next::iterate;
  }
  as.record(h);
  for (int i = 0; i < 3; ++i) as.set[i].phi = phi[i];
  const int drop = negative_multiplier(h, phi);
  if (drop >= 0) {
    std::swap(as.set[drop], as.set[2]);
    as.size = 2;
    return Next::iterate;
  }
  const Violation v = worst_violation(cp, h);
  if (!(v.ratio > 1 + 1e-9)) {
    as.certified = as.k - 1;
    return Next::stop;
  }
  return exchange(cp, v.at, as);
}

// Two contacts: a pair without a critical point (its ridge descends until a third contact binds)
// still gives, at its last iterate, the direction of that third contact, which is added.
Next step_two(const ContactProblem& cp, ActiveSet& as) {
  Sym2 h;
  double phi[2];
  const bool converged = newton_two(cp, as.set[0], as.set[1], h, phi);
  if (!(h.det() > 0) || !h.finite()) return Next::stop;
  as.record(h);
  as.set[0].phi = phi[0], as.set[1].phi = phi[1];
  const Violation v = worst_violation(cp, h);
  if (!(v.ratio > 1 + 1e-9)) {
    if (converged) as.certified = as.k - 1;
    return Next::stop;
  }
  as.set[2] = v.at;
  as.size = 3;
  // the triple that failed last time again: the iteration is deterministic, so it would only
  // repeat that failure and this pair (the same matrices) until the candidates are full
  return as.has_failed && same_contacts(as.set, as.failed) ? Next::stop : Next::iterate;
}

}  // namespace

void tabulate(ContactProblem& cp) {
  const DirectionTable& tab = directions();
  for (int i = 0; i < kDirections; ++i) {
    cp.form_abs[i] = std::fabs(cp.F(tab.cs[i], tab.sn[i]));
    cp.floor_quad[i] = cp.K.quad(tab.cs[i], tab.sn[i]);
  }
}

// Active-set iteration from the three strongest guesses (step_three, step_two); every matrix
// met is returned, and the index of one that meets the optimality conditions.
int contact_candidates(const ContactProblem& cp, const ContactGuess* guesses, int nguess, Sym2* out, int& certified) {
  ActiveSet as;
  as.out = out;
  as.size = std::min(nguess, 3);
  for (int i = 0; i < as.size; ++i) as.set[i] = guesses[i];
  for (int step = 0; step < kMaxCandidates && !as.full() && as.size >= 2; ++step)
    if ((as.size == 3 ? step_three(cp, as) : step_two(cp, as)) == Next::stop) break;
  certified = as.certified;
  return as.k;
}

}  // namespace anisometric::detail
