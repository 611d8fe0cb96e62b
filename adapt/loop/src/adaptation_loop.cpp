// The adaptation loop; see adaptation_loop.hpp.
#include "anisometric/adapt/loop/adaptation_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/recovery.hpp"
#include "anisometric/regularised_metric_field.hpp"
#include "anisometric/stopwatch.hpp"

namespace anisometric {

namespace {


// Linear interpolation of vertex data from a mesh at arbitrary points (bucket grid search).
class PointLocator {
 public:
  explicit PointLocator(const TriangleMesh& m) : mesh_(m) {
    x0_ = y0_ = INFINITY;
    double x1 = -INFINITY, y1 = -INFINITY;
    for (Vec2 p : m.vertices) x0_ = std::min(x0_, p.x), y0_ = std::min(y0_, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(m.num_triangles()) / 2)));
    dx_ = std::max(x1 - x0_, 1e-300) / n_, dy_ = std::max(y1 - y0_, 1e-300) / n_;
    cells_.resize(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_));
    for (std::size_t t = 0; t < m.num_triangles(); ++t) {
      double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
      for (int v : m.triangles[t]) {
        const Vec2 p = m.vertices[static_cast<std::size_t>(v)];
        a = std::min(a, p.x), b = std::max(b, p.x), c = std::min(c, p.y), d = std::max(d, p.y);
      }
      for (int i = cx(a); i <= cx(b); ++i)
        for (int j = cy(c); j <= cy(d); ++j) cells_[cell(i, j)].push_back(static_cast<int>(t));
    }
  }
  // Triangle and barycentric coordinates of the closest match (inside, or least outside).
  std::pair<int, std::array<double, 3>> locate(Vec2 p) const {
    int best = -1;
    double best_out = INFINITY;
    std::array<double, 3> best_l{};
    for (int ring = 0; ring <= n_ && best_out > 0; ++ring) {
      for (int i = cx(p.x) - ring; i <= cx(p.x) + ring; ++i)
        for (int j = cy(p.y) - ring; j <= cy(p.y) + ring; ++j) {
          if (i < 0 || j < 0 || i >= n_ || j >= n_) continue;
          if (std::max(std::abs(i - cx(p.x)), std::abs(j - cy(p.y))) != ring) continue;
          for (int t : cells_[cell(i, j)]) {
            const auto l = barycentric(static_cast<std::size_t>(t), p);
            const double out = -std::min({l[0], l[1], l[2], 0.0});
            if (out < best_out) best_out = out, best = t, best_l = l;
          }
        }
      if (best >= 0 && ring >= 1) break;  // a near-miss at the boundary: good enough
    }
    for (double& l : best_l) l = std::max(l, 0.0);
    const double s = best_l[0] + best_l[1] + best_l[2];
    for (double& l : best_l) l /= s;
    return {best, best_l};
  }

 private:
  int cx(double x) const { return std::clamp(static_cast<int>((x - x0_) / dx_), 0, n_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - y0_) / dy_), 0, n_ - 1); }
  std::size_t cell(int i, int j) const { return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j); }
  std::array<double, 3> barycentric(std::size_t t, Vec2 p) const {
    const auto& tri = mesh_.triangles[t];
    const Vec2 a = mesh_.vertices[static_cast<std::size_t>(tri[0])], b = mesh_.vertices[static_cast<std::size_t>(tri[1])],
               c = mesh_.vertices[static_cast<std::size_t>(tri[2])];
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    const double l1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
    const double l2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
    return {1 - l1 - l2, l1, l2};
  }
  const TriangleMesh& mesh_;
  double x0_, y0_, dx_, dy_;
  int n_;
  std::vector<std::vector<int>> cells_;
};

// Interpolate per-vertex data with `width` values per vertex from `from` to the vertices of `to`.
std::vector<double> transfer(const TriangleMesh& from, const std::vector<double>& data, int width, const TriangleMesh& to) {
  PointLocator loc(from);
  std::vector<double> out(to.num_vertices() * static_cast<std::size_t>(width));
  for (std::size_t v = 0; v < to.num_vertices(); ++v) {
    const auto [t, l] = loc.locate(to.vertices[v]);
    if (t < 0) throw std::runtime_error("transfer: a new vertex lies outside the old mesh");
    const auto& tri = from.triangles[static_cast<std::size_t>(t)];
    for (int k = 0; k < width; ++k) {
      double s = 0;
      for (int i = 0; i < 3; ++i) s += l[static_cast<std::size_t>(i)] * data[static_cast<std::size_t>(tri[static_cast<std::size_t>(i)]) * static_cast<std::size_t>(width) + static_cast<std::size_t>(k)];
      out[v * static_cast<std::size_t>(width) + static_cast<std::size_t>(k)] = s;
    }
  }
  return out;
}

