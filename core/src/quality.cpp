// Mesh quality against a metric: thesis chapter W^{1,p}, section "Quality of a
// triangulation generated from a metric"; sliverness from Proposition propSTan.
#include "anisometric/quality.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anisometric/parallel.hpp"

namespace anisometric {
namespace {

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

double cross(Vec2 u, Vec2 v) { return u.x * v.y - u.y * v.x; }
Vec2 minus(Vec2 q, Vec2 p) { return {q.x - p.x, q.y - p.y}; }

// Twice the (unsigned) area; throws on non-finite or flat triangles.
double checked_double_area(Vec2 p, Vec2 q, Vec2 r, const char* what) {
  if (!finite(p) || !finite(q) || !finite(r)) throw std::invalid_argument(std::string(what) + ": non-finite vertex");
  const double a2 = std::fabs(cross(minus(q, p), minus(r, p)));
  if (!(a2 > 0)) throw std::invalid_argument(std::string(what) + ": degenerate (zero-area) triangle");
  return a2;
}

void check_spd(const Sym2& h, const char* what) {
  if (!h.finite() || !(h.a > 0) || !(h.det() > 0))
    throw std::invalid_argument(std::string(what) + ": metric is not finite symmetric positive definite");
}

void check_vertex_metrics(const TriangleMesh& mesh, std::span<const Sym2> m, const char* what) {
  if (m.size() != mesh.num_vertices())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(m.size()) + " metrics for " +
                                std::to_string(mesh.num_vertices()) + " vertices");
  for (std::size_t v = 0; v < m.size(); ++v)
    if (!m[v].finite() || !(m[v].a > 0) || !(m[v].det() > 0))
      throw std::invalid_argument(std::string(what) + ": metric at vertex " + std::to_string(v) +
                                  " is not finite symmetric positive definite");
}

Sym2 barycentre_metric(const TriangleMesh& mesh, std::span<const Sym2> m, std::size_t t) {
  const auto& tri = mesh.triangles[t];
  return (1.0 / 3) * (m[tri[0]] + m[tri[1]] + m[tri[2]]);
}

}  // namespace

double sliverness(Vec2 p, Vec2 q, Vec2 r) {
  checked_double_area(p, q, r, "sliverness");
  // At a vertex with edge vectors u, v: tan(theta/2) = sin/(1+cos) = |u x v| / (|u||v| + u.v)
  // = (|u||v| - u.v) / |u x v|; the second form has no cancellation when theta > pi/2.
  // tan(theta/2) increases with theta: take the max over the three vertices.
  const Vec2 P[3] = {p, q, r};
  double t = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec2 u = minus(P[(k + 1) % 3], P[k]), v = minus(P[(k + 2) % 3], P[k]);
    const double uv = std::hypot(u.x, u.y) * std::hypot(v.x, v.y), dot = u.x * v.x + u.y * v.y;
    const double cr = std::fabs(cross(u, v));
    t = std::max(t, dot >= 0 ? cr / (uv + dot) : (uv - dot) / cr);
  }
  return std::max(1.0, t);
}

double rho(Vec2 p, Vec2 q, Vec2 r) {
  const double area = 0.5 * checked_double_area(p, q, r, "rho");
  const Vec2 e[3] = {minus(q, p), minus(r, q), minus(p, r)};
  double d2 = 0;
  for (const Vec2& u : e) d2 = std::max(d2, u.x * u.x + u.y * u.y);
  return d2 / area;
}

double rho_in_metric(Vec2 p, Vec2 q, Vec2 r, const Sym2& h) {
  check_spd(h, "rho_in_metric");
  // Under A = sqrt(h): |A u|^2 = u^T h u and |A T| = sqrt(det h) |T|.
  const double area = 0.5 * checked_double_area(p, q, r, "rho_in_metric") * std::sqrt(h.det());
  const Vec2 e[3] = {minus(q, p), minus(r, q), minus(p, r)};
  double d2 = 0;
  for (const Vec2& u : e) d2 = std::max(d2, h.quad(u));
  return d2 / area;
}

double metric_length(Vec2 p, Vec2 q, const Sym2& h) {
  if (!finite(p) || !finite(q)) throw std::invalid_argument("metric_length: non-finite point");
  // positive semi-definite up to rounding
  const double scale = std::fabs(h.a) + std::fabs(h.c);
  if (!h.finite() || h.a < 0 || h.c < 0 || h.det() < -1e-12 * scale * scale)
    throw std::invalid_argument("metric_length: metric is not finite symmetric positive semi-definite");
  return std::sqrt(std::max(0.0, h.quad(minus(q, p))));
}

