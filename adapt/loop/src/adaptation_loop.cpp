// The adaptation loop; see adaptation_loop.hpp. A run is a sequence of passes, each in
// named phases: remesh to the count, optimise, measure, settle, next background.
#include "anisometric/adapt/loop/adaptation_loop.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "anisometric/point_location.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/regularised_metric_field.hpp"
#include "anisometric/stopwatch.hpp"
#include "anisometric/uniform_refinement.hpp"

namespace anisometric {

namespace {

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

std::vector<double> sample_values(const TriangleMesh& mesh, const SmoothFunction& f) {
  std::vector<double> v(mesh.num_vertices());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = f.value(mesh.vertices[i].x, mesh.vertices[i].y);
    if (!std::isfinite(v[i]))
      throw std::domain_error(fmt::format("the function is not finite at ({}, {})", mesh.vertices[i].x, mesh.vertices[i].y));
  }
  return v;
}

Taylor3 FunctionOnDomain::taylor(double x, double y, int order) const {
  const Vec2 p = domain_.closest_point({x, y});
  return f_.taylor(p.x, p.y, order);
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

// The triangles of the first background that meet the domain (a vertex or the centroid in
// it), the others dropped with their vertices: the rest of the bounding box (the L-shape's
// removed quadrant) would otherwise count in the predicted triangle count triangles that BAMG
// never makes (corner-lshape, H1-P1 at 2000: 26% of pass 1's prediction, pass 1 realised -30%).
TriangleMesh clip_to_domain(const TriangleMesh& grid, const Domain& domain) {
  std::vector<char> inside(grid.num_vertices());
  for (std::size_t v = 0; v < inside.size(); ++v) inside[v] = domain.contains(grid.vertices[v]);
  TriangleMesh out;
  std::vector<int> index(grid.num_vertices(), -1);
  for (const auto& t : grid.triangles) {
    const Vec2 a = grid.vertices[static_cast<std::size_t>(t[0])], b = grid.vertices[static_cast<std::size_t>(t[1])],
               c = grid.vertices[static_cast<std::size_t>(t[2])];
    const bool meets = inside[static_cast<std::size_t>(t[0])] || inside[static_cast<std::size_t>(t[1])] ||
                       inside[static_cast<std::size_t>(t[2])] || domain.contains({(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3});
    if (!meets) continue;
    std::array<int, 3> kept{};
    for (std::size_t k = 0; k < 3; ++k) {
      int& i = index[static_cast<std::size_t>(t[k])];
      if (i < 0) i = static_cast<int>(out.vertices.size()), out.vertices.push_back(grid.vertices[static_cast<std::size_t>(t[k])]);
      kept[k] = i;
    }
    out.triangles.push_back(kept);
  }
  return out;
}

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
  const FunctionOnDomain f(*problem.exact, problem.domain);
  s.values = sample_values(mesh, f);
  if (options.loop.source == DerivativeSource::Exact && order <= kLargestExactOrder) {
    s.derivatives = sample_derivatives(mesh, f, order);
  } else if (degree == 1) {
    s.derivatives = recover_derivatives_p1(mesh, s.values, order);
  } else {
    s.derivatives = recover_from(mesh, interpolate(mesh, build_edges(mesh), f, degree), order);
  }
  return s;
}

// BAMG fails ("area of Triangle < 0") on extremely anisotropic metrics, e.g. tanh(1e6 x) at
// 500 triangles. After a failure the run goes on with the metric of --alpha 1000 (anisotropy
// cond <= 1e6; measured: that case then meets its count), and the pass says so.
constexpr double kFallbackAlpha = 1000;

// Holes: BAMG (gmsh's and FreeFem's alike) sometimes leaves a few near-isotropic triangles
// inside a thin straight layer, with rho(sqrt(h_T) T) 300-1500 against the metric, and they
// carry most of the error (line layer of thickness 0.02, L2-P1, 2000 triangles: 1.0e-3 with a
// hole, 4.6e-5 without). A mesh is "holed" when the triangles with rho > kHoleRho carry more
// than kHoleShare of the pass' own error^p (measured on line-thin and line-thick, L2-P1 and
// L2-P2, 1900-2100 triangles, 27 remeshings: 0.00 when realised, 0.80-1.00 with a hole).
// Holes come and go with BAMG's input (the same settings at 1900, 2000 and 2100 triangles:
// none, three passes of three, two of three), so the remedy is another remeshing, with the
// diameter constraint shortened by kHoleDiameterFactor each time (fewer holes: D = 3 left one
// in 9 remeshings against 5 in 9 at D = 4), at most kHoleRetries times, and the pass keeps the
// remeshing of least own error. 0.9 rather than 0.75: a shorter constraint costs triangles
// along the layer (line-thin L2-P2 at 2000: 5.4e-7 with 0.9, 9.7e-7 with 0.75).
constexpr double kHoleRho = 20, kHoleShare = 0.5, kHoleDiameterFactor = 0.9;
constexpr int kHoleRetries = 3;

// Point singularities: a background vertex whose metric density sqrt(det h) exceeds
// kPeakRatio times every neighbour's is an isolated peak (regularisation.hpp). Measured on
// r^(2/3) at the L-shape's corner (H1-P1, 2000): BAMG realises a single vertex at 16x its
// neighbours' density (edges 4x shorter) and aborts at 32x; 4 leaves a margin. The background
// is refined around peaks at most kPeakLevels times (each halves the star: 2^-16 of the first
// grid's spacing is below any size BAMG realises), then remaining peaks are limited.
constexpr double kPeakRatio = 4;
constexpr int kPeakLevels = 16;

}  // namespace

void AdaptOptions::validate() const {
  metric.validate();
  if (loop.iterations < 1) throw std::invalid_argument("iterations must be >= 1");
  if (!(metric.target_triangles >= 2)) throw std::invalid_argument("target must be at least 2 triangles");
  if (!(loop.target_tolerance > 0)) throw std::invalid_argument("target tolerance must be positive");
  if (!(regularisation.grading >= 0) || !std::isfinite(regularisation.grading))
    throw std::invalid_argument(fmt::format("grading must be >= 0 (0 = off), got {}", regularisation.grading));
  if (!(regularisation.lipschitz >= 0) || !std::isfinite(regularisation.lipschitz))
    throw std::invalid_argument(fmt::format("lipschitz must be >= 0 (0 = off), got {}", regularisation.lipschitz));
}


namespace {

// The four errors of the thesis' table (and the P3 pair for degree 3) in one pass over the
// quadrature points; the per-triangle error in the metric's own norm and degree.
void measure_errors(PassResult& pass, const SmoothFunction& f, const MetricSpec& spec, const QuadratureOptions& quadrature) {
  const TriangleMesh& mesh = pass.mesh;
  const EdgeTable edges = build_edges(mesh);
  const FeFunction i1 = interpolate(mesh, edges, f, 1), i2 = interpolate(mesh, edges, f, 2);
  const FeFunction i3 = spec.degree == 3 ? interpolate(mesh, edges, f, 3) : FeFunction{};
  const ErrorRequest all[6] = {{&i1, Norm::Lp}, {&i1, Norm::W1p}, {&i2, Norm::Lp},
                               {&i2, Norm::W1p}, {&i3, Norm::Lp}, {&i3, Norm::W1p}};
  const std::span<const ErrorRequest> req(all, spec.degree == 3 ? 6 : 4);
  std::vector<ErrorResult> r = fe_errors(mesh, edges, req, f, 2, quadrature);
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
    pass.local_error = std::move(fe_errors(mesh, edges, one, f, spec.p, quadrature)[0].per_triangle);
  }
}

// The next request of a pass that missed its count: log N = a + b log r solved by the secant
// through the last two (request, realised) pairs (the count is not exactly proportional to the
// request: gradation and clamps add triangles), or by the ratio after one remeshing; within a
// factor 4 of the last request.
double next_request(const std::vector<std::pair<double, double>>& tries, double target, double correction) {
  const double predicted = tries.back().first;
  double next = target / correction;
  if (tries.size() >= 2) {
    const auto [r1, n1] = tries[tries.size() - 2];
    const auto [r2, n2] = tries.back();
    const double b = (std::log(n2) - std::log(n1)) / (std::log(r2) - std::log(r1));
    if (std::isfinite(b) && b > 0.2 && b < 5) next = r2 * std::pow(target / n2, 1 / b);
  }
  return std::clamp(next, predicted / 4, predicted * 4);
}

// One run of the loop: the state carried from pass to pass and the phases of a pass.
class AdaptationRun {
 public:
  AdaptationRun(const AdaptProblem& problem, const AdaptOptions& options, Remesher& remesher)
      : problem_(problem), options_(options), remesher_(remesher), spec_(options.metric.spec),
        target_(options.metric.target_triangles), from_field_(problem.input_mesh.has_value()),
        iterations_(from_field_ ? 1 : options.loop.iterations) {}

