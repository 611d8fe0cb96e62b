#pragma once
// One local fit of the derivative recovery (see recovery.hpp, steps 2-5): for a patch of
// node offsets d_i from the centre vertex and values f_i - f_centre, the whitening
// A = C^(-1/2) and the m-th derivatives dg of the fitted polynomial in whitened coordinates,
// pulled back by pull_back() (d^m f = d^m g o A).
// Fixed-size linear algebra on the stack (no allocation, loops unrolled per fit degree):
// the normal equations from the patch's moments when they are safe (moment_fit,
// normal_equations.hpp), else column-pivoted Householder QR of the weighted Vandermonde
// matrix Phi (rank test |R_jj| > tol |R_00|, as Eigen's ColPivHouseholderQR), Q^T b and a
// back substitution.
// The rank-deficient fallback (basic least-squares solution) uses Eigen's column-pivoted QR.
// Either factorisation gives the fit as a linear operator on the values (the rows of the
// pseudo-inverse for the m-th derivatives: moment_operator, qr_operator_row), which depends
// on the patch geometry only.
// Throws nothing; degenerate patches give zero derivatives.
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <utility>

#include "anisometric/detail/normal_equations.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::detail {

constexpr int kMaxFitDegree = 5;  // order 4 + one extra degree
constexpr int kMaxOrder = 4;
constexpr int dim_poly(int q) { return (q + 1) * (q + 2) / 2; }
constexpr int kMaxCoefficients = dim_poly(kMaxFitDegree);
constexpr int kMaxPatchNodes = 512;
constexpr double kFactorial[6] = {1, 1, 2, 6, 24, 120};

// The monomials zx^a zy^b by degree, then by the power of zy: index dim(P_{a+b-1}) + b.
constexpr int monomial_index(int a, int b) { return dim_poly(a + b - 1) + b; }
constexpr int kMaxMomentDegree = 2 * kMaxFitDegree;
struct MonomialTable {
  int x[dim_poly(kMaxMomentDegree)], y[dim_poly(kMaxMomentDegree)];
  constexpr MonomialTable() : x(), y() {
    for (int deg = 0, k = 0; deg <= kMaxMomentDegree; ++deg)
      for (int j = 0; j <= deg; ++j, ++k) x[k] = deg - j, y[k] = j;
  }
};
constexpr MonomialTable kMonomials;
constexpr const int (&kMonomialX)[dim_poly(kMaxMomentDegree)] = kMonomials.x;
constexpr const int (&kMonomialY)[dim_poly(kMaxMomentDegree)] = kMonomials.y;

// The moment of entry (r, c) of the Gram matrix of the monomials of degree <= Q.
template <int Q>
struct GramMoments {
  int index[dim_poly(Q)][dim_poly(Q)];
  constexpr GramMoments() : index() {
    for (int r = 0; r < dim_poly(Q); ++r)
      for (int c = 0; c < dim_poly(Q); ++c)
        index[r][c] = monomial_index(kMonomialX[r] + kMonomialX[c], kMonomialY[r] + kMonomialY[c]);
  }
};
template <int Q>
constexpr GramMoments<Q> kGramMoments;

// mono[k] = px[x_k] py[y_k] for the first Count monomials, unrolled (constant indices).
template <int Count, class T>
inline void monomials_of(const T* px, const T* py, T* mono) {
  [&]<int... k>(std::integer_sequence<int, k...>) {
    ((mono[k] = px[kMonomialX[k]] * py[kMonomialY[k]]), ...);
  }(std::make_integer_sequence<int, Count>{});
}

struct FitOffsets {
  const double* x;  // offsets from the centre vertex, n of each
  const double* y;
  int n;
};

// Result of one fit: the pull-back A and whether the patch passed the rank test.
struct FitResult {
  Sym2 whitening;
  bool full_rank = false;
};

// Whitening A = C^(-1/2) of the second moment C = mean(d d^T); false if the patch is a point.
inline bool whitening_of(const FitOffsets& d, Sym2& a) {
  Sym2 c;
  for (int i = 0; i < d.n; ++i) c.a += d.x[i] * d.x[i], c.b += d.x[i] * d.y[i], c.c += d.y[i] * d.y[i];
  c = (1.0 / d.n) * c;
  const Eigen2 e = eigen(c);
  if (!(e.l1 > 0) || !std::isfinite(e.l1)) return false;
  // whitening stretches by at most 1e6 (patch aspect ratio): flatter patches are treated
  // as the collinear configurations they numerically are (the rank test then fails)
  const double l2 = std::max(e.l2, 1e-12 * e.l1);
  a = from_eigen(1 / std::sqrt(e.l1), 1 / std::sqrt(l2), e.cs, e.sn);
  return true;
}

