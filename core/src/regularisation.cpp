#include "anisometric/regularisation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/metric_algebra.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/parallel.hpp"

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

// The mesh as the propagation reads it: per vertex, its neighbours with the edge vector
// (to the neighbour) and Euclidean length, in compressed rows.
struct Graph {
  struct Neighbour {
    int j;
    double length;
  };
  std::vector<int> start;  // neighbours of v: items[start[v] .. start[v+1])
  std::vector<Neighbour> items;
  std::vector<Vec2> vectors;  // items' edge vectors (apart: only the grading reads them)
  int begin(int v) const { return start[v]; }
  int end(int v) const { return start[v + 1]; }

  // from an edge table (rows in edge order, as vertex_edges)
  Graph(const TriangleMesh& mesh, const EdgeTable& edges) {
    const std::size_t nv = mesh.num_vertices();
    start.assign(nv + 1, 0);
    for (const auto& e : edges.edges) ++start[e[0] + 1], ++start[e[1] + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    items.resize(static_cast<std::size_t>(start[nv]));
    std::vector<int> fill(start.begin(), start.end() - 1);
    vectors.resize(items.size());
    for (const auto& e : edges.edges) {
      set(mesh, fill[e[0]]++, e[0], e[1]);
      set(mesh, fill[e[1]]++, e[1], e[0]);
    }
  }

  // straight from the triangles, without an edge table (whose map costs more than a
  // regularisation): each vertex's neighbour list with duplicates, then sorted and unique
  explicit Graph(const TriangleMesh& mesh) {
    const std::size_t nv = mesh.num_vertices();
    std::vector<int> count(nv + 1, 0);
    for (const auto& t : mesh.triangles)
      for (int k : t) count[k + 1] += 2;
    for (std::size_t v = 0; v < nv; ++v) count[v + 1] += count[v];
    std::vector<int> raw(static_cast<std::size_t>(count[nv]));
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const int v = t[k];
        raw[fill[v]++] = t[(k + 1) % 3];
        raw[fill[v]++] = t[(k + 2) % 3];
      }
    start.assign(nv + 1, 0);
    int n = 0;
    for (std::size_t v = 0; v < nv; ++v) {  // sort and dedupe in place: raw[..n) is the result
      const auto first = raw.begin() + count[v], last = raw.begin() + count[v + 1];
      std::sort(first, last);
      for (auto it = first; it != last; ++it)
        if ((it == first || *it != *(it - 1)) && *it != static_cast<int>(v)) raw[n++] = *it;
      start[v + 1] = n;
    }
    items.resize(static_cast<std::size_t>(n));
    vectors.resize(items.size());
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = start[v]; k < start[v + 1]; ++k) set(mesh, k, static_cast<int>(v), raw[k]);
  }

  void set(const TriangleMesh& mesh, int k, int i, int j) {
    const Vec2 e = diff(mesh.vertices[i], mesh.vertices[j]);
    items[k] = {j, std::sqrt(e.x * e.x + e.y * e.y)};
    vectors[k] = e;
  }
};

// Quasi-acute bound: from H_i = Q diag(l) Q^T, the constraint on a neighbour at distance
// |e| is (H_i^(-1/2) + L |e| Id)^(-2) = Q diag((l^(-1/2) + L |e|)^(-2)) Q^T: one
// eigen-decomposition per visited vertex, none per edge.
struct SizeBound {
  double lipschitz;
  struct Source {
    double s1, s2, cs, sn;  // sizes l^(-1/2) and the eigenvector of s1
  };
  Source prepare(const Sym2& h) const {
    const Eigen2 e = eigen_fast(h);
    return {1 / std::sqrt(e.l1), 1 / std::sqrt(e.l2), e.cs, e.sn};
  }
  Sym2 bound(const Source& s, const Graph& g, int k) const {
    const double t = lipschitz * g.items[k].length, u1 = 1 / (s.s1 + t), u2 = 1 / (s.s2 + t);
    return from_eigen(u1 * u1, u2 * u2, s.cs, s.sn);
  }
};

// Grading: exp(-2 grading l_i) H_i, with l_i the edge's length in H_i.
struct Grading {
  double grading;
  using Source = Sym2;
  Source prepare(const Sym2& h) const { return h; }
  Sym2 bound(const Source& h, const Graph& g, int k) const {
    return std::exp(-2 * grading * std::sqrt(h.quad(g.vectors[k]))) * h;
  }
};