  AdaptResult run(const PassObserver& observer) {
    start();
    AdaptResult result;
    for (int k = 1; k <= iterations_; ++k) {
      const bool last = k == iterations_ || force_last_;
      PassResult pass = begin_pass(k);
      TriangleMesh mesh = remesh_to_count(pass, last);
      repair_holes(pass, mesh, last);
      if (last) optimise(pass, mesh);
      measure(pass, mesh);
      const bool settled = settle(pass, k);
      if (observer) observer(pass);
      next_background(pass, std::move(mesh), k);
      result.passes.push_back(std::move(pass));
      if (last) break;
      if (settled) {
        force_last_ = true;  // one more pass (count met, mesh optimised), then stop
        result.converged = true;
      }
    }
    return result;
  }

 private:
  // The starting mesh and the derivatives on it (charged to pass 1).
  void start() {
    const auto t0 = Clock::now();
    if (from_field_) {
      current_ = *problem_.input_mesh;
      if (problem_.input_field.size() != current_.num_vertices())
        throw std::invalid_argument(fmt::format("the field has {} values for {} vertices", problem_.input_field.size(),
                                                current_.num_vertices()));
      for (double v : problem_.input_field)
        if (!std::isfinite(v)) throw std::invalid_argument("the field has non-finite values");
      data_.values = problem_.input_field;
      data_.derivatives = recover_derivatives_p1(current_, data_.values, spec_.order());
    } else {
      current_ = clip_to_domain(initial_background(problem_.domain, target_, options_.loop.initial_resolution), problem_.domain);
      data_ = derivatives_on(current_, problem_, options_);
      resolve_peaks();
    }
    carried_.derivatives = since(t0);
  }

