#pragma once
// Test helper: an independent brute-force search for the largest ellipse {z^T H z <= 1} in the
// sublevel set {|P| <= 1} of an even form P of degree 2n, with the floor H >= floor Id, and an
// inclusion check on dense directions. Used by the P3 shape tests and the `metric` command tests.
// Inputs: a homogeneous polynomial and the search resolution. Throws nothing.
#include <algorithm>
#include <cmath>
#include <vector>

#include "anisometric/detail/even_form_ellipse.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::test {

using detail::EvenForm;

// min over directions of (z^T H z)^n / |P(z)|: >= 1 iff the ellipse is inside {|P| <= 1}. The
// 20000 directions are uniform in the ellipse's own frame (z = H^(-1/2) w, |w| = 1), where
// P(z) is a trigonometric polynomial of degree 2n: no thin feature can hide between them.
inline double inclusion_margin(const Sym2& h, const EvenForm& P, int /*n*/) {
  const Eigen2 e = eigen(h);
  const double s1 = 1 / std::sqrt(e.l1), s2 = 1 / std::sqrt(e.l2);
  double m = HUGE_VAL;
  for (int i = 0; i < 20000; ++i) {
    const double t = M_PI * (i + 0.5) / 20000, a = s1 * std::cos(t), b = s2 * std::sin(t);
    const double v = std::fabs(P(e.cs * a - e.sn * b, e.sn * a + e.cs * b));
    if (v > 0) m = std::fmin(m, 1 / v);
  }
  return m;
}

// Independent brute force for min det H s.t. (z^T H z)^n >= |P(z)| (dense directions) and
// H >= floor Id. H = R(theta) diag(l1, l2) R(theta)^T; for given (theta, l2) the least
// admissible l1 is explicit. Global grid on (theta, log l2), then coordinate refinement.
struct Brute {
  std::vector<double> cs, sn, w;
  double floor;
  Brute(const EvenForm& P, int n, double floor_, int dirs) : floor(floor_) {
    for (int i = 0; i < dirs; ++i) {
      const double t = M_PI * (i + 0.5) / dirs;
      cs.push_back(std::cos(t)), sn.push_back(std::sin(t));
      w.push_back(std::pow(std::fabs(P(cs.back(), sn.back())), 1.0 / n));
    }
  }
  double det(double theta, double l2) const {
    const double c = std::cos(theta), s = std::sin(theta);
    double l1 = floor;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double x = c * cs[i] + s * sn[i], y = -s * cs[i] + c * sn[i];
      if (x * x < 1e-14) {
        if (l2 * y * y < w[i]) return HUGE_VAL;
        continue;
      }
      l1 = std::fmax(l1, (w[i] - l2 * y * y) / (x * x));
    }
    return l1 * l2;
  }
  // The brute force's optimum is only admissible on its finite set of directions: it is
  // corrected by the margin on 20000 directions, (det scales as margin^(-2/n)), so that it
  // bounds the true optimum from above.
  double admissible_minimum(const EvenForm& P, int n, double lmax) const {
    double th = 0, l1 = 0, l2 = 0;
    minimum(lmax, th, l1, l2);
    const Sym2 h = from_eigen(l1, l2, std::cos(th), std::sin(th));
    const double margin = inclusion_margin(h, P, n);
    return h.det() * std::pow(std::fmin(margin, 1.0), -2.0 / n);
  }
  void minimum(double lmax, double& th_out, double& l1_out, double& l2_out) const {
    double best = HUGE_VAL, bt = 0, bl = 0;
    const double llo = std::log(floor), lhi = std::log(lmax);
    for (int i = 0; i < 180; ++i)
      for (int j = 0; j <= 120; ++j) {
        const double th = M_PI * i / 180, l = llo + (lhi - llo) * j / 120;
        const double d = det(th, std::exp(l));
        if (d < best) best = d, bt = th, bl = l;
      }
    double st = M_PI / 180, sl = (lhi - llo) / 120;
    for (int it = 0; it < 200 && (st > 1e-10 || sl > 1e-10); ++it) {
      bool moved = false;
      for (int k = 0; k < 16; ++k) {
        const double dt = st * std::cos(M_PI * k / 8), dl = sl * std::sin(M_PI * k / 8);
        const double l = std::clamp(bl + dl, llo, lhi);
        const double d = det(bt + dt, std::exp(l));
        if (d < best) best = d, bt += dt, bl = l, moved = true;
      }
      if (!moved) st /= 2, sl /= 2;
    }
    th_out = bt, l2_out = std::exp(bl), l1_out = best / l2_out;
  }
};

}  // namespace anisometric::test
