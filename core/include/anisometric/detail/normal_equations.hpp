#pragma once
// The fast path of the recovery's least-squares fits min |Phi x - b| (Phi: n x P, P fixed at
// compile time, the weighted monomials of a patch): the normal equations G x = Phi^T b with
// G = Phi^T Phi, on the stack, and the decision whether they may be used at all.
//
// Method: G is Jacobi-scaled (G_s = S G S, S = diag(G_jj)^-1/2, unit diagonal), factorised
// G_s = L L^T (Cholesky), and L^-1 is formed explicitly (P^3/6 flops, less than forming G
// for the patches of the recovery). L^-1 gives a guaranteed bound on the condition number:
// lambda_max(G_s) <= trace(G_s) = P and 1/lambda_min(G_s) <= trace(G_s^-1) = |L^-1|_F^2, so
//   cond(G_s) <= kappa = P |L^-1|_F^2   and   cond(Phi)^2 <= kappa max_j G_jj / min_j G_jj.
// The normal equations are accepted only if
//   - kappa <= kMaxScaledCondition (1e8): the rounding error of the solution, ~ kappa eps, is
//     then reduced to the level of a QR solution by one step of iterative refinement
//     (x += G^-1 Phi^T (b - Phi x), the residual in double precision), which the caller
//     skips when kappa <= kRefineAbove (1e3: an error ~ 1e-13 already); and
//   - the bound on cond(Phi) is below rank_margin / rank_tolerance (rank_margin = 0.1): then a
//     column-pivoted QR of Phi passes the rank test |R_kk| > rank_tolerance |R_00| of the
//     caller (in exact arithmetic |R_kk| >= sigma_min(Phi) and |R_00| <= sigma_max(Phi)), so
//     the normal equations never accept a patch the QR would reject.
// Otherwise (a zero or dependent column, a non-positive pivot, an ill-conditioned patch)
// scaled_cholesky returns false and the caller uses its pivoted QR, which decides the rank.
// Inputs: G (formed by the caller; the recovery sums it from the patch's moments), the
// caller's rank tolerance. Throws nothing.
#include <cmath>