TriangleQuality triangle_quality(const TriangleMesh& mesh, std::span<const Sym2> vertex_metric) {
  check_vertex_metrics(mesh, vertex_metric, "triangle_quality");
  mesh.validate();
  const std::size_t n = mesh.num_triangles();
  TriangleQuality out;
  out.sliverness.resize(n);
  out.rho.resize(n);
  out.log_size.resize(n);
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {  // per triangle: any thread count, same bits
    for (std::size_t t = b; t < e; ++t) {
      const auto& tri = mesh.triangles[t];
      const Vec2 p = mesh.vertices[tri[0]], q = mesh.vertices[tri[1]], r = mesh.vertices[tri[2]];
      const Sym2 h = barycentre_metric(mesh, vertex_metric, t);  // SPD: mean of SPD matrices
      out.sliverness[t] = sliverness(p, q, r);
      out.rho[t] = rho_in_metric(p, q, r, h);
      // ln(|T| sqrt(det h)) as a sum of logs: no overflow for extreme metrics
      out.log_size[t] = std::log(mesh.area(t)) + 0.5 * std::log(h.det());
    }
  });
  return out;
}

Realisation realisation(std::span<const double> rho, std::span<const double> weight, double rho_bad) {
  if (rho.size() != weight.size())
    throw std::invalid_argument("realisation: " + std::to_string(weight.size()) + " weights for " +
                                std::to_string(rho.size()) + " triangles");
  if (!(rho_bad > 0) || !std::isfinite(rho_bad)) throw std::invalid_argument("realisation: rho_bad must be positive");
  Realisation r;
  double total = 0, bad = 0;
  for (std::size_t t = 0; t < rho.size(); ++t) {
    if (!(weight[t] >= 0) || !std::isfinite(weight[t]))
      throw std::invalid_argument("realisation: weight of triangle " + std::to_string(t) + " is negative or not finite");
    total += weight[t];
    r.worst_rho = std::max(r.worst_rho, rho[t]);
    if (rho[t] > rho_bad) ++r.unrealised, bad += weight[t];
  }
  r.share = total > 0 ? bad / total : 0;
  return r;
}

MeshQuality summarize(const TriangleQuality& q) {
  const std::size_t n = q.sliverness.size();
  if (n == 0 || q.rho.size() != n || q.log_size.size() != n)
    throw std::invalid_argument("summarize: empty or inconsistent per-triangle quality");
  double s2 = 0, r = 0, e = 0;
  for (std::size_t t = 0; t < n; ++t) {
    s2 += q.sliverness[t] * q.sliverness[t];
    r += q.rho[t];
    e += q.log_size[t];
  }
  const double mean_e = e / n;
  double dev = 0;
  for (double et : q.log_size) dev += std::fabs(et - mean_e);
  MeshQuality m{std::sqrt(s2 / n), r / n, std::exp(dev / n)};
  if (!std::isfinite(m.S) || !std::isfinite(m.rho) || !std::isfinite(m.sigma))
    throw std::invalid_argument("summarize: non-finite per-triangle quality");
  return m;
}

MeshQuality mesh_quality(const TriangleMesh& mesh, std::span<const Sym2> vertex_metric) {
  return summarize(triangle_quality(mesh, vertex_metric));
}

std::vector<double> metric_edge_lengths(const TriangleMesh& mesh, const EdgeTable& edges,
                                        std::span<const Sym2> vertex_metric) {
  check_vertex_metrics(mesh, vertex_metric, "metric_edge_lengths");
  std::vector<double> out(edges.edges.size());
  const int nv = static_cast<int>(mesh.num_vertices());
  for_each_chunk(edges.edges.size(), [&](std::size_t b, std::size_t end) {
    for (std::size_t e = b; e < end; ++e) {
      const auto [i, j] = edges.edges[e];
      if (i < 0 || j < 0 || i >= nv || j >= nv)
        throw std::invalid_argument("metric_edge_lengths: edge " + std::to_string(e) + " refers to a missing vertex");
      const Vec2 p = mesh.vertices[i], q = mesh.vertices[j];
      out[e] = 0.5 * (metric_length(p, q, vertex_metric[i]) + metric_length(p, q, vertex_metric[j]));
    }
  });
  return out;
}

}  // namespace anisometric