  PassResult begin_pass(int k) {
    PassResult pass;
    pass.index = k;
    pass.seconds = carried_;
    carried_ = {};
    metric_ = options_.metric;
    if (retried_diameter_) cached_.reset(), retried_diameter_ = false;  // built with a shorter diameter
    if (capped_) metric_.spec.alpha = kFallbackAlpha, cached_.reset();
    return pass;
  }

  // The metric on the background for `request` (the one built at the end of the previous
  // pass on the first attempt), regularised and brought back to the request.
  MetricFieldResult background_metric(PassResult& pass, double request, int attempt) {
    auto t0 = Clock::now();
    metric_.target_triangles = request;
    MetricFieldResult field =
        attempt == 0 && cached_ ? std::move(*cached_) : build_metric_field(current_, data_.derivatives, metric_);
    cached_.reset();
    limit_peaks(field);
    pass.seconds.metric += since(t0);
    if (options_.regularisation.enabled()) {
      // graded / quasi-acute (thesis Part III) on the background, then back to the request,
      // so the count correction keeps working on the regularised field
      t0 = Clock::now();
      const RegularisationReport rep = regularise_metric_field(current_, field, metric_, options_.regularisation);
      pass.seconds.regularise += since(t0);
      if (std::getenv("ANISOMETRIC_TIMING"))
        std::fprintf(stderr, "regularise: %zu vertices, %d sweeps, %zu updates, %.3f s\n", current_.num_vertices(),
                     rep.sweeps, rep.updates, since(t0));
    }
    return field;
  }

  // Isolated density peaks (a background vertex on a point singularity) limited to kPeakRatio
  // times their neighbours' density, then the field brought back to the request.
  void limit_peaks(MetricFieldResult& field) const {
    if (limit_isolated_peaks(build_edges(current_), field.metric, kPeakRatio) == 0) return;
    rescale_to_target(current_, field.metric, metric_.target_triangles, metric_.hmin, metric_.hmax);
    field.predicted_triangles = predicted_triangle_count(current_, field.metric);
  }