// Weighted monomial rows r_i (row-major: rows[i * P + j]) = w_i (zx^(d-j) zy^j)_{d <= Q, j <= d}, w_i = 1/(1 + |zeta|^2/2).
template <int Q>
void weighted_rows(const FitOffsets& d, const Sym2& a, bool weighted, double* rows, double* w) {  // w: weights out
  constexpr int P = dim_poly(Q);
  for (int i = 0; i < d.n; ++i) {
    const double zx = a.a * d.x[i] + a.b * d.y[i], zy = a.b * d.x[i] + a.c * d.y[i];
    const double wi = weighted ? 1.0 / (1.0 + 0.5 * (zx * zx + zy * zy)) : 1.0;
    double px[Q + 1], py[Q + 1];
    px[0] = wi, py[0] = 1;
    for (int k = 1; k <= Q; ++k) px[k] = px[k - 1] * zx, py[k] = py[k - 1] * zy;
    int col = 0;
    for (int deg = 0; deg <= Q; ++deg)
      for (int j = 0; j <= deg; ++j) rows[i * P + (col++)] = px[deg - j] * py[j];
    w[i] = wi;
  }
}

// ---- the normal equations from the patch's moments (the fast path of fit() below;
// normal_equations.hpp decides whether they are safe, else the caller's pivoted QR decides).
// The Gram matrix of the weighted monomials is a matrix of moments,
// G_{jk} = sum_i w_i^2 zeta_i^(alpha_j + alpha_k), so only the dim(P_2Q) distinct moments
// M_ab = sum_i w_i^2 zx_i^a zy_i^b are summed (28 for Q = 3 instead of the 55 entries of G).
// They are summed degree by degree: the "level" of node i holds w_i^2 zx_i^(d-j) zy_i^j,
// j = 0..d, and one pass over the nodes advances it to degree d + 1 (d + 2 products) and adds
// it to the d + 2 moments of that degree, which stay in registers. Two nodes per step (one per
// lane; an odd patch is padded with a node of weight 0; the lanes are added at the end, a fixed
// order: the same bits on any thread).
// Pair, load_pair, store_pair: normal_equations.hpp.

#ifndef ANISOMETRIC_PASS_REGISTERS
#define ANISOMETRIC_PASS_REGISTERS 14
#endif
// The patch in whitened coordinates, structure of arrays over the nodes padded to an even
// count `padded` (the pad: zeta = 0, weight 0, value 0), in the caller's scratch.
struct WhitenedNodes {
  const double *zx, *zy, *w2;  // w2: the squared weights
  int n, padded;
};

// Offsets -> whitened coordinates and squared weights, written to zx, zy, w2 (n rounded up to even).
inline WhitenedNodes whiten_nodes(const FitOffsets& d, const Sym2& a, bool weighted, double* zx, double* zy, double* w2) {
  const int padded = (d.n + 1) & ~1;
  for (int i = 0; i < d.n; ++i) {
    const double x = a.a * d.x[i] + a.b * d.y[i], y = a.b * d.x[i] + a.c * d.y[i];
    const double w = weighted ? 1.0 / (1.0 + 0.5 * (x * x + y * y)) : 1.0;
    zx[i] = x, zy[i] = y, w2[i] = w * w;
  }
  if (padded > d.n) zx[d.n] = zy[d.n] = w2[d.n] = 0.0;
  return {zx, zy, w2, d.n, padded};
}

// Accumulators a pass over the nodes keeps in registers: degree d has d + 1 moments and, for
// d <= Q, d + 1 right-hand side entries. A pass covers degrees Lo..moment_pass_end(Lo) within
// kPassRegisters (SSE2 has 16 registers; the levels and the node's zeta, f take the others).
inline constexpr int kPassRegisters = ANISOMETRIC_PASS_REGISTERS;
constexpr int moment_pass_end(int lo, int q) {
  int hi = lo, used = (lo + 1) * (lo <= q ? 2 : 1);
  while (hi < 2 * q && used + (hi + 2) * (hi + 1 <= q ? 2 : 1) <= kPassRegisters)
    ++hi, used += (hi + 1) * (hi <= q ? 2 : 1);
  return hi;
}