namespace anisometric::detail {

inline constexpr double kMaxScaledCondition = 1e8;
inline constexpr double kRankMargin = 0.1;
inline constexpr double kRefineAbove = 1e3;

// The loops of these small fixed-size factorisations are unrolled whole (their triangular bounds
// become constants); the row operations run two columns per SSE2 step on rows padded to an
// even length W (the entries below the diagonal and the pad hold zeros or are never read:
// each step does exactly the scalar operations of the unpadded loop on the entries it keeps).
#define ANISOMETRIC_UNROLL _Pragma("GCC unroll 32")

// Two doubles per SSE2 step (also the recovery's moments, recovery_fit.hpp): unaligned load/store.
using Pair = double __attribute__((vector_size(16)));
inline Pair load_pair(const double* p) {
  Pair v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store_pair(double* p, Pair v) { __builtin_memcpy(p, &v, sizeof v); }

namespace cholesky_detail {
constexpr int padded(int p) { return (p + 1) & ~1; }
}  // namespace cholesky_detail

// The factorisation G_s = U^T U (U = L^T upper triangular), kept as S and V = U^-1 (upper
// triangular, v[i][j] for j >= i, zeros elsewhere; |L^-1|_F = |V|_F). The loops run along rows.
template <int P>
struct ScaledCholesky {
  static constexpr int W = cholesky_detail::padded(P);
  double scale[P];
  alignas(16) double v[P][W];
  double kappa = 0;  // the bound P |V|_F^2 >= cond(G_s)

  // t = V^T (S y), then x_i = s_i (V t)_i for the `count` indices i from `first` (all by default).
  void solve(const double (&y)[P], double (&x)[P], int first = 0, int count = P) const {
    alignas(16) double t[W] = {};
    ANISOMETRIC_UNROLL
    for (int i = 0; i < P; ++i) {  // t += (s_i y_i) v[i][.], the zeros of row i included
      const Pair syi = Pair{1.0, 1.0} * (scale[i] * y[i]);
      ANISOMETRIC_UNROLL
      for (int j = i & ~1; j < W; j += 2) store_pair(t + j, load_pair(t + j) + syi * load_pair(v[i] + j));
    }
    for (int i = first; i < first + count; ++i) {
      double s = 0;
      for (int j = i; j < P; ++j) s += v[i][j] * t[j];
      x[i] = scale[i] * s;
    }
  }
};

// The scaled Cholesky factor of g (upper triangle read) and its inverse, with the acceptance
// test of the file comment; false if the normal equations must not be used.
template <int P>
bool scaled_cholesky(const double (&g)[P][P], double rank_tolerance, ScaledCholesky<P>& out) {
  constexpr int W = ScaledCholesky<P>::W;
  double gmax = 0, gmin = INFINITY;
  ANISOMETRIC_UNROLL
  for (int j = 0; j < P; ++j) {
    const double d = g[j][j];
    if (!(d > 0) || !std::isfinite(d)) return false;
    gmax = d > gmax ? d : gmax, gmin = d < gmin ? d : gmin;
    out.scale[j] = 1 / std::sqrt(d);
  }
  alignas(16) double u[P][W];
  ANISOMETRIC_UNROLL
  for (int i = 0; i < P; ++i)  // G_s, upper triangle; zeros below and in the pad
    ANISOMETRIC_UNROLL
    for (int j = 0; j < W; ++j) u[i][j] = j >= i && j < P ? g[i][j] * (out.scale[i] * out.scale[j]) : 0.0;
  ANISOMETRIC_UNROLL
  for (int k = 0; k < P; ++k) {  // right-looking: row k of U, then the trailing update
    if (!(u[k][k] > 0)) return false;
    const double ukk = std::sqrt(u[k][k]);
    const Pair inv = Pair{1.0, 1.0} * (1 / ukk);
    ANISOMETRIC_UNROLL
    for (int j = k & ~1; j < W; j += 2) store_pair(u[k] + j, load_pair(u[k] + j) * inv);
    u[k][k] = ukk;
    ANISOMETRIC_UNROLL
    for (int i = k + 1; i < P; ++i) {
      const Pair uki = Pair{1.0, 1.0} * u[k][i];
      ANISOMETRIC_UNROLL
      for (int j = i & ~1; j < W; j += 2) store_pair(u[i] + j, load_pair(u[i] + j) - uki * load_pair(u[k] + j));
    }
  }
  Pair frob2 = {0.0, 0.0};  // V = U^-1 by back substitution, row by row from the last
  ANISOMETRIC_UNROLL
  for (int i = P - 1; i >= 0; --i) {
    alignas(16) double row[W] = {};
    row[i] = 1;
    ANISOMETRIC_UNROLL
    for (int k = i + 1; k < P; ++k) {
      const Pair uik = Pair{1.0, 1.0} * u[i][k];
      ANISOMETRIC_UNROLL
      for (int j = k & ~1; j < W; j += 2) store_pair(row + j, load_pair(row + j) - uik * load_pair(out.v[k] + j));
    }
    const Pair inv = Pair{1.0, 1.0} * (1 / u[i][i]);
    ANISOMETRIC_UNROLL
    for (int j = 0; j < W; j += 2) {  // row is zero left of i (v[k] is zero left of k > i)
      const Pair vij = load_pair(row + j) * inv;
      store_pair(out.v[i] + j, vij);
      frob2 += vij * vij;
    }
  }
  out.kappa = P * (frob2[0] + frob2[1]);
  const double rank_limit = kRankMargin / rank_tolerance;
  return out.kappa <= kMaxScaledCondition && out.kappa * (gmax / gmin) <= rank_limit * rank_limit;
}

#undef ANISOMETRIC_UNROLL

}  // namespace anisometric::detail
