// Point location by a bucket grid and the P1 transfer of vertex data; see point_location.hpp.
#include "anisometric/point_location.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace anisometric {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

PointLocator::PointLocator(const TriangleMesh& m) : mesh_(m) {
  x0_ = y0_ = kInf;
  double x1 = -kInf, y1 = -kInf;
  for (Vec2 p : m.vertices) x0_ = std::min(x0_, p.x), y0_ = std::min(y0_, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(m.num_triangles()) / 2)));
  dx_ = std::max(x1 - x0_, 1e-300) / n_, dy_ = std::max(y1 - y0_, 1e-300) / n_;
  cells_.resize(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_));
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    double a = kInf, b = -kInf, c = kInf, d = -kInf;
    for (int v : m.triangles[t]) {
      const Vec2 p = m.vertices[static_cast<std::size_t>(v)];
      a = std::min(a, p.x), b = std::max(b, p.x), c = std::min(c, p.y), d = std::max(d, p.y);
    }
    for (int i = cell_x(a); i <= cell_x(b); ++i)
      for (int j = cell_y(c); j <= cell_y(d); ++j) cells_[cell(i, j)].push_back(static_cast<int>(t));
  }
}

std::pair<int, std::array<double, 3>> PointLocator::locate(Vec2 p) const {
  int best = -1;
  double best_out = kInf;
  std::array<double, 3> best_l{};
  const int ci = cell_x(p.x), cj = cell_y(p.y);
  for (int ring = 0; ring <= n_ && best_out > 0; ++ring) {
    for (int i = ci - ring; i <= ci + ring; ++i)
      for (int j = cj - ring; j <= cj + ring; ++j) {
        if (i < 0 || j < 0 || i >= n_ || j >= n_) continue;
        if (std::max(std::abs(i - ci), std::abs(j - cj)) != ring) continue;
        for (int t : cells_[cell(i, j)]) {
          const auto l = barycentric(static_cast<std::size_t>(t), p);
          const double out = -std::min({l[0], l[1], l[2], 0.0});
          if (out < best_out) best_out = out, best = t, best_l = l;
        }
      }
    if (best >= 0 && ring >= 1) break;  // a near-miss at the boundary: good enough
  }
  if (best < 0) return {best, best_l};
  for (double& l : best_l) l = std::max(l, 0.0);
  const double s = best_l[0] + best_l[1] + best_l[2];
  for (double& l : best_l) l /= s;
  return {best, best_l};
}

int PointLocator::cell_x(double x) const { return std::clamp(static_cast<int>((x - x0_) / dx_), 0, n_ - 1); }
int PointLocator::cell_y(double y) const { return std::clamp(static_cast<int>((y - y0_) / dy_), 0, n_ - 1); }
std::size_t PointLocator::cell(int i, int j) const {
  return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j);
}

std::array<double, 3> PointLocator::barycentric(std::size_t t, Vec2 p) const {
  const auto& tri = mesh_.triangles[t];
  const Vec2 a = mesh_.vertices[static_cast<std::size_t>(tri[0])], b = mesh_.vertices[static_cast<std::size_t>(tri[1])],
             c = mesh_.vertices[static_cast<std::size_t>(tri[2])];
  const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  const double l1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
  const double l2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
  return {1 - l1 - l2, l1, l2};
}

std::vector<double> transfer_vertex_data(const TriangleMesh& from, const std::vector<double>& data, int width,
                                         const TriangleMesh& to) {
  if (width < 1 || data.size() != from.num_vertices() * static_cast<std::size_t>(width))
    throw std::invalid_argument(fmt::format("transfer: {} values for {} vertices x {} per vertex", data.size(),
                                            from.num_vertices(), width));
  const PointLocator locator(from);
  const std::size_t w = static_cast<std::size_t>(width);
  std::vector<double> out(to.num_vertices() * w);
  for (std::size_t v = 0; v < to.num_vertices(); ++v) {
    const auto [t, l] = locator.locate(to.vertices[v]);
    if (t < 0) throw std::runtime_error("transfer: a new vertex lies outside the old mesh");
    const auto& tri = from.triangles[static_cast<std::size_t>(t)];
    for (std::size_t k = 0; k < w; ++k) {
      double s = 0;
      for (std::size_t i = 0; i < 3; ++i) s += l[i] * data[static_cast<std::size_t>(tri[i]) * w + k];
      out[v * w + k] = s;
    }
  }
  return out;
}

}  // namespace anisometric