// Work-list propagation to the fixed point: visiting i imposes `constraint.bound` on every
// neighbour j and refines H_j by intersection where it is not met already (tested without
// an eigen-decomposition: most edges are); a refined vertex is queued again (FIFO).
template <class Constraint>
RegularisationReport propagate(const Graph& g, std::vector<Sym2>& metric, int max_sweeps, const Constraint& constraint) {
  const std::size_t nv = metric.size();
  RegularisationReport report;
  // FIFO ring: a vertex is at most once in it, so nv slots suffice
  std::vector<std::uint8_t> queued(nv, 1);
  std::vector<int> ring(std::max<std::size_t>(nv, 1));
  for (std::size_t v = 0; v < nv; ++v) ring[v] = static_cast<int>(v);
  std::size_t head = 0, size = nv;
  const std::size_t budget = static_cast<std::size_t>(max_sweeps) * std::max<std::size_t>(nv, 1);
  std::size_t processed = 0;
  while (size > 0) {
    if (++processed > budget) {
      report.converged = false;
      break;
    }
    const int i = ring[head];
    head = head + 1 == nv ? 0 : head + 1;
    --size;
    queued[i] = 0;
    const typename Constraint::Source src = constraint.prepare(metric[i]);
    for (int k = g.begin(i); k < g.end(i); ++k) {
      const int j = g.items[k].j;
      const Sym2 bound = constraint.bound(src, g, k);
      if (dominates(metric[j], bound)) continue;  // met (to rounding): intersect would return H_j
      const Sym2 updated = intersect(metric[j], bound);
      const Sym2 change = updated - metric[j];
      const double scale = metric[j].trace();
      if (std::fabs(change.a) + std::fabs(change.b) + std::fabs(change.c) <= 1e-12 * scale) continue;
      metric[j] = updated;
      ++report.updates;
      if (!queued[j]) {
        queued[j] = 1;
        const std::size_t tail = head + size;
        ring[tail >= nv ? tail - nv : tail] = j;
        ++size;
      }
    }
  }
  report.sweeps = static_cast<int>((processed + nv - 1) / std::max<std::size_t>(nv, 1));
  return report;
}

}  // namespace

RegularisationReport grade_metric(const TriangleMesh& mesh, const EdgeTable& edges, std::vector<Sym2>& metric,
                                  double grading, int max_sweeps) {
  check_input(mesh, metric, grading, "grading");
  return propagate(Graph(mesh, edges), metric, max_sweeps, Grading{grading});
}