// One pass over the node pairs: the level of degree Lo - 1 (stored by the previous pass; for
// Lo = 0, the squared weights) is advanced in registers to degrees Lo..Hi, each added to its
// moments (and, with f, to the right-hand side entries sum_i w_i^2 f_i zeta_i^alpha); the level
// of degree Hi is stored for the next pass (lev: 2 Q + 1 pairs per node pair).
template <int Q, int Lo, int Hi>
inline void moment_pass(const WhitenedNodes& z, const double* f, double* lev, double* moment, double* rhs) {
  constexpr int L = 2 * Q + 1, first = dim_poly(Lo - 1), count = dim_poly(Hi) - first;
  constexpr int rhs_hi = Hi < Q ? Hi : Q, rhs_count = Lo <= Q ? dim_poly(rhs_hi) - first : 0;
  Pair acc[count] = {}, racc[rhs_count > 0 ? rhs_count : 1] = {};
  const double *zx = z.zx, *zy = z.zy, *w2 = z.w2, *fi = f;
  double* l = lev;
  const bool with_f = rhs_count > 0 && f;
  for (int i = 0; i < z.padded; i += 2, zx += 2, zy += 2, w2 += 2, fi += 2, l += 2 * L) {
    Pair cur[Hi + 1];
    const Pair x = load_pair(zx), y = load_pair(zy);
    if constexpr (Lo == 0) {
      cur[0] = load_pair(w2);
    } else {
      _Pragma("GCC unroll 16") for (int j = 0; j < Lo; ++j) cur[j] = load_pair(l + 2 * j);
    }
    const Pair fv = with_f ? load_pair(fi) : Pair{0.0, 0.0};
    _Pragma("GCC unroll 16") for (int deg = Lo; deg <= Hi; ++deg) {
      if (deg > 0) cur[deg] = cur[deg - 1] * y;  // degree deg - 1 -> deg, entry by entry (short live ranges)
      _Pragma("GCC unroll 16") for (int j = 0; j <= deg; ++j) {
        if (deg > 0 && j < deg) cur[j] *= x;
        acc[dim_poly(deg - 1) - first + j] += cur[j];
        if (deg <= Q && with_f) racc[dim_poly(deg - 1) - first + j] += cur[j] * fv;
        if (deg == Hi && Hi < 2 * Q) store_pair(l + 2 * j, cur[j]);
      }
    }
  }
  for (int k = 0; k < count; ++k) moment[first + k] = acc[k][0] + acc[k][1];
  if (with_f)
    for (int k = 0; k < rhs_count; ++k) rhs[first + k] = racc[k][0] + racc[k][1];
}

template <int Q, int Lo>
inline void moment_passes(const WhitenedNodes& z, const double* f, double* lev, double* moment, double* rhs) {
  constexpr int Hi = moment_pass_end(Lo, Q);
  moment_pass<Q, Lo, Hi>(z, f, lev, moment, rhs);
  if constexpr (Hi < 2 * Q) moment_passes<Q, Hi + 1>(z, f, lev, moment, rhs);
}

// The moments of degree <= 2Q and (with f, padded like z) the right-hand side Phi^T W f;
// `lev`: scratch of (2Q + 1) z.padded doubles.
template <int Q>
void patch_moments(const WhitenedNodes& z, const double* f, double* lev, double (&moment)[dim_poly(2 * Q)],
                   double (&rhs)[dim_poly(Q)]) {
  moment_passes<Q, 0>(z, f, lev, moment, rhs);
}

// The weighted Gram matrix G (upper triangle) and Phi^T W f of the fit of degree Q from the moments.
template <int Q>
void moment_gram(const WhitenedNodes& z, const double* f, double* lev, double (&g)[dim_poly(Q)][dim_poly(Q)],
                 double (&rhs)[dim_poly(Q)]) {
  constexpr int P = dim_poly(Q);
  double moment[dim_poly(2 * Q)];
  patch_moments<Q>(z, f, lev, moment, rhs);
  for (int r = 0; r < P; ++r)
    for (int c = r; c < P; ++c) g[r][c] = moment[kGramMoments<Q>.index[r][c]];
}

