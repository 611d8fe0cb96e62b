#pragma once
// The adaptation loop: derivatives (sampled from the exact function, or
// recovered from discrete nodal data) -> metric (core build_metric_field) -> remesh, for a
// number of passes or until the mesh stops changing. The requested triangle count is met
// to a tolerance by correcting the metric's scaling constant with the ratio of predicted to
// realised counts of the previous remeshing (remeshing the last pass again if needed). A
// remeshing that leaves a "hole" (triangles with rho > 20 against the metric carrying over half
// of the own-norm error, core `realisation`) is done again with a shorter diameter constraint,
// keeping the remeshing of least error (exact function, no solver only).
// Inputs: the problem (domain and exact function, solver or field), the options and a remesher.
// Throws std::invalid_argument on bad options, std::domain_error where the function is not finite,
// std::runtime_error / GmshError on remeshing failures.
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
#include "anisometric/regularisation.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

enum class DerivativeSource { Exact, Recovered };

// How the loop runs: the passes, the count tolerance, the stop rule, the backgrounds.
struct LoopControl {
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
  // Also optimise when the exact function is unknown or must not be used (PDE cases, a
  // user's field): the objective is then each triangle's local-model error (edge_optimizer.hpp).
  bool optimize_from_derivatives = false;
  bool compute_errors = true;        // the four interpolation errors (needs the exact function)
};

// The loop's options, composed of the core's: the metric (spec, target, hmin, hmax, diameter),
// its regularisation, the final-mesh optimiser, the loop control and the error quadrature.
struct AdaptOptions {
  MetricOptions metric;
  // Metrics that meshers can realise (thesis Part III): before each remeshing the metric on
  // the background is graded (eq. eqLipMult) and/or its size tensor H^(-1/2) made Lipschitz
  // (quasi-acute bound, eq. eqLipAdd), then rescaled to the pass' request (core
  // regularise_metric_field). Off by default. The measures of a pass (S, rho, sigma) stay
  // relative to the unregularised (error-optimal) metric.
  RegularisationOptions regularisation;
  // Error-driven edge swaps and vertex moves on the final pass' mesh (edge_optimizer.hpp;
  // both off: no optimisation); timed as part of "remesh".
  MeshOptimizationOptions optimiser;
  LoopControl loop;
  QuadratureOptions quadrature;      // for the errors
  // Throws std::invalid_argument naming the first bad value.
  void validate() const;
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

// What a pass measured, without its mesh and fields: the record of summary.json and of the
// progress lines, kept for the whole run.
struct PassSummary {
  int index = 0;                     // 1-based
  std::size_t triangles = 0, vertices = 0;
  double requested = 0;              // target handed to build_metric_field (after correction)
  double predicted_on_background = 0;
  int remeshings = 1;                // 1 + retries to meet the count
  std::string remesh_note;           // non-empty when the remesher failed or left a hole and a safer setting was used
  bool has_errors = false;
  InterpolationErrors errors;
  // PDE cases (filled by the caller, e.g. `anisometric adapt`): the true errors of the
  // discrete solution u_h of the pass' mesh, ||u - u_h||_L2 and |u - u_h|_H1
  bool has_solution_errors = false;
  double solution_l2 = 0, solution_h1 = 0;
  MeshQuality quality;
  StageSeconds seconds;
  RemeshTimings remesh_timings;      // last remeshing of the pass
  std::size_t edge_swaps = 0;        // error-driven swaps applied (0 if disabled)
  std::size_t vertex_moves = 0;      // error-driven vertex moves
  double swap_seconds = 0;           // their cost (included in seconds.remesh)
};

// One pass: its summary, the mesh it produced and the fields on it.
struct PassResult : PassSummary {
  TriangleMesh mesh;
  std::vector<double> field;         // the function's values at the vertices (if known)
  DerivativeField derivatives;       // sampled or recovered on `mesh`
  std::vector<Sym2> metric;          // the metric (same scaling) at the vertices of `mesh`
  std::vector<double> local_error;   // per triangle, in the metric's own norm and degree
  TriangleQuality triangle_quality;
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

// Per-vertex P1 values of f (throws std::domain_error naming the point where not finite).
std::vector<double> sample_values(const TriangleMesh& mesh, const SmoothFunction& f);

// f as the backgrounds see it: at a point outside the domain (the first background is a grid
// on the bounding box), the value and derivatives of f at the nearest domain point, so that f
// is only ever evaluated on the domain: a pole just outside it neither makes the samples
// non-finite nor dominates the first metric. Keeps references to f and the domain.
class FunctionOnDomain final : public SmoothFunction {
 public:
  FunctionOnDomain(const SmoothFunction& f, const Domain& domain) : f_(f), domain_(domain) {}
  Taylor3 taylor(double x, double y, int order) const override;
  bool thread_safe() const override { return f_.thread_safe(); }

 private:
  const SmoothFunction& f_;
  const Domain& domain_;
};

}  // namespace anisometric