RegularisationReport bound_size_variation(const TriangleMesh& mesh, const EdgeTable& edges,
                                          std::vector<Sym2>& metric, double lipschitz, int max_sweeps) {
  check_input(mesh, metric, lipschitz, "size variation");
  return propagate(Graph(mesh, edges), metric, max_sweeps, SizeBound{lipschitz});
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
                                       const RegularisationOptions& options, const RescaleTarget& rescale) {
  RegularisationReport total;
  if (options.grading <= 0 && options.lipschitz <= 0) return total;
  const Graph graph(mesh);
  auto regularise = [&](std::vector<Sym2>& h) {
    auto accumulate = [&](const RegularisationReport& r) {
      total.sweeps += r.sweeps;
      total.updates += r.updates;
      total.converged = total.converged && r.converged;
    };
    if (options.grading > 0) {
      check_input(mesh, h, options.grading, "grading");
      accumulate(propagate(graph, h, 200, Grading{options.grading}));
    }
    if (options.lipschitz > 0) {
      check_input(mesh, h, options.lipschitz, "size variation");
      accumulate(propagate(graph, h, 200, SizeBound{options.lipschitz}));
    }
    ++total.evaluations;
  };
  if (rescale.triangles <= 0) {
    regularise(metric);
    return total;
  }
  // The scale. Neither bound is scale invariant: R_L(c H) = c R_(L sqrt c)(H) exactly, visit
  // for visit (for the grading: constant g sqrt c), so rescaling a regularised field to the
  // count breaks the bound again. Rounds of regularise-then-rescale, X <- c R(X), are a
  // fixed-point iteration on the scale (200k-triangle H1-P1 grid: factors 0.83, 0.964,
  // 0.993, 0.9985, 0.9997, 5 rounds and 19 sweeps). The same rounds, warm started the same
  // way (the previous result, scaled), but with each round's factor from a secant in
  // (log c, log count(R)) instead: the first round's factor is the plain rescaling's, the
  // following are secant steps to count(R(c X)) = target, so the rounds' path (and result)
  // is the old one to rounding where it converged, in 3 rounds instead of 5-8.
  const double target = rescale.triangles;
  const double lmin = 1 / (rescale.hmax * rescale.hmax), lmax = 1 / (rescale.hmin * rescale.hmin);
  std::vector<double> weight(metric.size(), 0.0);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    for (int k : mesh.triangles[t]) weight[k] += mesh.area(t) / 3;
  std::vector<Sym2>& h = metric;
  // x = log of the scale applied to the input so far (the input itself: rescale_to_target's)
  double x = 0, prev_x = NAN, prev_y = NAN;
  double below_x = NAN, below_y = NAN, above_x = NAN, above_y = NAN;  // bracket: y < 0 < y
  constexpr double tolerance = 1e-3;  // on log(count / target), as the rounds' 1e-3 on the factor
  for (int round = 0; round < std::max(options.rounds, 1); ++round) {
    regularise(h);
    double count = 0;
    for (std::size_t v = 0; v < h.size(); ++v) count += weight[v] * std::sqrt(h[v].det());
    const double y = std::log(4 / std::sqrt(3.0) * count / target);
    if (!std::isfinite(y) || std::fabs(y) <= tolerance) break;
    if (y > 0 && (std::isnan(above_x) || x < above_x)) above_x = x, above_y = y;
    if (y < 0 && (std::isnan(below_x) || x > below_x)) below_x = x, below_y = y;
    double next;
    if (std::isnan(prev_x) || x == prev_x) {
      // the plain rescaling (as the first of the rounds; clamps included)
      next = x + std::log(rescale_to_target(mesh, h, target, rescale.hmin, rescale.hmax));
    } else {
      next = x - y / std::clamp((y - prev_y) / (x - prev_x), 0.05, 2.0);  // secant
      if (!std::isnan(above_x) && !std::isnan(below_x) && !(next > below_x && next < above_x))
        next = below_x + std::clamp(-below_y / (above_y - below_y), 0.05, 0.95) * (above_x - below_x);
      const double k = std::exp(next - x);
      for_each_chunk(h.size(), [&](std::size_t b, std::size_t end) {  // per vertex: same bits on any thread count
        for (std::size_t v = b; v < end; ++v) {
          const Eigen2 e = eigen_fast(h[v]);
          h[v] = from_eigen(std::clamp(k * e.l1, lmin, lmax), std::clamp(k * e.l2, lmin, lmax), e.cs, e.sn);
        }
      });
    }
    if (!std::isfinite(next)) break;  // the clamps saturate
    prev_x = x, prev_y = y;
    x = next;
  }
  rescale_to_target(mesh, metric, target, rescale.hmin, rescale.hmax);
  return total;
}

namespace {

std::vector<double> largest_neighbour(const EdgeTable& edges, std::span<const double> density) {
  std::vector<double> largest(density.size(), 0.0);
  for (const auto& e : edges.edges) {
    const auto i = static_cast<std::size_t>(e[0]), j = static_cast<std::size_t>(e[1]);
    largest[i] = std::max(largest[i], density[j]);
    largest[j] = std::max(largest[j], density[i]);
  }
  return largest;
}

void check_peak_input(const EdgeTable& edges, std::size_t n, double ratio) {
  if (!(ratio >= 1) || !std::isfinite(ratio)) throw std::invalid_argument(fmt::format("peak ratio must be >= 1, got {}", ratio));
  if (edges.vertex_on_boundary.size() != n) throw std::invalid_argument("isolated peaks: value count differs from vertex count");
}

}  // namespace

std::vector<int> isolated_peaks(const EdgeTable& edges, std::span<const double> density, double ratio) {
  check_peak_input(edges, density.size(), ratio);
  const std::vector<double> largest = largest_neighbour(edges, density);
  std::vector<int> peaks;
  for (std::size_t v = 0; v < density.size(); ++v)
    if (largest[v] > 0 && density[v] > ratio * largest[v]) peaks.push_back(static_cast<int>(v));
  return peaks;
}

std::size_t limit_isolated_peaks(const EdgeTable& edges, std::vector<Sym2>& metric, double ratio) {
  check_peak_input(edges, metric.size(), ratio);
  std::vector<double> density(metric.size());
  for (std::size_t v = 0; v < metric.size(); ++v) density[v] = std::sqrt(std::fmax(metric[v].det(), 0.0));
  const std::vector<double> largest = largest_neighbour(edges, density);
  const std::vector<int> peaks = isolated_peaks(edges, density, ratio);
  for (int i : peaks) {
    const auto v = static_cast<std::size_t>(i);
    metric[v] = (ratio * largest[v] / density[v]) * metric[v];  // sqrt(det(s H)) = s sqrt(det H)
  }
  return peaks.size();
}

}  // namespace anisometric
