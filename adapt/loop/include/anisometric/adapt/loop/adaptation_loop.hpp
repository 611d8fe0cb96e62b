#pragma once
// The adaptation loop: derivatives (sampled from the exact function, or
// recovered from discrete nodal data) -> metric (core build_metric_field) -> remesh, for a
// number of passes or until the mesh stops changing. The requested triangle count is met
// to a tolerance by correcting the metric's scaling constant with the ratio of predicted to
// realised counts of the previous remeshing (remeshing the last pass again if needed).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/adapt/loop/edge_optimizer.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/derivative_field.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/quality.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

enum class DerivativeSource { Exact, Recovered };

struct AdaptOptions {
  MetricOptions metric;              // spec (norm, p, degree, alpha), target, hmin, hmax
  int iterations = 3;                // maximum number of passes
  double target_tolerance = 0.03;    // |N / target - 1| allowed on the final mesh
  int max_count_retries = 6;         // extra remeshings of the last pass to meet it
  double stop_change = 0.01;         // stop when the triangle count and own error change less
  DerivativeSource source = DerivativeSource::Exact;
  int initial_resolution = 0;        // squares per side of the first background grid (0: auto)
  // With exact derivatives, the background of pass k >= 2 is the previous mesh split
  // uniformly this many times (each triangle into 4): the metric is sampled exactly on a
  // finer set than the mesh it came from, so BAMG's linear interpolation of it is sharper.
  int background_refinement = 1;
  // Error-driven edge swaps (and vertex moves) on the final pass' mesh when the exact
  // function is known (edge_optimizer.hpp); timed as part of "remesh".
  bool optimize_edges = true;        // error-driven edge swaps
  bool relocate_vertices = true;     // and error-driven vertex moves (interior vertices); both false: off
  // > 0: the optimiser's objective is error + weight * mean error * S(T)^2 per triangle.
  double sliverness_weight = 0;
  // Also optimise when the exact function is unknown or must not be used (PDE cases, a
  // user's field): the objective is then each triangle's local-model error (edge_optimizer.hpp).
  bool optimize_from_derivatives = false;
  bool compute_errors = true;        // the four interpolation errors (needs the exact function)
  // Metrics that meshers can realise (thesis Part III): before each remeshing the
  // metric on the background is graded (eq. eqLipMult, strength `grading`) and/or its size
  // tensor H^(-1/2) made Lipschitz (quasi-acute bound, eq. eqLipAdd, constant `lipschitz`),
  // then rescaled to the pass' request (core regularise_metric). 0 = off. The measures of a
  // pass (S, rho, sigma) stay relative to the unregularised (error-optimal) metric.
  double grading = 0;
  double lipschitz = 0;
  int regularisation_rounds = 8;     // regularise-then-rescale rounds (core RegularisationOptions::rounds;
                                     // 2 or 4 halve the cost on a fresh grid but raise S by 0.4-1)
  QuadratureOptions quadrature;      // for the errors
};

// What the loop adapts to.
struct AdaptProblem {
  Domain domain;
  std::shared_ptr<const SmoothFunction> exact;  // may be null (then no errors)
  // Discrete solution on a mesh (PDE cases); when set, derivatives are recovered from it.
  std::function<FeFunction(const TriangleMesh&, int degree)> solve;
  // A user's mesh and nodal (P1) field: one pass, derivatives recovered from the field.
  std::optional<TriangleMesh> input_mesh;
  std::vector<double> input_field;
};

struct StageSeconds {
  double derivatives = 0, metric = 0, regularise = 0, remesh = 0, errors = 0, output = 0;
  double total() const { return derivatives + metric + regularise + remesh + errors + output; }
};

// One pass: the mesh it produced and everything measured on it.
struct PassResult {
  int index = 0;                     // 1-based
  TriangleMesh mesh;
  std::size_t triangles = 0, vertices = 0;
  double requested = 0;              // target handed to build_metric_field (after correction)
  double predicted_on_background = 0;
  int remeshings = 1;                // 1 + retries to meet the count
  std::string remesh_note;           // non-empty when the remesher failed and a safer setting was used
  // on `mesh`:
  std::vector<double> field;         // the function's values at the vertices (if known)
  DerivativeField derivatives;       // sampled or recovered on `mesh`
  std::vector<Sym2> metric;          // the metric (same scaling) at the vertices of `mesh`
  bool has_errors = false;
  InterpolationErrors errors;
  // PDE cases (filled by the caller, e.g. `anisometric adapt`): the true errors of the
  // discrete solution u_h of the pass' mesh, ||u - u_h||_L2 and |u - u_h|_H1
  bool has_solution_errors = false;
  double solution_l2 = 0, solution_h1 = 0;
  std::vector<double> local_error;   // per triangle, in the metric's own norm and degree
  TriangleQuality triangle_quality;
  MeshQuality quality;
  StageSeconds seconds;
  RemeshTimings remesh_timings;      // last remeshing of the pass
  std::size_t edge_swaps = 0;        // error-driven swaps applied (0 if disabled)
  std::size_t vertex_moves = 0;      // error-driven vertex moves
  double swap_seconds = 0;           // their cost (included in seconds.remesh)
};

// Called after each pass (writing outputs there is timed as the pass's "output" stage by the
// caller, which may add it to pass.seconds.output).
using PassObserver = std::function<void(PassResult& pass)>;

// The per-metric defaults of the programs (default_regularisation, default_sliverness_weight)
// are decided with the other run settings in anisometric/settings/run_settings.hpp.

struct AdaptResult {
  std::vector<PassResult> passes;    // each pass keeps its mesh (memory: fine up to ~1e6 triangles)
  bool converged = false;            // stopped before `iterations` because the mesh settled
};

// Throws std::invalid_argument on bad options, GmshError/std::runtime_error on remeshing
// failures (after earlier passes were reported to the observer).
AdaptResult run_adaptation(const AdaptProblem& problem, const AdaptOptions& options, Remesher& remesher,
                           const PassObserver& observer = {});

// The uniform grid the first pass starts from (bounding box of the domain).
TriangleMesh initial_background(const Domain& domain, double target, int resolution = 0);

// Each triangle split into 4 by its edge midpoints, `levels` times.
TriangleMesh refine_uniformly(const TriangleMesh& mesh, int levels);

// Linear (P1) interpolation of per-vertex data (`width` values per vertex, interleaved) from
// `from` to the vertices of `to`; a vertex outside `from` takes the values at the closest point
// of the nearest triangle. Throws std::invalid_argument if data does not have
// width * from.num_vertices() values.
std::vector<double> transfer_vertex_data(const TriangleMesh& from, const std::vector<double>& data, int width,
                                         const TriangleMesh& to);

// Per-vertex P1 values of f (throws std::domain_error naming the point where not finite).
std::vector<double> sample_values(const TriangleMesh& mesh, const SmoothFunction& f);

}  // namespace anisometric
