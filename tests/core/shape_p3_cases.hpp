#pragma once
// Test helper: a fixed, platform-independent family of 3000 quartics with floor ratios, on which
// the P3 shape optima are compared with a stored reference (shape_p3_reference.inc). The numbers
// come from splitmix64 mapped to doubles by explicit formulas (no std::*_distribution, whose
// output differs between standard libraries), so the family is the same everywhere.
// Families: random coefficients; products of four real linear factors (scaled); sums of two
// squares of quadratics (definite); x^4, x^3 y, x^2 y^2 rotated; the same plus a perturbation
// of relative size 1e-3, 1e-6 or 1e-9. Inputs: none. Throws nothing.
#include <cmath>
#include <cstdint>
#include <vector>

#include "anisometric/homogeneous_polynomial.hpp"

namespace anisometric::test {

struct ShapeP3Case {
  Quartic pi;
  double ratio = 0;
};

class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : s_(seed) {}
  double unit() {  // in [0, 1)
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

 private:
  std::uint64_t s_;
};

// The product of the linear forms cos(t_i) y - sin(t_i) x (roots at the angles t_i), in Taylor
// coefficients a x^4 + 4b x^3 y + 6c x^2 y^2 + 4d x y^3 + e y^4.
inline Quartic product_of_factors(const double* t, double scale) {
  double p[5] = {1, 0, 0, 0, 0};  // plain coefficients of x^(k-j) y^j, degree k so far
  for (int k = 0; k < 4; ++k) {
    const double u = -std::sin(t[k]), v = std::cos(t[k]);
    double n[5] = {0, 0, 0, 0, 0};
    for (int j = 0; j <= k; ++j) n[j] += u * p[j], n[j + 1] += v * p[j];
    for (int j = 0; j < 5; ++j) p[j] = n[j];
  }
  return {scale * p[0], scale * p[1] / 4, scale * p[2] / 6, scale * p[3] / 4, scale * p[4]};
}

inline std::vector<ShapeP3Case> shape_p3_cases() {
  const double ratios[5] = {1e-1, 1e-2, 1e-4, 1e-8, 1e-12};
  const Quartic degenerate[3] = {{1, 0, 0, 0, 0}, {0, 0.25, 0, 0, 0}, {0, 0, 1.0 / 6, 0, 0}};
  SplitMix g(20261215);
  std::vector<ShapeP3Case> cases;
  auto coefficient = [&] { return g.uniform(-3, 3); };
  for (int i = 0; i < 3000; ++i) {
    const double ratio = ratios[i % 5];
    Quartic pi;
    if (i < 1500) {
      pi = {coefficient(), coefficient(), coefficient(), coefficient(), coefficient()};
    } else if (i < 2100) {
      double t[4];
      for (double& v : t) v = g.uniform(0, M_PI);
      pi = product_of_factors(t, std::pow(10.0, g.uniform(-3, 3)));
    } else if (i < 2500) {  // (u1 x^2 + 2 v1 xy + w1 y^2)^2 +- (same)^2
      const double u1 = coefficient(), v1 = coefficient(), w1 = coefficient();
      const double u2 = coefficient(), v2 = coefficient(), w2 = coefficient(), s = i % 2 ? 1 : -1;
      auto sq = [](double u, double v, double w) {
        return Quartic{u * u, u * v, (2 * u * w + 4 * v * v) / 6, v * w, w * w};
      };
      const Quartic p1 = sq(u1, v1, w1), p2 = sq(u2, v2, w2);
      pi = {s * (p1.a + p2.a), s * (p1.b + p2.b), s * (p1.c + p2.c), s * (p1.d + p2.d), s * (p1.e + p2.e)};
    } else {
      pi = degenerate[i % 3].compose(Mat2::rotation(g.uniform(0, 2 * M_PI)));
      if (i >= 2800) {
        const double eps = std::pow(10.0, -3.0 * (1 + i % 3));
        pi = {pi.a + eps * coefficient(), pi.b + eps * coefficient(), pi.c + eps * coefficient(),
              pi.d + eps * coefficient(), pi.e + eps * coefficient()};
      }
    }
    cases.push_back({pi, ratio});
  }
  return cases;
}

}  // namespace anisometric::test
