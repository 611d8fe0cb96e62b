#pragma once
// Run settings: the one place where the defaults of `anisometric adapt`, `anisometric study` and
// the FreeFem plugin `anisoMetric` are decided and every option value is validated, in the
// spirit of PETSc's DMPlexMetricSetFromOptions.
// Input: a RunRequest (what the user gave; std::nullopt = not given) and the domain's extent.
// Output: RunSettings with every default filled in. resolve_settings throws SettingsError
// (a std::invalid_argument) with a one-line reason that names the option as the program
// spells it (`--hmax` on the command line, `hmax=` in FreeFem).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "anisometric/metric_field.hpp"
#include "anisometric/regularisation.hpp"

namespace anisometric {

enum class Program { Adapt, Study, Plugin };

struct SettingsError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The defaults, measured in examples/regularisation_study.md (median of 5 runs at 2000
// triangles) where a measurement decided them.
namespace defaults {
inline constexpr double target = 2000;            // adapt
inline constexpr double plugin_target = 1000;     // anisoMetric(..., target=)
inline constexpr double min_target = 10, max_target = 5e7, max_study_target = 5e6;
inline constexpr double hmin = 1e-6;              // adapt, study; the plugin: 1e-6 * diameter
// BAMG (gmsh 4.x) aborts ("Meshing error: Bamg") when asked for edges shorter than about
// 1.6e-5 at the corner of the [-1,1]^2 L-shape (diagonal 2.8), whatever the neighbouring sizes
// (measured on the refined background of pass 2, r^(2/3), H1-P1 at 2000: sizes clamped at
// 1.6e-5 abort, at 2e-5 mesh). The programs that remesh never ask below this fraction of the
// domain's diagonal: a smaller --hmin is raised to it, with a note.
inline constexpr double smallest_relative_size = 1e-5;
inline constexpr int iterations = 3, study_iterations = 4;
inline constexpr int max_iterations = 100, max_study_iterations = 50;
inline constexpr double tolerance = 0.03, study_tolerance = 0.05;
inline constexpr int retries = 6, max_retries = 100;
// alpha: none for adapt; study P1: 10 (on more stretched P1 meshes the Galerkin L2 error and
// the recovered Hessians of u_h degrade); the plugin's L2-P2: 1000 (the raw L^p-P2 shape of
// Proposition propEllipseMax has no bounded optimum when disc(pi) = 0, the constrained family
// h_{pi,alpha} of Proposition family3 is well posed). The plugin's P3 (both norms): 20, the
// middle of the flat range 15-25 on FreeFem's P3 convection-diffusion example
// (APk-AdaptEpsDeltaPk.edp, kDeg=3, rDeg=1: H1 error at equal count 0.37x MetricPk's,
// geometric mean of 5 requested counts, against 0.54-0.56x without a limit; the thesis' function,
// H1-P3 at 2000 / 8000 triangles: 0.99x / 0.90x the error without a limit, L2-P3 0.97x):
// the fourth derivatives of an exponential layer, x^4 up to small terms, are nearly rank one.
inline constexpr double study_alpha_p1 = 10, plugin_alpha_lp_p2 = 1000, plugin_alpha_p3 = 20;
// The largest anisotropy limit: the core's safety net cond <= 1e12 binds beyond.
inline constexpr double max_alpha = 1e6;
// Regularisation (thesis Part III): the quasi-acute bound (lipschitz 0.5, with BAMG gradation
// and gmsh smoothing off) for the stretched W^{1,p} P1 metric (alpha 0 or >= 30: H1-P1
// alpha=100 1.79 -> 1.35, S 6.5 -> 5.0), where BAMG otherwise makes obtuse slivers; it makes
// the other metrics worse (too isotropic), and alpha = 10 too. Grading 1 for every other metric.
inline constexpr double lipschitz_stretched = 0.5, stretched_alpha_from = 30, grading = 1;
// The optimiser's sliverness weight, the study (recovered derivatives' local models, not the
// exact function): the error alone makes slivers (S 9.7 for H1-P1 alpha=100); 0.01 keeps the
// H1-P1 error (1.06 -> 1.10) with S 2.5 (W^{1,p} needs bounded S, Proposition propSTan); 0.003
// leaves the other three errors within the scatter, S <= 3.3.
// `anisometric adapt` (the exact error of the exact function, whose W^{1,p} part already pays for
// the slivers that raise it): 0, the error alone, for every metric. The penalty on S kept the
// optimiser from aligning edges with the level lines. L^p, measured at 2000 triangles (0.003 ->
// 0, final error of the own metric): within +-0.7% on the reference (L2-P1 0.716 -> 0.710, L2-P2
// 2.377 -> 2.356), arc-thick, ridge, radial-xy2, layer-quadratic, bump, but 6-13x lower on the
// straight layers (line-thin L2-P1 7.5e-5 -> 7.2e-6, L2-P2 5.4e-7 -> 4.2e-8; line-thick 8.7e-5 ->
// 1.3e-5, 5.7e-7 -> 6.5e-8). W^{1,p} (0.01 / 0.003 -> 0, the gallery at 2000, ours / best of
// MetricPk and adaptmesh, with the any-orientation shape): H1-P1 line-thick 1.21 -> 0.31,
// line-thin 1.15 -> 0.18, boundary-layer 0.80 -> 0.73, geometric mean of the 13 functions 0.893
// -> 0.678; H1-P2 line-thick 0.36 -> 0.06, line-thin 0.52 -> 0.05, boundary-layer 1.19 -> 0.84,
// bump, ridge, arc-thick within the scatter; the reference H1-P1 (alpha 100) 1.106 -> 1.077
// (S 2.4 -> 15.5), H1-P2 0.897 -> 0.893 (S 3.3 -> 4.4).
inline constexpr double sliverness_w1p_p1 = 0.01, sliverness_other = 0.003, sliverness_adapt = 0;
// `--optimize auto`: on up to this many triangles (its cost grows faster than BAMG's).
inline constexpr double optimize_auto_max = 10000;
// Exact derivatives: one uniform split of the next background below this count; above, the
// mesh itself is fine enough and a finer background only slows gmsh down.
inline constexpr double refine_background_below = 50000;
inline constexpr int max_background_refinement = 4;
// Error quadrature: sub-triangles per side; from 10k triangles 2 are exact enough (s = 2 -> 4
// changes the errors by < 1e-5 relative once the layer is resolved).
inline constexpr int quadrature = 4, quadrature_large = 2, max_quadrature = 64;
inline constexpr double quadrature_large_from = 10000;
inline constexpr int max_initial_resolution = 4000;
inline constexpr double gmsh_gradation = 1.8;     // BAMG's own (Mesh.SmoothRatio), on request only
inline constexpr int gmsh_smoothing = 1;
// The thesis' diameter constraint (eq. family2, Proposition family3) tied to the final scale,
// in edges of the uniform mesh of the requested count (MetricOptions::max_diameter), for adapt,
// study and the plugin. Chosen on the gallery (bench/gallery.py, bench/results/gallery/): without
// it the degenerate m-th derivatives of straight layers, inflection curves and backgrounds such
// as x y^2 give slivers as long as hmax (radial-xy2 L2-P2: 71x MetricPk's error -> 0.57x).
// 4 rather than 10: BAMG (gmsh's and FreeFem's alike) leaves holes of near-isotropic triangles
// (edges 0.05-0.17, rho 300-1500 in the metric) inside straight layers when the metric allows
// triangles longer than ~0.4 along them: line-thick L2-P1 at 2000, 2 or 3 passes, --optimize
// off: D = 10 1.1e-2..1.3e-2 (MetricPk 6.0e-5), D = 6 4.6e-5 then 9.5e-4 (a hole in pass 2),
// D = 4 9.2e-5 (no hole); line-thin: D = 10 5.6e-2, D = 4 4.5e-5 (MetricPk 6.3e-5). BAMG still
// leaves a hole in some remeshings at D = 4; the adaptation loop finds them (the error share of
// the triangles with rho > 20) and remeshes with a shorter constraint (adaptation_loop.cpp).
inline constexpr double diameter = 4;
// BAMG gradation and gmsh smoothing: off for every metric by default (the diameter constraint
// and the regularisation grade the metric; on the reference L2-P1 0.77 -> 0.71); the mesher's
// own values (1.8, 1) only when asked for.
inline constexpr double gradation = 0;
inline constexpr int smoothing = 0;
inline constexpr double hmax_factor = 10;         // study: hmax = factor * sqrt(|domain| / N)
// The patch supremum of the shape matrices (MetricOptions::patch_supremum, `--patch on`): the
// m-th derivative at the scale of the mesh (thesis section secOptAniso3, pi up to its modulus
// of continuity over the element). Off by default: on line-thick L2-P1 (D = 4) it changed the
// error within the run-to-run scatter (8.7e-5 off, 9.2e-5 on); adapt and the plugin only.
inline constexpr bool patch_supremum = false;
// The W^{1,p} P1 shape for triangles of any orientation, 4 ||[pi]|| |[pi]| (MetricSpec::
// any_orientation), for adapt and the plugin: BAMG places unit triangles of the metric in no
// chosen orientation, and under the thesis' 4 [pi]^2 (cond = cond([pi])^2) most of them are
// slivers whose gradient error grows with the anisotropy (boundary-layer H1-P1 at 2000, before
// the optimiser: 2.2, adaptmesh's final mesh 0.144). Measured on the gallery's H1-P1 column
// (bench/gallery.py, 2000 triangles, ours / best of MetricPk and adaptmesh): geometric mean
// 1.05 -> 0.89, boundary-layer 2.12 -> 0.80, layer-quadratic 1.41 -> 0.80, line-x3 1.29 -> 0.83.
// The study (recovered derivatives, true FE errors) keeps the thesis' form: not measured there.
inline constexpr bool any_orientation = true;
}  // namespace defaults

// The per-metric regularisation (grading, lipschitz) and sliverness weight (both programs).
RegularisationOptions default_regularisation(const MetricSpec& spec);
double default_sliverness_weight(const MetricSpec& spec, Program program);

// The bounding box of the domain (or of the plugin's mesh).
struct Extent {
  double width = 1, height = 1, area = 1;
  double size() const;      // max(width, height)
  double diameter() const;  // of the box
};

struct RunRequest {
  Program program = Program::Adapt;
  Extent extent;
  std::string norm = "L2";
  std::optional<double> p;
  int degree = 1;
  std::optional<double> alpha, target, hmin, hmax;
  std::optional<double> grading, lipschitz;
  std::optional<double> gradation;
  std::optional<int> smoothing;
  std::string optimize = "";                 // adapt: auto (default), on, off; study: on (default), off
  std::optional<double> sliverness_weight;
  std::optional<int> iterations, retries, quadrature, initial_resolution, background_refinement;
  std::optional<double> tolerance, hmax_factor;
  std::optional<double> diameter;            // in edges of the uniform mesh; 0 = off
  std::optional<bool> patch;                 // the patch supremum of the shape matrices
  std::optional<bool> any_orientation;       // W^{1,p} P1: the shape for any orientation
};

struct RemeshSettings {
  double gradation = -1;  // BAMG gradation; -1: the mesher's default
  int smoothing = -1;     // gmsh smoothing passes; -1: the mesher's default
};

struct LoopSettings {
  int iterations = defaults::iterations;
  double tolerance = defaults::tolerance;
  int retries = defaults::retries;
  int initial_resolution = 0;               // 0: auto
  int background_refinement = 1;
  int quadrature_subdivisions = defaults::quadrature;
};

struct RunSettings {
  MetricOptions metric;                     // spec, target (not for study), hmin, hmax
  RegularisationOptions regularisation;     // grading, lipschitz (0 = off)
  RemeshSettings remesh;
  bool optimize = false;
  double sliverness_weight = 0;
  LoopSettings loop;
  double hmax_factor = 0;                   // study: see study_hmax
  double diameter_factor = 0;               // study: max_diameter per target (diameter_bound)
  std::vector<std::string> notes;           // what the program must tell the user (a value raised)
};

// Every default decided and every value checked; throws SettingsError.
RunSettings resolve_settings(const RunRequest& request);

// The study's largest edge for one target: min(extent size, factor * sqrt(area / target))
// (the edge scale of a uniform mesh of `target` triangles; factor 0: the extent's size).
double study_hmax(const Extent& extent, double target, double hmax_factor);

// The smallest edge the remeshing programs ask for: defaults::smallest_relative_size times the
// diagonal of the domain's bounding box.
double smallest_remeshed_size(const Extent& extent);

// A comma-separated list of finite numbers ("1000,2000,4000"); `option` names it in the
// error message. Throws SettingsError on an empty list or an item that is not a number.
std::vector<double> parse_number_list(const std::string& text, std::string_view option);
// The study's target counts: each in [10, 5e6], all distinct (a slope needs distinct counts).
std::vector<double> parse_targets(const std::string& text, std::string_view option);

// The option as the program spells it: "--hmax" (adapt, study) or "hmax" (the plugin).
std::string option_name(Program program, std::string_view name);
// The help text of an option whose default is decided here (name without dashes:
// "alpha", "hmax", "grading", ...), with the default written from `defaults`.
std::string option_help(Program program, std::string_view name);

}  // namespace anisometric