// The monomials of degree <= Q at node i (the order of the columns of Phi), unweighted.
template <int Q>
inline void node_monomials(const WhitenedNodes& z, int i, double (&mono)[dim_poly(Q)]) {
  double px[Q + 1], py[Q + 1];
  px[0] = py[0] = 1;
  for (int k = 1; k <= Q; ++k) px[k] = px[k - 1] * z.zx[i], py[k] = py[k - 1] * z.zy[i];
  monomials_of<dim_poly(Q)>(px, py, mono);
}

// visit(k, start * zx^a zy^b) for the monomials k < dim(P_Q) of one node pair, in the column
// order, built degree by degree in registers.
template <int Q, class Visit>
inline void for_each_monomial(Pair start, Pair x, Pair y, Visit&& visit) {
  Pair cur[Q + 1];
  cur[0] = start;
  visit(0, cur[0]);
  _Pragma("GCC unroll 16") for (int deg = 1; deg <= Q; ++deg) {
    cur[deg] = cur[deg - 1] * y;
    _Pragma("GCC unroll 16") for (int j = 0; j < deg; ++j) cur[j] *= x;
    _Pragma("GCC unroll 16") for (int j = 0; j <= deg; ++j) visit(dim_poly(deg - 1) + j, cur[j]);
  }
}

// The right-hand side of the refinement step, Phi^T W (f - Phi x) (f padded like z), the
// residual in double precision; `r`: scratch of z.padded doubles.
template <int Q>
void refinement_rhs(const WhitenedNodes& z, const double* f, const double (&x)[dim_poly(Q)], double* r,
                    double (&out)[dim_poly(Q)]) {
  constexpr int P = dim_poly(Q);
  const Pair one = {1.0, 1.0};
  for (int i = 0; i < z.padded; i += 2) {  // r = f - Phi x
    Pair p = {0.0, 0.0};
    for_each_monomial<Q>(one, load_pair(z.zx + i), load_pair(z.zy + i), [&](int k, Pair m) { p += x[k] * m; });
    store_pair(r + i, load_pair(f + i) - p);
  }
  Pair acc[P] = {};
  for (int i = 0; i < z.padded; i += 2)  // Phi^T W r
    for_each_monomial<Q>(load_pair(z.w2 + i) * load_pair(r + i), load_pair(z.zx + i), load_pair(z.zy + i),
                         [&](int k, Pair m) { acc[k] += m; });
  for (int k = 0; k < P; ++k) out[k] = acc[k][0] + acc[k][1];
}

// Scratch of the moment path in the caller's `rows` (kMaxPatchNodes * kMaxCoefficients
// doubles): zx, zy, the padded values, the levels.
struct MomentScratch {
  double *zx, *zy, *f, *lev;
  explicit MomentScratch(double* rows)
      : zx(rows), zy(rows + kMaxPatchNodes), f(rows + 2 * kMaxPatchNodes), lev(rows + 3 * kMaxPatchNodes) {}
};
static_assert(3 + 2 * kMaxFitDegree + 1 <= kMaxCoefficients, "the moment scratch fits in the fit's rows");

// The fit's coefficients x by the normal equations (at least those of degree m), with one step
// of iterative refinement on the residual when the condition bound exceeds kRefineAbove; false
// if they are not safe.
// `rows`: scratch (MomentScratch), `w2`: the squared weights out.
template <int Q>
bool moment_fit(const FitOffsets& d, const Sym2& a, bool weighted, const double* f, int m, double tol, double* rows,
                double* w2, double (&x)[dim_poly(Q)]) {
  constexpr int P = dim_poly(Q);
  if (d.n < P) return false;
  const MomentScratch ms(rows);
  const WhitenedNodes z = whiten_nodes(d, a, weighted, ms.zx, ms.zy, w2);
  std::copy(f, f + d.n, ms.f);
  if (z.padded > d.n) ms.f[d.n] = 0.0;
  double g[P][P], rhs[P];
  moment_gram<Q>(z, ms.f, ms.lev, g, rhs);
  ScaledCholesky<P> chol;
  if (!scaled_cholesky<P>(g, tol, chol)) return false;
  if (chol.kappa <= kRefineAbove) {  // only the coefficients of degree m are wanted
    chol.solve(rhs, x, dim_poly(m - 1), m + 1);
    return true;
  }
  chol.solve(rhs, x);
  double correction[P], dx[P];
  refinement_rhs<Q>(z, ms.f, x, ms.lev, correction);
  chol.solve(correction, dx);
  for (int k = 0; k < P; ++k) x[k] += dx[k];
  return true;
}