double own_error(const InterpolationErrors& e, const MetricSpec& s) {
  if (s.norm == Norm::Lp) return s.degree == 1 ? e.L2_P1 : s.degree == 2 ? e.L2_P2 : e.L2_P3;
  return s.degree == 1 ? e.H1_P1 : s.degree == 2 ? e.H1_P2 : e.H1_P3;
}

// Derivatives of order m from the nodal values of a Lagrange function of degree 1..3.
DerivativeField recover_from(const TriangleMesh& mesh, const FeFunction& u, int order) {
  if (u.degree == 1) return recover_derivatives_p1(mesh, u.vertex_values, order);
  const EdgeTable edges = build_edges(mesh);
  if (u.degree == 2) return recover_derivatives_p2(mesh, edges, u.vertex_values, u.edge_values, order);
  return recover_derivatives_p3(mesh, edges, u.vertex_values, u.edge_values, u.cell_values, order);
}

// Exact derivatives come from Taylor jets of order <= 3 (jet.hpp); the fourth derivatives of
// P3 metrics are recovered from the P3 interpolant instead (exact for quartics).
constexpr int kLargestExactOrder = 3;

}  // namespace

std::vector<double> transfer_vertex_data(const TriangleMesh& from, const std::vector<double>& data, int width,
                                         const TriangleMesh& to) {
  if (width < 1 || data.size() != from.num_vertices() * static_cast<std::size_t>(width))
    throw std::invalid_argument(fmt::format("transfer: {} values for {} vertices x {} per vertex", data.size(),
                                            from.num_vertices(), width));
  return transfer(from, data, width, to);
}

std::vector<double> sample_values(const TriangleMesh& mesh, const SmoothFunction& f) {
  std::vector<double> v(mesh.num_vertices());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = f.value(mesh.vertices[i].x, mesh.vertices[i].y);
    if (!std::isfinite(v[i]))
      throw std::domain_error(fmt::format("the function is not finite at ({}, {})", mesh.vertices[i].x, mesh.vertices[i].y));
  }
  return v;
}

