#pragma once
// Convergence studies of the PDE cases: for a sequence of triangle counts,
// the adaptation loop with the finite element solve inside (derivatives recovered from u_h),
// and uniform meshes of about the same counts; true errors ||u - u_h||_L2, |u - u_h|_H1,
// least-squares slopes of log(error) against log(triangles), a CSV and a log-log PNG.
// Inputs: the study options (case, metric, targets, loop settings). Throws std::invalid_argument
// for an unknown case or bad options, std::runtime_error when an output cannot be written (and
// what the loop throws).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "anisometric/adapt/loop/edge_optimizer.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/regularisation.hpp"
#include "anisometric/settings/run_settings.hpp"

namespace anisometric {

struct StudyOptions {
  std::string case_name = "interior_layer";
  Norm norm = Norm::Lp;           // the metric's norm (L2 or H1, p = 2)
  int degree = 1;                 // P1 or P2
  double alpha = 0;               // anisotropy limit of the metric (0: none)
  std::vector<double> targets;    // triangle counts
  int iterations = 4;             // adaptation passes per target
  double tolerance = 0.05;        // relative tolerance on the adapted triangle count
  bool uniform = true;            // also uniform meshes of the same counts
  // Largest edge length = hmax_factor * sqrt(|domain| / N) (the edge scale of a uniform mesh
  // of N triangles); 0: the domain's size. Needed for the L2 rate of FE solutions: by the
  // Aubin-Nitsche duality ||u - u_h||_L2 <~ |u - u_h|_H1 * (size of the elements where the
  // dual solution curves), and where u is flat the metric alone would keep elements of the
  // domain's size at every N, capping the L2 slope at the H1 one.
  double hmax_factor = 10;
  // The diameter constraint in edges of the uniform mesh of each target (diameter_bound; 0 = off).
  double diameter_factor = defaults::diameter;
  QuadratureOptions quadrature;   // for the true errors
  // Metric regularisation before each remeshing (thesis Part III: AdaptOptions::regularisation,
  // 0 = off). `anisometric study` sets it per metric with default_regularisation() unless
  // given; here it is exactly what the loop gets.
  RegularisationOptions regularisation;
  std::string remesher = "gmsh";  // "gmsh" (BAMG in gmsh) or "ffbamg" (FreeFem's BAMG)
  RemeshOptions remesh;           // BAMG gradation, gmsh smoothing (-1: the mesher's default)
  // Optimisation of each target's final mesh (edge swaps, vertex moves) with the local models
  // of the derivatives recovered from u_h plus the sliverness penalty (never the exact
  // solution; LoopControl::optimize_from_derivatives), at every count so that slopes compare
  // like with like. `anisometric study` sets the weight per metric (default_sliverness_weight).
  MeshOptimizationOptions optimiser{.swap_edges = true, .relocate_vertices = true, .sliverness_weight = 0.01};
};

struct StudyRow {
  std::string mesh;               // "adapted" or "uniform"
  double target = 0;
  std::size_t triangles = 0, vertices = 0;
  int dofs = 0;
  double l2 = 0, h1 = 0;          // true errors on the final mesh
  double interp_l2 = 0, interp_h1 = 0;  // interpolation errors there (same degree)
  int passes = 0;
  // mesh quality on the final mesh (core quality.hpp): S = sqrt(mean S(T)^2) (Euclidean);
  // rho and sigma against the unregularised metric of the last pass (adapted rows only, NaN
  // on uniform meshes)
  double S = 0, rho = 0, sigma = 0;
  double regularise = 0;          // seconds of the regularisation, summed over the passes
  // final pass (adapted) or the single solve (uniform), seconds
  double solve = 0, assembly = 0, factorise = 0, recover = 0, metric = 0, remesh = 0, errors = 0, total = 0;
};

struct Slope {
  double slope = 0, intercept = 0;  // log(e) = intercept + slope log(N)
  int points = 0;
};
// Least squares on (log n, log e); needs at least two distinct positive points.
Slope fit_slope(const std::vector<double>& n, const std::vector<double>& e);

struct StudyResult {
  StudyOptions options;
  std::vector<StudyRow> rows;
  Slope adapted_l2, adapted_h1, uniform_l2, uniform_h1;
  double optimal_l2 = 0, optimal_h1 = 0;  // -(k+1)/2 and -k/2
};

// Throws std::invalid_argument for an unknown case or bad options.
StudyResult run_study(const StudyOptions& options, std::ostream* log = nullptr);

void write_study_csv(const std::filesystem::path& path, const StudyResult& r);
// Error (in the metric's norm, and the other norm fainter) against triangles, log-log, with
// the optimal slopes drawn through the adapted points.
void write_study_png(const std::filesystem::path& path, const StudyResult& r);
std::string describe_slopes(const StudyResult& r);

}  // namespace anisometric