// The operator form (a stored fit has no refinement step, so only patches with a condition
// bound <= 1e5 take it: a rounding error ~ 1e-11): op[s n + i] = (m-s)! s! w_i^2
// (G^-1 mono(zeta_i))_{j_s}, j_s the column of zx^(m-s) zy^s, with G^-1 = S V V^T S.
inline constexpr double kOperatorMaxCondition = 1e5;
template <int Q>
bool moment_operator(const FitOffsets& d, const Sym2& a, bool weighted, int m, double tol, double* rows, double* w2,
                     double* op) {
  constexpr int P = dim_poly(Q);
  if (d.n < P) return false;
  const MomentScratch ms(rows);
  const WhitenedNodes z = whiten_nodes(d, a, weighted, ms.zx, ms.zy, w2);
  double g[P][P], rhs[P];
  moment_gram<Q>(z, nullptr, ms.lev, g, rhs);
  ScaledCholesky<P> chol;
  if (!scaled_cholesky<P>(g, tol, chol) || chol.kappa > kOperatorMaxCondition) return false;
  double ginv[kMaxOrder + 1][P];  // rows j_s of G^-1, times (m-s)! s!
  for (int s = 0; s <= m; ++s) {
    const int j = dim_poly(m - 1) + s;
    const double factor = kFactorial[m - s] * kFactorial[s];
    for (int l = 0; l < P; ++l) {
      double sum = 0;
      for (int k = std::max(j, l); k < P; ++k) sum += chol.v[j][k] * chol.v[l][k];
      ginv[s][l] = factor * chol.scale[j] * chol.scale[l] * sum;
    }
  }
  for (int i = 0; i < d.n; ++i) {
    double mono[P];
    node_monomials<Q>(z, i, mono);
    for (int s = 0; s <= m; ++s) {
      double sum = 0;
      for (int l = 0; l < P; ++l) sum += ginv[s][l] * mono[l];
      op[s * d.n + i] = z.w2[i] * sum;
    }
  }
  return true;
}

// Column-pivoted Householder QR of the n x P matrix a (row-major, a[i * P + j]) in place: R
// strictly above the diagonal, the reflectors H_k = I - 2 v v^T / |v|^2 in column k on and
// below it (|v|^2 in vnorm2), diag[k] = R_kk, perm[k] = the column chosen at step k. Rows are
// short and of compile-time length, so the updates run along them. Column norms are downdated
// (recomputed after heavy cancellation, as LAPACK), the pivot's norm is exact. Returns the
// numerical rank: the first k with |R_kk| <= tol |R_00| stops (Eigen's ColPivHouseholderQR test).
template <int P>
int pivoted_qr(double* a, int n, double tol, double (&diag)[P], double (&vnorm2)[P], int (&perm)[P]) {
  double norm2[P] = {}, exact2[P];
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < P; ++j) norm2[j] += a[i * P + j] * a[i * P + j];
  for (int j = 0; j < P; ++j) perm[j] = j, exact2[j] = norm2[j];
  double r00 = 0;
  for (int k = 0; k < P; ++k) {
    int best = k;
    for (int j = k + 1; j < P; ++j)
      if (norm2[j] > norm2[best]) best = j;
    if (best != k) {
      for (int i = 0; i < n; ++i) std::swap(a[i * P + k], a[i * P + best]);
      std::swap(perm[k], perm[best]);
      std::swap(norm2[k], norm2[best]);
      std::swap(exact2[k], exact2[best]);
    }
    double x2 = 0;
    for (int i = k; i < n; ++i) x2 += a[i * P + k] * a[i * P + k];
    const double norm = std::sqrt(x2);
    if (k == 0) r00 = norm;
    if (!(norm > tol * r00) || !(r00 > 0)) return k;
    const double xk = a[k * P + k], alpha = xk > 0 ? -norm : norm;
    a[k * P + k] = xk - alpha;  // v = x - alpha e_k, |v|^2 = 2 norm (norm + |x_k|)
    vnorm2[k] = 2 * norm * (norm + std::fabs(xk));
    diag[k] = alpha;
    double dot[P] = {};
    for (int i = k; i < n; ++i) {
      const double vi = a[i * P + k];
      for (int j = k + 1; j < P; ++j) dot[j] += vi * a[i * P + j];
    }
    for (int j = k + 1; j < P; ++j) dot[j] *= 2 / vnorm2[k];
    for (int i = k; i < n; ++i) {
      const double vi = a[i * P + k];
      for (int j = k + 1; j < P; ++j) a[i * P + j] -= dot[j] * vi;
    }
    for (int j = k + 1; j < P; ++j) {  // downdate by R_kj^2
      norm2[j] -= a[k * P + j] * a[k * P + j];
      if (norm2[j] <= 1e-6 * exact2[j]) {
        double s2 = 0;
        for (int i = k + 1; i < n; ++i) s2 += a[i * P + j] * a[i * P + j];
        norm2[j] = exact2[j] = s2;
      }
    }
  }
  return P;
}

