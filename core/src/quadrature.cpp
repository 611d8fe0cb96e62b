#include "anisometric/quadrature.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace anisometric {
namespace {

// Orbits of barycentric coordinates (l0, l1, l2) -> (xi, eta) = (l1, l2).
void add_centroid(std::vector<QuadraturePoint>& r, double w) { r.push_back({1.0 / 3, 1.0 / 3, w}); }
void add_orbit3(std::vector<QuadraturePoint>& r, double a, double w) {  // (a, b, b), 3 points
  const double b = 0.5 * (1 - a);
  r.push_back({b, b, w});
  r.push_back({a, b, w});
  r.push_back({b, a, w});
}
void add_orbit6(std::vector<QuadraturePoint>& r, double x, double y, double w) {  // 6 permutations
  const double l[3] = {x, y, 1 - x - y};
  for (int i = 0; i < 3; ++i) {
    r.push_back({l[i], l[(i + 1) % 3], w});
    r.push_back({l[(i + 1) % 3], l[i], w});
  }
}

std::vector<QuadraturePoint> make_rule(int degree) {
  std::vector<QuadraturePoint> r;
  switch (degree) {
    case 1:
      add_centroid(r, 1.0);
      break;
    case 2:
      add_orbit3(r, 2.0 / 3, 1.0 / 3);
      break;
    case 5: {  // Radon's 7-point rule, closed form
      const double s15 = std::sqrt(15.0);
      add_centroid(r, 9.0 / 40);
      add_orbit3(r, 1 - 2 * (6 - s15) / 21, (155 - s15) / 1200);
      add_orbit3(r, 1 - 2 * (6 + s15) / 21, (155 + s15) / 1200);
      break;
    }
    case 6:  // Dunavant (1985) degree 6, 12 points. Digits re-solved from the moment
             // equations (Newton in long double, residual < 1e-18).
      add_orbit3(r, 0.50142650965817917925, 0.11678627572637938474);
      add_orbit3(r, 0.87382197101699553841, 0.05084490637020682032);
      add_orbit6(r, 0.05314504984481693934, 0.31035245103378441409, 0.08285107561837356412);
      break;
    case 8:  // Dunavant degree 8, 16 points, same procedure.
      add_centroid(r, 0.14431560767778722094);
      add_orbit3(r, 0.08141482341455362038, 0.09509163426728459055);
      add_orbit3(r, 0.65886138449647951008, 0.10321737053471824172);
      add_orbit3(r, 0.89890554336593805223, 0.03245849762319807560);
      add_orbit6(r, 0.00839477740995765861, 0.26311282963463799962, 0.02723031417443500925);
      break;
  }
  return r;
}

constexpr std::array<int, 9> kTabulated = {0, 1, 2, 5, 5, 5, 6, 8, 8};  // degree -> rule used

void check_degree(int degree) {
  if (degree < 1 || degree > 8)
    throw std::invalid_argument("triangle quadrature: degree " + std::to_string(degree) + " not in 1..8");
}

}  // namespace

int dunavant_rule_degree(int degree) {
  check_degree(degree);
  return kTabulated[degree];
}

std::span<const QuadraturePoint> dunavant_rule(int degree) {
  check_degree(degree);
  static const std::array<std::vector<QuadraturePoint>, 9> rules = [] {
    std::array<std::vector<QuadraturePoint>, 9> all;
    for (int d = 1; d <= 8; ++d) all[d] = make_rule(kTabulated[d]);
    return all;
  }();
  return rules[degree];
}

std::vector<QuadraturePoint> composite_rule(int s, int degree) {
  if (s < 1) throw std::invalid_argument("composite quadrature: subdivisions must be >= 1, got " + std::to_string(s));
  const auto base = dunavant_rule(degree);
  std::vector<QuadraturePoint> out;
  out.reserve(static_cast<std::size_t>(s) * s * base.size());
  const double h = 1.0 / s, ws = 1.0 / (static_cast<double>(s) * s);
  for (int j = 0; j < s; ++j)
    for (int i = 0; i + j < s; ++i) {
      // "upward" sub-triangle (i,j), (i+1,j), (i,j+1): x = x0 + h (xi, eta)
      for (const auto& q : base) out.push_back({(i + q.xi) * h, (j + q.eta) * h, q.w * ws});
      // "downward" sub-triangle (i+1,j+1), (i,j+1), (i+1,j): x = x0 - h (xi, eta)
      if (i + j + 1 < s)
        for (const auto& q : base) out.push_back({(i + 1 - q.xi) * h, (j + 1 - q.eta) * h, q.w * ws});
    }
  return out;
}

std::vector<QuadraturePoint> composite_nodes(int s) {
  if (s < 1) throw std::invalid_argument("composite quadrature: subdivisions must be >= 1, got " + std::to_string(s));
  std::vector<QuadraturePoint> out;
  for (int j = 0; j <= s; ++j)
    for (int i = 0; i + j <= s; ++i) out.push_back({static_cast<double>(i) / s, static_cast<double>(j) / s, 0.0});
  return out;
}

}  // namespace anisometric