  // A background vertex next to a point singularity (r^(2/3) at the L-shape's re-entrant
  // corner) has a metric density far above its neighbours': the background is refined around
  // each such isolated peak (refine_stars, the unscaled density (det H)^(e + 1/2) of h = C
  // (det H)^e H, eq. optMetric) and the function sampled again, up to kPeakLevels times, so
  // that the metric is sampled where it varies and the count integrates it instead of one
  // vertex value. Exact function, degree <= 2 (the P3 shape matrix is a numerical optimum).
  void resolve_peaks() {
    if (problem_.solve || !problem_.exact || spec_.degree > 2) return;
    const double e = equidistribution_exponent(spec_);
    for (int level = 0; level < kPeakLevels; ++level) {
      std::vector<double> density(current_.num_vertices());
      for (std::size_t v = 0; v < density.size(); ++v) {
        const double det = shape_matrix(spec_, data_.derivatives.at(v)).det();
        density[v] = det > 0 ? std::pow(det, e + 0.5) : 0;
      }
      const std::vector<int> peaks = isolated_peaks(build_edges(current_), density, kPeakRatio);
      if (peaks.empty()) return;
      current_ = refine_stars(current_, peaks);
      data_ = derivatives_on(current_, problem_, options_);
    }
  }

  // The remesher on `metric`; after its first failure the anisotropy is capped for the rest of
  // the run (std::nullopt: remesh again with the capped metric).
  std::optional<TriangleMesh> remesh(PassResult& pass, const std::vector<Sym2>& metric) {
    const auto t0 = Clock::now();
    try {
      TriangleMesh mesh = remesher_.remesh(problem_.domain, current_, metric);
      pass.seconds.remesh += since(t0);
      pass.remesh_timings = remesher_.last_timings();
      return mesh;
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::runtime_error& e) {
      if (capped_ || (metric_.spec.alpha > 0 && metric_.spec.alpha <= kFallbackAlpha))
        throw std::runtime_error(pass.remesh_note.empty() ? e.what() : pass.remesh_note + "; then: " + e.what());
      capped_ = true;
      metric_.spec.alpha = kFallbackAlpha;
      pass.remesh_note = fmt::format("{}; remeshing with the metric of --alpha {:g} (anisotropy cond <= {:g}) from now on",
                                     e.what(), kFallbackAlpha, kFallbackAlpha * kFallbackAlpha);
      return std::nullopt;
    }
  }

  // Remeshings of the background until the count is within the tolerance (last pass only) or
  // the retries are spent; the mesh closest to the target.
  TriangleMesh remesh_to_count(PassResult& pass, bool last) {
    std::vector<std::pair<double, double>> tries;  // (request, realised) of this pass
    double request = target_ / correction_;
    TriangleMesh best_mesh;
    double best_miss = INFINITY;
    for (int attempt = 0;; ++attempt) {
      const MetricFieldResult field = background_metric(pass, request, attempt);
      std::optional<TriangleMesh> mesh = remesh(pass, field.metric);
      if (!mesh) continue;
      pass.remeshings = attempt + 1;
      const double n = static_cast<double>(mesh->num_triangles());
      const double predicted = field.predicted_triangles > 0 ? field.predicted_triangles : request;
      tries.emplace_back(predicted, n);
      correction_ = std::clamp(n / predicted, 0.02, 50.0);
      const double miss = std::fabs(n / target_ - 1);
      if (miss < best_miss) {
        best_miss = miss;
        best_mesh = std::move(*mesh);
        pass.requested = predicted;
        pass.predicted_on_background = field.predicted_triangles;
      }
      if (!last || miss <= options_.loop.target_tolerance || attempt >= options_.loop.max_count_retries) break;
      request = next_request(tries, target_, correction_);
    }
    return best_mesh;
  }

  // How a fresh remeshing realises the metric where the error is: its triangles' rho against
  // the metric on it, weighted by their own-norm error^p, and the own error rescaled to the
  // target by the optimal rate N^(-m/2) (L^p) or N^(-(m-1)/2) (W^{1,p}), to compare remeshings.
  struct Realised {
    Realisation r;
    double error = 0;
    Sampled on;  // the derivatives on the mesh, which measure() reuses for the mesh kept
  };
  Realised realised(const TriangleMesh& mesh) {
    Sampled on = derivatives_on(mesh, problem_, options_);
    const TriangleQuality q = triangle_quality(mesh, build_metric_field(mesh, on.derivatives, metric_).metric);
    const EdgeTable edges = build_edges(mesh);
    const FeFunction ih = interpolate(mesh, edges, *problem_.exact, spec_.degree);
    const ErrorRequest one[1] = {{&ih, spec_.norm}};
    ErrorResult e = fe_errors(mesh, edges, one, *problem_.exact, spec_.p, options_.quadrature)[0];
    std::vector<double>& w = e.per_triangle;
    const double top = *std::max_element(w.begin(), w.end());
    const double p = std::isfinite(spec_.p) ? spec_.p : 1;
    for (double& x : w) x = top > 0 ? std::pow(x / top, p) : 0;  // in [0, 1]: no overflow
    const int m = spec_.order();
    const double rate = spec_.norm == Norm::Lp ? 0.5 * m : 0.5 * (m - 1);
    return {realisation(q.rho, w, kHoleRho), e.total * std::pow(mesh.num_triangles() / target_, rate), std::move(on)};
  }