// The least-squares coefficients x (original column order) of Phi x ~ b from the
// factorisation above; b (length n) is overwritten by Q^T b.
template <int P>
void qr_solve(const double* a, int n, const double (&diag)[P], const double (&vnorm2)[P], const int (&perm)[P],
              double* b, double (&x)[P]) {
  for (int k = 0; k < P; ++k) {  // b = H_{P-1} ... H_0 b
    double dot = 0;
    for (int i = k; i < n; ++i) dot += a[i * P + k] * b[i];
    const double f = 2 * dot / vnorm2[k];
    for (int i = k; i < n; ++i) b[i] -= f * a[i * P + k];
  }
  double t[P];
  for (int i = P - 1; i >= 0; --i) {  // R t = (Q^T b)[0..P)
    double s = b[i];
    for (int j = i + 1; j < P; ++j) s -= a[i * P + j] * t[j];
    t[i] = s / diag[i];
  }
  for (int k = 0; k < P; ++k) x[perm[k]] = t[k];
}

// Rank-deficient fallback: the basic solution of Eigen's column-pivoted QR (undetermined
// coefficients set to 0). Rare (degenerate patches); allocates.
inline Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivoted_qr(const double* rows, int n, int p, double tol) {
  Eigen::MatrixXd phi(n, p);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) phi(i, j) = rows[i * p + j];
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  qr.setThreshold(tol);
  qr.compute(phi);
  return qr;
}

inline void basic_solution(const double* rows, const double* b, int n, int p, double tol, double* x) {
  const auto qr = pivoted_qr(rows, n, p, tol);
  const Eigen::VectorXd sol = qr.solve(Eigen::VectorXd::Map(b, n));
  for (int j = 0; j < p; ++j) x[j] = sol(j);
}

// The least-squares operator instead of one solution: the row of coefficient perm[k] of
// x = Pi R^-1 Q^T (W f) is w_i (Q [R^-T e_k; 0])_i (W = diag(w), the weights). Written to
// row[0..n), times `factor`.
template <int P>
void qr_operator_row(const double* a, int n, const double (&diag)[P], const double (&vnorm2)[P], int k,
                     const double* w, double factor, double* row) {
  double y[P];
  for (int i = 0; i < P; ++i) {  // R^T y = e_k (R^T lower triangular)
    double s = i == k ? 1.0 : 0.0;
    for (int j = 0; j < i; ++j) s -= a[j * P + i] * y[j];
    y[i] = s / diag[i];
  }
  for (int i = 0; i < n; ++i) row[i] = i < P ? y[i] : 0.0;
  for (int r = P - 1; r >= 0; --r) {  // row = H_0 ... H_{P-1} row
    double dot = 0;
    for (int i = r; i < n; ++i) dot += a[i * P + r] * row[i];
    const double f = 2 * dot / vnorm2[r];
    for (int i = r; i < n; ++i) row[i] -= f * a[i * P + r];
  }
  for (int i = 0; i < n; ++i) row[i] *= factor * w[i];
}

// The operator of the basic solution above: column i is the solution for w_i e_i. Allocates.
inline void basic_operator(const double* rows, const double* w, int n, int p, double tol, int m, double* op) {
  const auto qr = pivoted_qr(rows, n, p, tol);
  const Eigen::MatrixXd sol = qr.solve(Eigen::MatrixXd(Eigen::VectorXd::Map(w, n).asDiagonal()));
  for (int s = 0; s <= m; ++s)
    for (int i = 0; i < n; ++i) op[s * n + i] = kFactorial[m - s] * kFactorial[s] * sol(dim_poly(m - 1) + s, i);
}

