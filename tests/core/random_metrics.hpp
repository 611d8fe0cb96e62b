#pragma once
// Random metric fields for the tests of the metric algebra and the regularisation: SPD
// matrices with log-uniform eigenvalues and a uniform orientation, on a jittered grid.
// Inputs: a seed and ranges. Throws nothing.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::test {

inline double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

inline Sym2 random_metric(std::mt19937& rng, double lmin, double lmax) {
  const double l1 = std::exp(uniform(rng, std::log(lmin), std::log(lmax)));
  const double l2 = std::exp(uniform(rng, std::log(lmin), std::log(lmax)));
  const double t = uniform(rng, 0, std::numbers::pi);
  return from_eigen(l1, l2, std::cos(t), std::sin(t));
}

// max_i |p_i - q_i|_1 / trace(p_i)
inline double max_rel_diff(const std::vector<Sym2>& p, const std::vector<Sym2>& q) {
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Sym2 d = p[i] - q[i];
    worst = std::fmax(worst, (std::fabs(d.a) + std::fabs(d.b) + std::fabs(d.c)) / p[i].trace());
  }
  return worst;
}

// An n x n structured mesh of the unit square, interior vertices moved by up to `jitter`,
// with a wildly varying metric field (eigenvalues log-uniform in [1, lmax]).
struct RandomMetricField {
  TriangleMesh mesh;
  std::vector<Sym2> metric;
  RandomMetricField(std::mt19937& rng, int n, double jitter, double lmax) : mesh(structured_rectangle(0, 1, 0, 1, n, n)) {
    for (Vec2& z : mesh.vertices)
      if (z.x > 0 && z.x < 1 && z.y > 0 && z.y < 1) z.x += uniform(rng, -jitter, jitter), z.y += uniform(rng, -jitter, jitter);
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) metric.push_back(random_metric(rng, 1, lmax));
  }
};

}  // namespace anisometric::test