TriangleMesh refine_uniformly(const TriangleMesh& mesh, int levels) {
  TriangleMesh m = mesh;
  for (int l = 0; l < levels; ++l) {
    const EdgeTable e = build_edges(m);
    TriangleMesh r;
    r.vertices = m.vertices;
    const int nv = static_cast<int>(m.num_vertices());
    for (const auto& ed : e.edges) {
      const Vec2 a = m.vertices[static_cast<std::size_t>(ed[0])], b = m.vertices[static_cast<std::size_t>(ed[1])];
      r.vertices.push_back({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
    }
    r.triangles.reserve(4 * m.num_triangles());
    for (std::size_t t = 0; t < m.num_triangles(); ++t) {
      const auto& v = m.triangles[t];
      const auto& te = e.triangle_edges[t];  // edge k opposite vertex k
      const int m0 = nv + te[0], m1 = nv + te[1], m2 = nv + te[2];
      r.triangles.push_back({v[0], m2, m1});
      r.triangles.push_back({m2, v[1], m0});
      r.triangles.push_back({m1, m0, v[2]});
      r.triangles.push_back({m0, m1, m2});
    }
    m = std::move(r);
  }
  return m;
}

TriangleMesh initial_background(const Domain& domain, double target, int resolution) {
  const BoundingBox& b = domain.bounds();
  int n = resolution > 0 ? resolution : std::clamp(static_cast<int>(std::lround(2.5 * std::sqrt(target))), 60, 400);
  const double w = b.width(), h = b.height();
  const int nx = w >= h ? n : std::max(4, static_cast<int>(std::lround(n * w / h)));
  const int ny = h >= w ? n : std::max(4, static_cast<int>(std::lround(n * h / w)));
  // a hair larger than the box, so that every domain point is strictly inside
  const double ex = 1e-9 * w, ey = 1e-9 * h;
  return structured_rectangle(b.x0 - ex, b.x1 + ex, b.y0 - ey, b.y1 + ey, nx, ny);
}

namespace {

struct Sampled {
  std::vector<double> values;  // P1 nodal values (empty if unknown)
  DerivativeField derivatives;
};

Sampled derivatives_on(const TriangleMesh& mesh, const AdaptProblem& problem, const AdaptOptions& options) {
  const int order = options.metric.spec.order(), degree = options.metric.spec.degree;
  Sampled s;
  if (problem.solve) {
    const FeFunction u = problem.solve(mesh, degree);
    s.values = u.vertex_values;
    s.derivatives = recover_from(mesh, u, order);
    return s;
  }
  if (!problem.exact) throw std::invalid_argument("adaptation: no function, solver or field to adapt to");
  s.values = sample_values(mesh, *problem.exact);
  if (options.source == DerivativeSource::Exact && order <= kLargestExactOrder) {
    s.derivatives = sample_derivatives(mesh, *problem.exact, order);
  } else if (degree == 1) {
    s.derivatives = recover_derivatives_p1(mesh, s.values, order);
  } else {
    s.derivatives = recover_from(mesh, interpolate(mesh, build_edges(mesh), *problem.exact, degree), order);
  }
  return s;
}

// BAMG fails ("area of Triangle < 0") on extremely anisotropic metrics, e.g. tanh(1e6 x) at
// 500 triangles. After a failure the run goes on with the metric of --alpha 1000 (anisotropy
// cond <= 1e6; measured: that case then meets its count), and the pass says so.
constexpr double kFallbackAlpha = 1000;

}  // namespace

AdaptResult run_adaptation(const AdaptProblem& problem, const AdaptOptions& options, Remesher& remesher,
                           const PassObserver& observer) {
  options.metric.validate();
  if (options.iterations < 1) throw std::invalid_argument("iterations must be >= 1");
  if (!(options.metric.target_triangles >= 2)) throw std::invalid_argument("target must be at least 2 triangles");
  if (!(options.target_tolerance > 0)) throw std::invalid_argument("target tolerance must be positive");
  if (!(options.grading >= 0) || !std::isfinite(options.grading))
    throw std::invalid_argument(fmt::format("grading must be >= 0 (0 = off), got {}", options.grading));
  if (!(options.lipschitz >= 0) || !std::isfinite(options.lipschitz))
    throw std::invalid_argument(fmt::format("lipschitz must be >= 0 (0 = off), got {}", options.lipschitz));
  const bool regularise = options.grading > 0 || options.lipschitz > 0;
  const bool from_field = problem.input_mesh.has_value();
  const int iterations = from_field ? 1 : options.iterations;
  const double target = options.metric.target_triangles;
  const MetricSpec& spec = options.metric.spec;

  AdaptResult result;
  TriangleMesh current;
  Sampled data;
  StageSeconds carried;  // work on the starting mesh, charged to pass 1
  {
    auto t0 = Clock::now();
    if (from_field) {
      current = *problem.input_mesh;
      if (problem.input_field.size() != current.num_vertices())
        throw std::invalid_argument(fmt::format("the field has {} values for {} vertices", problem.input_field.size(),
                                                current.num_vertices()));
      for (double v : problem.input_field)
        if (!std::isfinite(v)) throw std::invalid_argument("the field has non-finite values");
      data.values = problem.input_field;
      data.derivatives = recover_derivatives_p1(current, data.values, spec.order());
    } else {
      current = initial_background(problem.domain, target, options.initial_resolution);
      data = derivatives_on(current, problem, options);
    }
    carried.derivatives = since(t0);
  }
  double correction = 1;  // realised / requested triangles, measured on the previous remeshing
  double previous_own = NAN;
  std::size_t previous_count = 0;
  bool force_last = false;
  std::optional<MetricFieldResult> cached;
  bool capped = false;  // the remesher failed once: the anisotropy is capped from then on

  for (int k = 1; k <= iterations; ++k) {
    PassResult pass;
    pass.index = k;
    pass.seconds = carried;
    carried = {};
    const bool last = k == iterations || force_last;
    MetricOptions mo = options.metric;
    if (capped) mo.spec.alpha = kFallbackAlpha, cached.reset();
    TriangleMesh mesh;
    // (request, realised) of this pass' remeshings: the next request solves log N = a + b log r
    // by the secant through the last two (the count is not exactly proportional to the
    // request: gradation and clamps add triangles), or by the ratio after one remeshing.
    std::vector<std::pair<double, double>> tries;
    double request = target / correction;
    TriangleMesh best_mesh;
    double best_miss = INFINITY;
    for (int attempt = 0;; ++attempt) {
      auto t0 = Clock::now();
      mo.target_triangles = request;
      // the metric on `current` was already built at the end of the previous pass
      MetricFieldResult field = attempt == 0 && cached ? std::move(*cached) : build_metric_field(current, data.derivatives, mo);
      cached.reset();
      pass.seconds.metric += since(t0);
      if (regularise) {
        // graded / quasi-acute (thesis Part III) on the background, then back to the request,
        // so the count correction below keeps working on the regularised field
        t0 = Clock::now();
        const RegularisationReport rep =
            regularise_metric_field(current, field, mo, {options.grading, options.lipschitz, options.regularisation_rounds});
        pass.seconds.regularise += since(t0);
        if (std::getenv("ANISOMETRIC_TIMING"))
          std::fprintf(stderr, "regularise: %zu vertices, %d sweeps, %zu updates, %.3f s\n", current.num_vertices(), rep.sweeps,
                       rep.updates, since(t0));
      }
      t0 = Clock::now();
      try {
        mesh = remesher.remesh(problem.domain, current, field.metric);
      } catch (const std::invalid_argument&) {
        throw;
      } catch (const std::runtime_error& e) {
        if (capped || (mo.spec.alpha > 0 && mo.spec.alpha <= kFallbackAlpha))
          throw std::runtime_error(pass.remesh_note.empty() ? e.what() : pass.remesh_note + "; then: " + e.what());
        capped = true;
        mo.spec.alpha = kFallbackAlpha;
        pass.remesh_note = fmt::format("{}; remeshing with the metric of --alpha {:g} (anisotropy cond <= {:g}) from now on",
                                       e.what(), kFallbackAlpha, kFallbackAlpha * kFallbackAlpha);
        continue;
      }
      pass.seconds.remesh += since(t0);
      pass.remesh_timings = remesher.last_timings();
      pass.remeshings = attempt + 1;
      const double n = static_cast<double>(mesh.num_triangles());
      const double predicted = field.predicted_triangles > 0 ? field.predicted_triangles : request;
      tries.emplace_back(predicted, n);
      correction = std::clamp(n / predicted, 0.02, 50.0);
      const double miss = std::fabs(n / target - 1);
      if (miss < best_miss) {
        best_miss = miss;
        best_mesh = mesh;
        pass.requested = predicted;
        pass.predicted_on_background = field.predicted_triangles;
      }
      if (!last || miss <= options.target_tolerance || attempt >= options.max_count_retries) break;
      double next = target / correction;
      if (tries.size() >= 2) {
        const auto [r1, n1] = tries[tries.size() - 2];
        const auto [r2, n2] = tries.back();
        const double b = (std::log(n2) - std::log(n1)) / (std::log(r2) - std::log(r1));
        if (std::isfinite(b) && b > 0.2 && b < 5) next = r2 * std::pow(target / n2, 1 / b);
      }
      request = std::clamp(next, predicted / 4, predicted * 4);
    }
    mesh = std::move(best_mesh);
    // only the final mesh is optimised: earlier ones merely carry the metric to the next pass
    // (PDE cases: never with the exact solution, which the solver's mesh must not see)
    // Without the exact function (PDE cases, a user's field) the optimiser may use the local
    // models of the derivatives of `current`, interpolated to the new vertices.
    const bool exact_objective = problem.exact && !problem.solve;
    // (the optimiser's local error models are those of P1/P2 elements)
    if (last && spec.degree <= 2 && (options.optimize_edges || options.relocate_vertices) &&
        (exact_objective || options.optimize_from_derivatives)) {
      const auto t1 = Clock::now();
      EdgeSwapOptions eo;
      if (!options.optimize_edges) eo.max_sweeps = 0;  // vertex moves only
      eo.degree = spec.degree;
      eo.gradient = spec.norm == Norm::W1p;
      eo.p = spec.p;
      MeshOptimizationReport rep;
      if (exact_objective) {
        rep = optimize_mesh(mesh, *problem.exact, eo, options.relocate_vertices, options.sliverness_weight);
      } else {
        DerivativeField model;
        model.order = spec.order();
        model.values = transfer(current, data.derivatives.values, spec.order() + 1, mesh);
        rep = optimize_mesh(mesh, model, eo, options.relocate_vertices, options.sliverness_weight);
      }
      pass.edge_swaps = rep.swaps;
      pass.vertex_moves = rep.moves;
      pass.swap_seconds = since(t1);
      pass.seconds.remesh += pass.swap_seconds;
    }
    pass.triangles = mesh.num_triangles();
    pass.vertices = mesh.num_vertices();

    // derivatives and metric on the new mesh: for the measures, the output and the next pass
    auto t0 = Clock::now();
    if (from_field) {
      const std::size_t w = static_cast<std::size_t>(spec.order() + 1);
      pass.field = transfer(current, data.values, 1, mesh);
      pass.derivatives.order = spec.order();
      pass.derivatives.values = transfer(current, data.derivatives.values, static_cast<int>(w), mesh);
    } else {
      Sampled next = derivatives_on(mesh, problem, options);
      pass.field = std::move(next.values);
      pass.derivatives = std::move(next.derivatives);
    }
    pass.seconds.derivatives += since(t0);
    t0 = Clock::now();
    mo.target_triangles = target / correction;
    cached = build_metric_field(mesh, pass.derivatives, mo);
    pass.metric = cached->metric;
    pass.seconds.metric += since(t0);

    t0 = Clock::now();
    pass.triangle_quality = triangle_quality(mesh, pass.metric);
    pass.quality = summarize(pass.triangle_quality);
    if (options.compute_errors && problem.exact) {
      const EdgeTable edges = build_edges(mesh);
      const SmoothFunction& f = *problem.exact;
      // the four errors of the thesis' table (and the P3 pair for degree 3) in one pass over
      // the quadrature points
      const FeFunction i1 = interpolate(mesh, edges, f, 1), i2 = interpolate(mesh, edges, f, 2);
      const FeFunction i3 = spec.degree == 3 ? interpolate(mesh, edges, f, 3) : FeFunction{};
      const ErrorRequest all[6] = {{&i1, ErrorNorm::Lp}, {&i1, ErrorNorm::W1p}, {&i2, ErrorNorm::Lp},
                                   {&i2, ErrorNorm::W1p}, {&i3, ErrorNorm::Lp}, {&i3, ErrorNorm::W1p}};
      const std::span<const ErrorRequest> req(all, spec.degree == 3 ? 6 : 4);
      std::vector<ErrorResult> r = fe_errors(mesh, edges, req, f, 2, options.quadrature);
      pass.errors = {};
      pass.errors.L2_P1 = r[0].total, pass.errors.H1_P1 = r[1].total;
      pass.errors.L2_P2 = r[2].total, pass.errors.H1_P2 = r[3].total;
      if (spec.degree == 3) pass.errors.L2_P3 = r[4].total, pass.errors.H1_P3 = r[5].total, pass.errors.has_p3 = true;
      pass.has_errors = true;
      const std::size_t own = 2 * static_cast<std::size_t>(spec.degree - 1) + (spec.norm == Norm::Lp ? 0 : 1);
      if (spec.p == 2) {
        pass.local_error = std::move(r[own].per_triangle);
      } else {
        const ErrorRequest one[1] = {req[own]};
        pass.local_error = std::move(fe_errors(mesh, edges, one, f, spec.p, options.quadrature)[0].per_triangle);
      }
    }
    pass.seconds.errors += since(t0);
    pass.mesh = mesh;

    // the mesh has settled: count and own error both changed less than stop_change
    bool settled = false;
    if (k > 1 && previous_count > 0) {
      const double dn = std::fabs(static_cast<double>(pass.triangles) - static_cast<double>(previous_count)) /
                        static_cast<double>(pass.triangles);
      settled = dn < options.stop_change;
      if (pass.has_errors && std::isfinite(previous_own))
        settled = settled && std::fabs(own_error(pass.errors, spec) / previous_own - 1) < options.stop_change;
    }
    previous_count = pass.triangles;
    previous_own = pass.has_errors ? own_error(pass.errors, spec) : NAN;

    if (observer) observer(pass);
    if (!from_field && !problem.solve && options.source == DerivativeSource::Exact && options.background_refinement > 0 && k < iterations) {
      // a finer background for the next pass, with exact derivatives on it (timed as derivatives)
      const auto t1 = Clock::now();
      current = refine_uniformly(mesh, options.background_refinement);
      data = derivatives_on(current, problem, options);
      cached.reset();
      carried.derivatives = since(t1);
    } else {
      current = std::move(mesh);
      data.values = pass.field;
      data.derivatives = pass.derivatives;
    }
    result.passes.push_back(std::move(pass));
    if (last) break;
    if (settled) {
      force_last = true;  // one more pass (count met, mesh optimised), then stop
      result.converged = true;
    }
  }
  return result;
}

}  // namespace anisometric
