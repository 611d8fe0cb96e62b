// The generated rules of quadrature.hpp: Gauss-Legendre by Newton on P_n, the collapsed
// (Duffy) product rule on the triangle; cached per size.
#include "anisometric/quadrature.hpp"

#include <cmath>
#include <utility>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace anisometric {
namespace {

// Gauss-Legendre nodes on [-1,1] by Newton's method on P_n (three-term recurrence).
LineRule make_gauss_legendre(int n) {
  LineRule rule;
  rule.points.resize(n);
  rule.weights.resize(n);
  // P_n(x) and P_n'(x) by the three-term recurrence
  auto legendre = [n](double x) {
    double p0 = 1, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    return std::pair{p1, n * (x * p1 - p0) / (x * x - 1)};
  };
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      const auto [pn, dpn] = legendre(x);
      const double dx = pn / dpn;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    const double dp = legendre(x).second;  // derivative at the converged node
    // map to [0,1]: node (1 - x)/2 (ascending), weight 2/((1-x^2) P_n'(x)^2) / 2
    rule.points[i] = 0.5 * (1 - x);
    rule.weights[i] = 1.0 / ((1 - x * x) * dp * dp);
  }
  return rule;
}

TriangleRule make_triangle_rule(int degree) {
  // integral over the reference triangle {x,y >= 0, x + y <= 1} of g(x,y)
  //   = integral_[0,1]^2 g(s, (1-s) t) (1-s) ds dt; the integrand has degree degree+1 in s.
  const LineRule& rs = line_rule(degree + 1);
  const LineRule& rt = line_rule(degree);
  TriangleRule rule;
  rule.degree = degree;
  for (std::size_t i = 0; i < rs.points.size(); ++i)
    for (std::size_t j = 0; j < rt.points.size(); ++j) {
      const double s = rs.points[i], t = rt.points[j];
      const double x = s, y = (1 - s) * t;
      rule.barycentric.push_back({1 - x - y, x, y});
      rule.weights.push_back(2 * rs.weights[i] * rt.weights[j] * (1 - s));  // reference area 1/2
    }
  return rule;
}

std::mutex cache_mutex;

}  // namespace

const LineRule& gauss_legendre(int n) {
  if (n < 1 || n > 64) throw std::invalid_argument("gauss_legendre: number of points " + std::to_string(n) + " not in 1..64");
  static std::map<int, std::unique_ptr<LineRule>> cache;
  std::lock_guard lock(cache_mutex);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<LineRule>(make_gauss_legendre(n));
  return *slot;
}

const LineRule& line_rule(int degree) {
  if (degree < 0) throw std::invalid_argument("line_rule: negative degree");
  return gauss_legendre(degree / 2 + 1);
}

const TriangleRule& triangle_rule(int degree) {
  if (degree < 0 || degree > 30) throw std::invalid_argument("triangle_rule: degree " + std::to_string(degree) + " not in 0..30");
  static std::map<int, std::unique_ptr<TriangleRule>> cache;
  {
    std::lock_guard lock(cache_mutex);
    auto it = cache.find(degree);
    if (it != cache.end()) return *it->second;
  }
  auto rule = std::make_unique<TriangleRule>(make_triangle_rule(degree));  // locks inside
  std::lock_guard lock(cache_mutex);
  auto& slot = cache[degree];
  if (!slot) slot = std::move(rule);
  return *slot;
}

}  // namespace anisometric
