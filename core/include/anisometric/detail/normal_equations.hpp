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
// become constants).
#define ANISOMETRIC_UNROLL _Pragma("GCC unroll 32")

// The factorisation G_s = U^T U (U = L^T upper triangular), kept as S and V = U^-1 (upper
// triangular, v[i][j] for j >= i; |L^-1|_F = |V|_F). The loops run along rows.
template <int P>
struct ScaledCholesky {
  double scale[P];
  double v[P][P];
  double kappa = 0;  // the bound P |V|_F^2 >= cond(G_s)

  // x = G^-1 y (G unscaled): x = S V V^T S y.
  void solve(const double (&y)[P], double (&x)[P]) const {
    double t[P] = {};
    ANISOMETRIC_UNROLL
    for (int i = 0; i < P; ++i) {  // t = V^T (S y)
      const double syi = scale[i] * y[i];
      ANISOMETRIC_UNROLL
      for (int j = i; j < P; ++j) t[j] += syi * v[i][j];
    }
    ANISOMETRIC_UNROLL
    for (int i = 0; i < P; ++i) {  // x = S V t
      double s = 0;
      ANISOMETRIC_UNROLL
      for (int j = i; j < P; ++j) s += v[i][j] * t[j];
      x[i] = scale[i] * s;
    }
  }
};

// The scaled Cholesky factor of g (destroyed) and its inverse, with the acceptance test of the
// file comment; false if the normal equations must not be used.
template <int P>
bool scaled_cholesky(double (&g)[P][P], double rank_tolerance, ScaledCholesky<P>& out) {
  double gmax = 0, gmin = INFINITY;
  ANISOMETRIC_UNROLL
  for (int j = 0; j < P; ++j) {
    if (!(g[j][j] > 0) || !std::isfinite(g[j][j])) return false;
    gmax = std::fmax(gmax, g[j][j]), gmin = std::fmin(gmin, g[j][j]);
    out.scale[j] = 1 / std::sqrt(g[j][j]);
  }
  ANISOMETRIC_UNROLL
  for (int i = 0; i < P; ++i)  // G_s, upper triangle
    ANISOMETRIC_UNROLL
    for (int j = i; j < P; ++j) g[i][j] *= out.scale[i] * out.scale[j];
  ANISOMETRIC_UNROLL
  for (int k = 0; k < P; ++k) {  // right-looking: row k of U, then the trailing update
    if (!(g[k][k] > 0)) return false;
    const double ukk = std::sqrt(g[k][k]), inv = 1 / ukk;
    g[k][k] = ukk;
    ANISOMETRIC_UNROLL
    for (int j = k + 1; j < P; ++j) g[k][j] *= inv;
    ANISOMETRIC_UNROLL
    for (int i = k + 1; i < P; ++i) {
      const double uki = g[k][i];
      ANISOMETRIC_UNROLL
      for (int j = i; j < P; ++j) g[i][j] -= uki * g[k][j];
    }
  }
  double frob2 = 0;  // V = U^-1 by back substitution, row by row from the last
  ANISOMETRIC_UNROLL
  for (int i = P - 1; i >= 0; --i) {
    double row[P] = {};
    row[i] = 1;
    ANISOMETRIC_UNROLL
    for (int k = i + 1; k < P; ++k) {
      const double uik = g[i][k];
      ANISOMETRIC_UNROLL
      for (int j = k; j < P; ++j) row[j] -= uik * out.v[k][j];
    }
    const double inv = 1 / g[i][i];
    ANISOMETRIC_UNROLL
    for (int j = 0; j < P; ++j) {
      out.v[i][j] = j >= i ? row[j] * inv : 0.0;
      frob2 += out.v[i][j] * out.v[i][j];
    }
  }
  out.kappa = P * frob2;
  const double rank_limit = kRankMargin / rank_tolerance;
  return out.kappa <= kMaxScaledCondition && out.kappa * (gmax / gmin) <= rank_limit * rank_limit;
}

#undef ANISOMETRIC_UNROLL

}  // namespace anisometric::detail
