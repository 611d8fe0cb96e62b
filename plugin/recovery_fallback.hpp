#pragma once
// Stand-in for core/include/anisometric/recovery.hpp, used only while the core does not
// provide it (the plugin includes the core header when it exists). Derivatives of order m
// at each vertex from a weighted least-squares fit of a complete polynomial of degree m on
// the Lagrange nodes of the vertex's patch (1-ring, grown to 2/3-rings until there are at
// least twice as many nodes as coefficients). Exact for polynomials of degree <= m.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "anisometric/derivative_field.hpp"
#include "anisometric/mesh.hpp"

namespace anisometric {
namespace fallback_detail {

inline DerivativeField fit(const TriangleMesh& mesh, const EdgeTable* edges, std::span<const double> vv,
                           std::span<const double> ev, int order) {
  if (order < 2 || order > 3) throw std::invalid_argument("recovery: order must be 2 or 3");
  const std::size_t nv = mesh.num_vertices();
  if (vv.size() != nv) throw std::invalid_argument("recovery: one value per vertex expected");
  std::vector<std::vector<int>> vt(nv);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    for (int v : mesh.triangles[t]) vt[v].push_back(static_cast<int>(t));
  const int ncoef = (order + 1) * (order + 2) / 2;
  DerivativeField out;
  out.order = order;
  out.values.assign(nv * (order + 1), 0.0);
  std::vector<int> tris, mark_t(mesh.num_triangles(), -1), mark_v(nv, -1), mark_e(edges ? edges->edges.size() : 0, -1);
  for (std::size_t v = 0; v < nv; ++v) {
    // grow the patch ring by ring
    tris.assign(vt[v].begin(), vt[v].end());
    for (int t : tris) mark_t[t] = static_cast<int>(v);
    std::vector<Vec2> pts;
    std::vector<double> val;
    for (int ring = 0; ring < 4; ++ring) {
      pts.clear(), val.clear();
      for (int t : tris) {
        for (int k = 0; k < 3; ++k) {
          const int w = mesh.triangles[t][k];
          if (mark_v[w] != static_cast<int>(v) * 4 + ring) {
            mark_v[w] = static_cast<int>(v) * 4 + ring;
            pts.push_back(mesh.vertices[w]), val.push_back(vv[w]);
          }
          if (edges) {
            const int e = edges->triangle_edges[t][k];
            if (mark_e[e] != static_cast<int>(v) * 4 + ring) {
              mark_e[e] = static_cast<int>(v) * 4 + ring;
              const auto& ab = edges->edges[e];
              const Vec2 p = mesh.vertices[ab[0]], q = mesh.vertices[ab[1]];
              pts.push_back({(p.x + q.x) / 2, (p.y + q.y) / 2}), val.push_back(ev[e]);
            }
          }
        }
      }
      if (static_cast<int>(pts.size()) >= 2 * ncoef || ring == 3) break;
      const std::size_t n = tris.size();
      for (std::size_t i = 0; i < n; ++i)
        for (int w : mesh.triangles[tris[i]])
          for (int t : vt[w])
            if (mark_t[t] != static_cast<int>(v)) mark_t[t] = static_cast<int>(v), tris.push_back(t);
    }
    if (static_cast<int>(pts.size()) < ncoef) throw std::invalid_argument("recovery: mesh too small for the fit");
    const Vec2 z = mesh.vertices[v];
    double h = 0;
    for (const Vec2& p : pts) h = std::max(h, std::hypot(p.x - z.x, p.y - z.y));
    Eigen::MatrixXd A(pts.size(), ncoef);
    Eigen::VectorXd b(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double x = (pts[i].x - z.x) / h, y = (pts[i].y - z.y) / h;
      const double w = 1.0 / (0.1 + x * x + y * y);
      int c = 0;
      for (int d = 0; d <= order; ++d)
        for (int j = 0; j <= d; ++j) A(i, c++) = w * std::pow(x, d - j) * std::pow(y, j);
      b(i) = w * val[i];
    }
    const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(b);
    // coefficient of x^(m-i) y^i is d^m f / dx^(m-i) dy^i / ((m-i)! i!) * h^m
    const int base = order * (order + 1) / 2;
    double fact[4] = {1, 1, 2, 6};
    for (int i = 0; i <= order; ++i)
      out.values[v * (order + 1) + i] = coef(base + i) * fact[order - i] * fact[i] / std::pow(h, order);
  }
  return out;
}

}  // namespace fallback_detail

inline DerivativeField recover_derivatives_p1(const TriangleMesh& mesh, std::span<const double> vertex_values,
                                              int order) {
  return fallback_detail::fit(mesh, nullptr, vertex_values, {}, order);
}
inline DerivativeField recover_derivatives_p2(const TriangleMesh& mesh, const EdgeTable& edges,
                                              std::span<const double> vertex_values,
                                              std::span<const double> edge_values, int order) {
  return fallback_detail::fit(mesh, &edges, vertex_values, edge_values, order);
}

}  // namespace anisometric