  // A holed remeshing (kHoleShare) is done again with a shorter diameter constraint; the pass
  // keeps the remeshing of least own error and says so in its note. Only with the exact
  // function and no solver (a check of a PDE case would cost a solve per remeshing).
  void repair_holes(PassResult& pass, TriangleMesh& mesh, bool last) {
    if (from_field_ || problem_.solve || !problem_.exact || !(metric_.max_diameter > 0)) return;
    auto t0 = Clock::now();
    Realised kept = realised(mesh);
    Realisation now = kept.r;  // of the latest remeshing
    for (int retry = 0; retry < kHoleRetries && now.share > kHoleShare; ++retry) {
      const double d = metric_.max_diameter;
      metric_.max_diameter = d * kHoleDiameterFactor;
      cached_.reset();
      retried_diameter_ = true;
      if (!pass.remesh_note.empty()) pass.remesh_note += "; ";
      pass.remesh_note += fmt::format("{} triangles not realised (rho > {:g}, up to {:.0f}) carry {:.0f}% of the error, "
                                      "remeshing with the diameter constraint x{:g} ({:.3g} -> {:.3g})",
                                      now.unrealised, kHoleRho, now.worst_rho, 100 * now.share,
                                      metric_.max_diameter / d, d, metric_.max_diameter);
      pass.seconds.errors += since(t0);
      const PassSummary before = pass;
      TriangleMesh again = remesh_to_count(pass, last);
      pass.remeshings += before.remeshings;
      t0 = Clock::now();
      Realised latest = realised(again);
      now = latest.r;
      if (latest.error < kept.error) {
        kept = std::move(latest);
        mesh = std::move(again);
      } else {
        pass.requested = before.requested, pass.predicted_on_background = before.predicted_on_background;
      }
    }
    if (retried_diameter_ && kept.r.share > kHoleShare)
      pass.remesh_note += fmt::format("; still {:.0f}% of the error in unrealised triangles", 100 * kept.r.share);
    sampled_ = std::move(kept.on);
    pass.seconds.errors += since(t0);
  }

  // Only the final mesh is optimised: earlier ones merely carry the metric to the next pass.
  // PDE cases never use the exact solution, which the solver's mesh must not see; without the
  // exact function the objective is the local models of the derivatives of the background,
  // transferred to the new vertices. The optimiser's local error models are P1/P2 ones.
  void optimise(PassResult& pass, TriangleMesh& mesh) {
    const bool exact_objective = problem_.exact && !problem_.solve;
    if (spec_.degree > 2 || !options_.optimiser.enabled() || !(exact_objective || options_.loop.optimize_from_derivatives))
      return;
    const auto t0 = Clock::now();
    EdgeSwapOptions local;
    local.degree = spec_.degree;
    local.norm = spec_.norm;
    local.p = spec_.p;
    MeshOptimizationReport rep;
    if (exact_objective) {
      rep = optimize_mesh(mesh, *problem_.exact, local, options_.optimiser);
    } else {
      DerivativeField model;
      model.order = spec_.order();
      model.values = transfer_vertex_data(current_, data_.derivatives.values, spec_.order() + 1, mesh);
      rep = optimize_mesh(mesh, model, local, options_.optimiser);
    }
    pass.edge_swaps = rep.swaps;
    pass.vertex_moves = rep.moves;
    if (rep.swaps > 0 || rep.moves > 0) sampled_.reset();  // sampled on the mesh before
    pass.swap_seconds = since(t0);
    pass.seconds.remesh += pass.swap_seconds;
  }

