#include "anisometric/function_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include <fmt/format.h>

namespace anisometric {

namespace {

constexpr int kGrid = 128;           // intervals per side of the bounding box
constexpr int kLevels = 40;          // halvings of the spacing around a candidate
constexpr int kCandidates = 64;      // refined grid points at most
constexpr int kSpread = 8;           // grid cells between two refined candidates
constexpr double kPoleGrowth = 1 << (kLevels / 2);  // 2^(levels/2): a pole of order >= 1/2
constexpr double kExcess = 1e12;     // |f| this many times its typical size and still growing
constexpr double kStillGrowing = 32;  // ... by this factor: a pole that a grid node lies very near

bool in_region(const SampledRegion& r, Vec2 p) {
  const bool in_box = p.x >= r.x0 && p.x <= r.x1 && p.y >= r.y0 && p.y <= r.y1;
  return in_box && (!r.contains || r.contains(p));
}

std::string point(Vec2 p) { return fmt::format("(x, y) = ({:.6g}, {:.6g})", p.x, p.y); }

bool finite_up_to(const Taylor3& t, int order) {
  bool ok = std::isfinite(t.f);
  if (order >= 1) ok = ok && std::isfinite(t.d1[0]) && std::isfinite(t.d1[1]);
  if (order >= 2) ok = ok && std::all_of(t.d2.begin(), t.d2.end(), [](double v) { return std::isfinite(v); });
  if (order >= 3) ok = ok && std::all_of(t.d3.begin(), t.d3.end(), [](double v) { return std::isfinite(v); });
  return ok;
}

// |f(p)|, or throws SingularFunction naming p (and `context`) if f or its derivatives are not finite.
double checked_magnitude(const SmoothFunction& f, Vec2 p, int order, const char* context) {
  double value = NAN;
  try {
    value = f.taylor(p.x, p.y, 0).f;
  } catch (const std::domain_error&) {
  }
  if (!std::isfinite(value)) throw SingularFunction(fmt::format("the function is not finite at {}{}", point(p), context), p);
  if (order > 0) {
    bool ok = false;
    try {
      ok = finite_up_to(f.taylor(p.x, p.y, order), order);
    } catch (const std::domain_error&) {
    }
    if (!ok)
      throw SingularFunction(fmt::format("the function's derivatives of order <= {} are not finite at {}{}", order, point(p), context), p);
  }
  return std::abs(value);
}

struct Grid {
  double hx = 0, hy = 0;
  std::vector<double> magnitude;  // |f| at node (i, j) -> i + (kGrid + 1) j; NaN outside the region
  Vec2 node(const SampledRegion& r, int i, int j) const {
    return {i == kGrid ? r.x1 : r.x0 + i * hx, j == kGrid ? r.y1 : r.y0 + j * hy};
  }
  double at(int i, int j) const { return magnitude[static_cast<std::size_t>(i + (kGrid + 1) * j)]; }
};

Grid sample_grid(const SmoothFunction& f, int order, const SampledRegion& r) {
  Grid g;
  g.hx = (r.x1 - r.x0) / kGrid, g.hy = (r.y1 - r.y0) / kGrid;
  g.magnitude.assign(static_cast<std::size_t>((kGrid + 1) * (kGrid + 1)), NAN);
  for (int j = 0; j <= kGrid; ++j)
    for (int i = 0; i <= kGrid; ++i) {
      const Vec2 p = g.node(r, i, j);
      if (in_region(r, p)) g.magnitude[static_cast<std::size_t>(i + (kGrid + 1) * j)] = checked_magnitude(f, p, order, "");
    }
  return g;
}

// Grid nodes where |f| is locally largest (>= its 8 neighbours in the region), largest first,
// at most kCandidates, no two within kSpread cells.
std::vector<std::pair<int, int>> candidates(const Grid& g) {
  std::vector<std::pair<int, int>> local;
  for (int j = 0; j <= kGrid; ++j)
    for (int i = 0; i <= kGrid; ++i) {
      const double v = g.at(i, j);
      if (std::isnan(v)) continue;
      bool largest = true;
      for (int dj = -1; dj <= 1 && largest; ++dj)
        for (int di = -1; di <= 1 && largest; ++di) {
          const int a = i + di, b = j + dj;
          if (a >= 0 && a <= kGrid && b >= 0 && b <= kGrid && g.at(a, b) > v) largest = false;
        }
      if (largest) local.emplace_back(i, j);
    }
  std::stable_sort(local.begin(), local.end(), [&](auto p, auto q) { return g.at(p.first, p.second) > g.at(q.first, q.second); });
  std::vector<std::pair<int, int>> kept;
  for (auto c : local) {
    const bool near = std::any_of(kept.begin(), kept.end(), [&](auto k) {
      return std::abs(k.first - c.first) < kSpread && std::abs(k.second - c.second) < kSpread;
    });
    if (!near) kept.push_back(c);
    if (static_cast<int>(kept.size()) == kCandidates) break;
  }
  return kept;
}

// |f| at the end of kLevels halvings around `start` (5 x 5 points of spacing h/2 at each level).
double refined_peak(const SmoothFunction& f, const SampledRegion& r, Vec2 start, double hx, double hy, Vec2& at) {
  Vec2 c = start;
  double peak = checked_magnitude(f, c, 0, "");
  const std::string context = fmt::format(" (sampling refined around {})", point(start));
  for (int level = 0; level < kLevels; ++level) {
    const Vec2 centre = c;
    for (int j = -2; j <= 2; ++j)
      for (int i = -2; i <= 2; ++i) {
        const Vec2 p{centre.x + 0.5 * i * hx, centre.y + 0.5 * j * hy};
        if ((i == 0 && j == 0) || !in_region(r, p)) continue;
        const double v = checked_magnitude(f, p, 0, context.c_str());
        if (v > peak) peak = v, c = p;
      }
    hx *= 0.5, hy *= 0.5;
  }
  at = c;
  return peak;
}

// 90th percentile of |f| over the grid (its typical size), or the largest if that is 0.
double typical_magnitude(const Grid& g) {
  std::vector<double> v;
  for (double m : g.magnitude)
    if (!std::isnan(m)) v.push_back(m);
  if (v.empty()) return 0;
  auto q = v.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), q, v.end());
  return *q > 0 ? *q : *std::max_element(v.begin(), v.end());
}

}  // namespace

