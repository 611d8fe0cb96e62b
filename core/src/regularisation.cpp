#include "anisometric/regularisation.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/metric_algebra.hpp"
#include "anisometric/metric_field.hpp"

namespace anisometric {

namespace {

void check_input(const TriangleMesh& mesh, const std::vector<Sym2>& metric, double strength, const char* what) {
  if (metric.size() != mesh.num_vertices())
    throw std::invalid_argument(fmt::format("{}: metric has {} entries, mesh {} vertices", what, metric.size(),
                                            mesh.num_vertices()));
  if (!(strength > 0) || !std::isfinite(strength))
    throw std::invalid_argument(fmt::format("{}: strength must be positive, got {}", what, strength));
  for (std::size_t v = 0; v < metric.size(); ++v) {
    const Sym2& h = metric[v];
    if (!h.finite() || !(h.a > 0) || !(h.det() > 0))
      throw std::invalid_argument(fmt::format("{}: metric at vertex {} is not finite SPD", what, v));
  }
}

Vec2 diff(Vec2 p, Vec2 q) { return {q.x - p.x, q.y - p.y}; }

// Work-list propagation: `propagate(from, to, edge_vector)` returns the constraint that
// `to` must dominate. Updates `to` by intersection when the constraint is not met.
template <class Constraint>
RegularisationReport propagate(const TriangleMesh& mesh, const EdgeTable& edges, std::vector<Sym2>& metric,
                               int max_sweeps, Constraint constraint) {
  const std::size_t nv = mesh.num_vertices();
  const VertexEdges adj = vertex_edges(edges, nv);
  RegularisationReport report;
  std::vector<std::uint8_t> queued(nv, 1);
  std::deque<int> work;
  for (std::size_t v = 0; v < nv; ++v) work.push_back(static_cast<int>(v));
  const std::size_t budget = static_cast<std::size_t>(max_sweeps) * std::max<std::size_t>(nv, 1);
  std::size_t processed = 0;
  while (!work.empty()) {
    if (++processed > budget) {
      report.converged = false;
      break;
    }
    const int i = work.front();
    work.pop_front();
    queued[i] = 0;
    for (int edge : adj.row(i)) {
      const auto& e = edges.edges[edge];
      const int j = e[0] == i ? e[1] : e[0];
      const Sym2 bound = constraint(metric[i], diff(mesh.vertices[i], mesh.vertices[j]));
      // Is metric[j] >= bound already (to rounding)? lambda_min(H_j^-1/2 bound H_j^-1/2) <= 1
      const Sym2 updated = intersect(metric[j], bound);
      const Sym2 change = updated - metric[j];
      const double scale = metric[j].trace();
      if (std::fabs(change.a) + std::fabs(change.b) + std::fabs(change.c) <= 1e-12 * scale) continue;
      metric[j] = updated;
      ++report.updates;
      if (!queued[j]) queued[j] = 1, work.push_back(j);
    }
  }
  report.sweeps = static_cast<int>((processed + nv - 1) / std::max<std::size_t>(nv, 1));
  return report;
}

}  // namespace

RegularisationReport grade_metric(const TriangleMesh& mesh, const EdgeTable& edges, std::vector<Sym2>& metric,
                                  double grading, int max_sweeps) {
  check_input(mesh, metric, grading, "grading");
  return propagate(mesh, edges, metric, max_sweeps, [grading](const Sym2& hi, Vec2 e) {
    const double length = std::sqrt(hi.quad(e));  // l_i
    return std::exp(-2 * grading * length) * hi;
  });
}

RegularisationReport bound_size_variation(const TriangleMesh& mesh, const EdgeTable& edges,
                                          std::vector<Sym2>& metric, double lipschitz, int max_sweeps) {
  check_input(mesh, metric, lipschitz, "size variation");
  return propagate(mesh, edges, metric, max_sweeps, [lipschitz](const Sym2& hi, Vec2 e) {
    const double step = lipschitz * std::hypot(e.x, e.y);
    return inverse_square(inverse_sqrt(hi) + Sym2::identity(step));
  });
}

double grading_violation(const TriangleMesh& mesh, const EdgeTable& edges, std::span<const Sym2> metric,
                         double grading) {
  double worst = 0;
  for (const auto& e : edges.edges) {
    const Vec2 d = diff(mesh.vertices[e[0]], mesh.vertices[e[1]]);
    const double l = std::max(std::sqrt(metric[e[0]].quad(d)), std::sqrt(metric[e[1]].quad(d)));
    worst = std::max(worst, log_distance(metric[e[0]], metric[e[1]]) / (grading * l));
  }
  return worst;
}

double size_variation_violation(const TriangleMesh& mesh, const EdgeTable& edges, std::span<const Sym2> metric,
                                double lipschitz) {
  double worst = 0;
  for (const auto& e : edges.edges) {
    const Vec2 d = diff(mesh.vertices[e[0]], mesh.vertices[e[1]]);
    worst = std::max(worst, size_distance(metric[e[0]], metric[e[1]]) / (lipschitz * std::hypot(d.x, d.y)));
  }
  return worst;
}

RegularisationReport regularise_metric(const TriangleMesh& mesh, std::vector<Sym2>& metric,
                                       const RegularisationOptions& options) {
  RegularisationReport total;
  if (options.grading <= 0 && options.lipschitz <= 0) return total;
  const EdgeTable edges = build_edges(mesh);
  for (int round = 0; round < std::max(options.rounds, 1); ++round) {
    auto accumulate = [&](const RegularisationReport& r) {
      total.sweeps += r.sweeps;
      total.updates += r.updates;
      total.converged = total.converged && r.converged;
    };
    if (options.grading > 0) accumulate(grade_metric(mesh, edges, metric, options.grading));
    if (options.lipschitz > 0) accumulate(bound_size_variation(mesh, edges, metric, options.lipschitz));
    if (options.target_triangles <= 0) break;
    const double factor = rescale_to_target(mesh, metric, options.target_triangles, options.hmin, options.hmax);
    if (std::fabs(factor - 1) < 1e-3) break;
  }
  return total;
}

}  // namespace anisometric