  // Derivatives and metric on the new mesh (for the measures, the output and the next pass),
  // its quality against that metric and the interpolation errors.
  void measure(PassResult& pass, const TriangleMesh& mesh) {
    pass.triangles = mesh.num_triangles();
    pass.vertices = mesh.num_vertices();
    auto t0 = Clock::now();
    if (from_field_) {
      pass.field = transfer_vertex_data(current_, data_.values, 1, mesh);
      pass.derivatives.order = spec_.order();
      pass.derivatives.values = transfer_vertex_data(current_, data_.derivatives.values, spec_.order() + 1, mesh);
    } else {
      Sampled next = sampled_ ? std::move(*sampled_) : derivatives_on(mesh, problem_, options_);
      sampled_.reset();
      pass.field = std::move(next.values);
      pass.derivatives = std::move(next.derivatives);
    }
    pass.seconds.derivatives += since(t0);
    t0 = Clock::now();
    metric_.target_triangles = target_ / correction_;
    cached_ = build_metric_field(mesh, pass.derivatives, metric_);
    pass.metric = cached_->metric;
    pass.seconds.metric += since(t0);
    pass.mesh = mesh;
    t0 = Clock::now();
    pass.triangle_quality = triangle_quality(mesh, pass.metric);
    pass.quality = summarize(pass.triangle_quality);
    if (options_.loop.compute_errors && problem_.exact) measure_errors(pass, *problem_.exact, spec_, options_.quadrature);
    pass.seconds.errors += since(t0);
  }

  // The mesh has settled when its count and its own error both changed less than stop_change.
  bool settle(const PassResult& pass, int k) {
    bool settled = false;
    if (k > 1 && previous_count_ > 0) {
      const double dn = std::fabs(static_cast<double>(pass.triangles) - static_cast<double>(previous_count_)) /
                        static_cast<double>(pass.triangles);
      settled = dn < options_.loop.stop_change;
      if (pass.has_errors && std::isfinite(previous_own_))
        settled = settled && std::fabs(own_error(pass.errors, spec_) / previous_own_ - 1) < options_.loop.stop_change;
    }
    previous_count_ = pass.triangles;
    previous_own_ = pass.has_errors ? own_error(pass.errors, spec_) : NAN;
    return settled;
  }

  // The next pass remeshes this pass' mesh, or (exact derivatives) a uniform refinement of it
  // with exact derivatives on it (timed as derivatives of the next pass).
  void next_background(const PassResult& pass, TriangleMesh mesh, int k) {
    const LoopControl& loop = options_.loop;
    if (!from_field_ && !problem_.solve && loop.source == DerivativeSource::Exact && loop.background_refinement > 0 &&
        k < iterations_) {
      const auto t0 = Clock::now();
      current_ = refine_uniformly(mesh, loop.background_refinement);
      data_ = derivatives_on(current_, problem_, options_);
      resolve_peaks();
      cached_.reset();
      carried_.derivatives = since(t0);
    } else {
      current_ = std::move(mesh);
      data_.values = pass.field;
      data_.derivatives = pass.derivatives;
    }
  }

  const AdaptProblem& problem_;
  const AdaptOptions& options_;
  Remesher& remesher_;
  const MetricSpec& spec_;
  const double target_;
  const bool from_field_;
  const int iterations_;

  TriangleMesh current_;   // the background of the next remeshing
  Sampled data_;           // values and derivatives on current_
  StageSeconds carried_;   // work on the next background, charged to the next pass
  MetricOptions metric_;   // the pass' metric options (the anisotropy capped after a failure)
  double correction_ = 1;  // realised / requested triangles, measured on the previous remeshing
  double previous_own_ = NAN;
  std::size_t previous_count_ = 0;
  bool force_last_ = false;
  std::optional<MetricFieldResult> cached_;  // the metric on current_ built by measure()
  bool capped_ = false;    // the remesher failed once: the anisotropy is capped from then on
  bool retried_diameter_ = false;  // this pass remeshed a hole with a shorter diameter constraint
  std::optional<Sampled> sampled_;  // the derivatives repair_holes sampled on the pass's mesh
};

}  // namespace

AdaptResult run_adaptation(const AdaptProblem& problem, const AdaptOptions& options, Remesher& remesher,
                           const PassObserver& observer) {
  options.validate();
  return AdaptationRun(problem, options, remesher).run(observer);
}

}  // namespace anisometric