void check_function_on_region(const SmoothFunction& f, int order, const SampledRegion& r) {
  if (!(r.x0 < r.x1) || !(r.y0 < r.y1) || !std::isfinite(r.x1 - r.x0) || !std::isfinite(r.y1 - r.y0))
    throw std::invalid_argument(fmt::format("function check: bad region [{}, {}] x [{}, {}]", r.x0, r.x1, r.y0, r.y1));
  if (order < 0 || order > 3) throw std::invalid_argument(fmt::format("function check: order {} is not in 0..3", order));
  const Grid g = sample_grid(f, order, r);
  const double typical = typical_magnitude(g);
  for (const auto& [i, j] : candidates(g)) {
    const Vec2 start = g.node(r, i, j);
    const double grid_value = g.at(i, j);
    Vec2 at;
    const double peak = refined_peak(f, r, start, g.hx, g.hy, at);
    const bool growing = peak >= kPoleGrowth * std::max(grid_value, std::numeric_limits<double>::min());
    const bool excessive = peak >= kExcess * std::max(typical, std::numeric_limits<double>::min()) &&
                           peak >= kStillGrowing * grid_value;
    if (growing || excessive)
      throw SingularFunction(fmt::format("the function is unbounded near {}: |f| grows from {:.3g} to {:.3g} as the sampling "
                                         "is refined {} times around that point (spacing {:.2g}; its typical size is {:.3g})",
                                         point(at), grid_value, peak, kLevels, std::ldexp(std::max(g.hx, g.hy), -kLevels - 1), typical),
                             at);
  }
}

}  // namespace anisometric