// The fit of degree Q to the values f (minus the centre value) for derivatives of order m:
// writes the m-th derivatives of the whitened polynomial, dg_s = (m-s)! s! g_{m-s,s}.
// With `op` (then f and dg are unused), the linear map from the values to dg instead:
// op[s n + i], so that dg_s = sum_i op[s n + i] f_i (the fit depends on the geometry only).
// `rows`, `b`: scratch of kMaxPatchNodes * kMaxCoefficients and kMaxPatchNodes doubles.
// With `force`, a rank-deficient patch gets the basic solution instead of failing.
template <int Q>
FitResult fit(const FitOffsets& d, const double* f, int m, bool weighted, double tol, bool force, double* rows,
              double* b, double* dg, double* op = nullptr) {
  constexpr int P = dim_poly(Q);
  FitResult out;
  double diag[P], vnorm2[P], x[P];
  int perm[P];
  if (!op) std::fill(dg, dg + m + 1, 0.0);
  if (op) std::fill(op, op + (m + 1) * d.n, 0.0);
  if (d.n == 0 || !whitening_of(d, out.whitening)) return out;
  if (!op && moment_fit<Q>(d, out.whitening, weighted, f, m, tol, rows, b, x)) {  // the fast path, else the QR
    out.full_rank = true;
    for (int s = 0; s <= m; ++s) dg[s] = kFactorial[m - s] * kFactorial[s] * x[dim_poly(m - 1) + s];
    return out;
  }
  if (op && moment_operator<Q>(d, out.whitening, weighted, m, tol, rows, b, op)) {
    out.full_rank = true;
    return out;
  }
  weighted_rows<Q>(d, out.whitening, weighted, rows, b);  // b = weights
  if (!op)
    for (int i = 0; i < d.n; ++i) b[i] *= f[i];
  out.full_rank = d.n >= P && pivoted_qr<P>(rows, d.n, tol, diag, vnorm2, perm) == P;
  if (out.full_rank && op) {
    for (int k = 0; k < P; ++k) {
      const int s = perm[k] - dim_poly(m - 1);
      if (s >= 0 && s <= m) qr_operator_row<P>(rows, d.n, diag, vnorm2, k, b, kFactorial[m - s] * kFactorial[s], op + s * d.n);
    }
    return out;
  }
  if (out.full_rank) {
    qr_solve<P>(rows, d.n, diag, vnorm2, perm, b, x);
  } else {
    if (!force) return out;
    weighted_rows<Q>(d, out.whitening, weighted, rows, b);  // the factorisation overwrote them
    if (op) {
      basic_operator(rows, b, d.n, P, tol, m, op);
      return out;
    }
    for (int i = 0; i < d.n; ++i) b[i] *= f[i];
    basic_solution(rows, b, d.n, P, tol, x);
  }
  for (int s = 0; s <= m; ++s) dg[s] = kFactorial[m - s] * kFactorial[s] * x[dim_poly(m - 1) + s];
  return out;
}

// Pull-back of whitened m-th derivatives: with A = [[a, b], [b, c]], d_x = a d_1 + b d_2 and
// d_y = b d_1 + c d_2, so d_x^(m-j) d_y^j = sum_s [t^s] (a + b t)^(m-j) (b + c t)^j d_1^(m-s) d_2^s.
inline void pull_back(const Sym2& a, int m, const double* dg, double* out) {
  for (int j = 0; j <= m; ++j) {
    double poly[kMaxOrder + 1] = {1};
    int len = 1;
    for (int k = 0; k < m; ++k, ++len) {  // multiply by (a + b t) or (b + c t)
      const double c0 = k < m - j ? a.a : a.b, c1 = k < m - j ? a.b : a.c;
      for (int s = len; s >= 0; --s) poly[s] = c0 * (s < len ? poly[s] : 0.0) + (s > 0 ? c1 * poly[s - 1] : 0.0);
    }
    double sum = 0;
    for (int s = 0; s <= m; ++s) sum += poly[s] * dg[s];
    out[j] = std::isfinite(sum) ? sum : 0.0;
  }
}

}  // namespace anisometric::detail
