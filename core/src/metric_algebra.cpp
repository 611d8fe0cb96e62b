#include "anisometric/metric_algebra.hpp"

#include <algorithm>
#include <cmath>

namespace anisometric {

Sym2 inverse_sqrt(const Sym2& m) {
  const Eigen2 e = eigen_fast(m);
  return from_eigen(1 / std::sqrt(e.l1), 1 / std::sqrt(e.l2), e.cs, e.sn);
}

namespace {

// Eigen-decomposition of P = M^(-1/2) N M^(-1/2) and the factor M^(1/2) (or M^(-1/2)).
struct Reduction {
  Eigen2 p;       // eigen of P
  Sym2 root;      // M^(1/2)
};

Reduction reduce(const Sym2& m, const Sym2& n) {
  const Eigen2 em = eigen_fast(m);
  const double s1 = std::sqrt(em.l1), s2 = std::sqrt(em.l2);
  const Sym2 inv_root = from_eigen(1 / s1, 1 / s2, em.cs, em.sn);
  const Sym2 root = from_eigen(s1, s2, em.cs, em.sn);
  const Mat2 r{inv_root.a, inv_root.b, inv_root.b, inv_root.c};
  return {eigen_fast(congruence(n, r)), root};
}

}  // namespace

Sym2 intersect(const Sym2& m, const Sym2& n) {
  const Reduction red = reduce(m, n);
  // N >= M, or M >= N, to rounding: return the dominant one unchanged (keeps fixed points exact)
  if (red.p.l2 >= 1 - 1e-9) return n;
  if (red.p.l1 <= 1 + 1e-9) return m;
  const Sym2 inner = from_eigen(std::fmax(red.p.l1, 1.0), std::fmax(red.p.l2, 1.0), red.p.cs, red.p.sn);
  const Mat2 r{red.root.a, red.root.b, red.root.b, red.root.c};
  return congruence(inner, r);
}

double log_distance(const Sym2& m, const Sym2& n) {
  const Reduction red = reduce(m, n);
  return 0.5 * std::log(std::fmax(red.p.l1, 1 / red.p.l2));
}

double size_distance(const Sym2& m, const Sym2& n) {
  const Eigen2 e = eigen_fast(inverse_sqrt(m) - inverse_sqrt(n));
  return std::fmax(std::fabs(e.l1), std::fabs(e.l2));
}

}  // namespace anisometric
