#include "anisometric/settings/run_settings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>

namespace anisometric {

namespace {

[[noreturn]] void refuse(Program program, std::string_view name, std::string_view requirement, double got) {
  throw SettingsError(fmt::format("{} must be {}, got {}", option_name(program, name), requirement, got));
}

// Given values must be finite and within [lo, hi]; `requirement` says so in words.
double checked(Program program, std::string_view name, std::optional<double> v, double fallback, double lo, double hi,
               std::string_view requirement) {
  if (!v) return fallback;
  if (!std::isfinite(*v) || *v < lo || *v > hi) refuse(program, name, requirement, *v);
  return *v;
}

int checked(Program program, std::string_view name, std::optional<int> v, int fallback, int lo, int hi) {
  if (!v) return fallback;
  if (*v < lo || *v > hi) refuse(program, name, fmt::format("in {}..{}", lo, hi), *v);
  return *v;
}

constexpr double kHuge = std::numeric_limits<double>::max();

MetricSpec resolve_spec(const RunRequest& r) {
  MetricSpec spec;
  double fixed_p = NAN;
  try {
    spec.norm = parse_norm(r.norm, &fixed_p);
  } catch (const std::invalid_argument& e) {
    throw SettingsError(e.what());
  }
  const std::string p_name = option_name(r.program, "p");
  if (r.p && !(*r.p >= 1)) refuse(r.program, "p", ">= 1 (or inf)", *r.p);
  if (r.p && !std::isnan(fixed_p) && *r.p != fixed_p)
    throw SettingsError(fmt::format("{} {} means p = 2; use {} {} with {} {}", option_name(r.program, "norm"), r.norm,
                                    option_name(r.program, "norm"), spec.norm == Norm::Lp ? "Lp" : "W1p", p_name, *r.p));
  spec.p = !std::isnan(fixed_p) ? fixed_p : r.p.value_or(2.0);
  if (spec.p >= 1e300) spec.p = std::numeric_limits<double>::infinity();
  if (r.degree < 1 || r.degree > 3) refuse(r.program, "degree", "1 (P1), 2 (P2) or 3 (P3)", r.degree);
  spec.degree = r.degree;
  double alpha = 0;
  if (r.program == Program::Study && spec.degree == 1) alpha = defaults::study_alpha_p1;
  if (r.program == Program::Plugin && spec.degree == 2 && spec.norm == Norm::Lp) alpha = defaults::plugin_alpha_lp_p2;
  if (r.program == Program::Plugin && spec.degree == 3) alpha = defaults::plugin_alpha_p3;
  if (r.alpha) {
    alpha = *r.alpha;
    if (!(alpha == 0 || (alpha >= 1 && alpha <= defaults::max_alpha)))
      refuse(r.program, "alpha", "0 (no anisotropy limit) or in [1, 1e6] (beyond, the safety net cond <= 1e12 binds)", alpha);
  }
  spec.alpha = alpha;
  spec.any_orientation = r.any_orientation.value_or(r.program != Program::Study && defaults::any_orientation);
  return spec;
}

MetricOptions resolve_metric(const RunRequest& r) {
  MetricOptions m;
  m.spec = resolve_spec(r);
  const Program pr = r.program;
  if (pr == Program::Plugin)
    m.target_triangles = checked(pr, "target", r.target, defaults::plugin_target, 1e-300, kHuge, "> 0 (a number of triangles)");
  else if (pr == Program::Adapt)
    m.target_triangles = checked(pr, "target", r.target, defaults::target, defaults::min_target, defaults::max_target,
                                 "in [10, 5e7]");
  const double scale = pr == Program::Plugin ? r.extent.diameter() : r.extent.size();
  m.hmax = checked(pr, "hmax", r.hmax, scale, 1e-300, kHuge, "> 0 (the largest edge length)");
  m.hmin = checked(pr, "hmin", r.hmin, pr == Program::Plugin ? defaults::hmin * scale : defaults::hmin, 1e-300, kHuge,
                   "> 0 (the smallest edge length)");
  if (!(m.hmin < m.hmax))
    throw SettingsError(fmt::format("need 0 < {} < {} (got {} and {})", option_name(pr, "hmin"), option_name(pr, "hmax"),
                                    m.hmin, m.hmax));
  m.patch_supremum = r.patch.value_or(defaults::patch_supremum);
  const double factor = checked(pr, "diameter", r.diameter, defaults::diameter, 0, kHuge, ">= 0 (0 = off)");
  if (pr != Program::Study && factor > 0 && r.extent.area > 0)
    m.max_diameter = diameter_bound(factor, r.extent.area, m.target_triangles);
  return m;
}

void resolve_regularisation(const RunRequest& r, RunSettings& s) {
  const RegularisationOptions d = r.program == Program::Plugin ? RegularisationOptions{} : default_regularisation(s.metric.spec);
  s.regularisation.grading = checked(r.program, "grading", r.grading, d.grading, 0, kHuge, ">= 0 (0 = off)");
  s.regularisation.lipschitz = checked(r.program, "lipschitz", r.lipschitz, d.lipschitz, 0, kHuge, ">= 0 (0 = off)");
  // A Lipschitz-bounded metric is already graded: BAMG's own isotropic gradation and gmsh's
  // smoothing then only spoil it (H1-P1 alpha=100, lipschitz 0.5: 1.45 -> 1.35, median of 5;
  // ffbamg's default is already "-ratio 0"), so they are off unless asked for.
  // With the diameter constraint they are off for every metric (defaults::gradation).
  s.remesh.gradation = checked(r.program, "gradation", r.gradation, defaults::gradation, 0, kHuge, ">= 0 (< 1.1 disables)");
  s.remesh.smoothing = checked(r.program, "smoothing", r.smoothing, defaults::smoothing, 0, 100);
}

void resolve_optimiser(const RunRequest& r, RunSettings& s) {
  if (r.program == Program::Plugin) return;  // the plugin computes a metric, it does not mesh
  const std::string mode = r.optimize.empty() ? (r.program == Program::Study ? "on" : "auto") : r.optimize;
  const bool auto_ok = r.program == Program::Adapt;
  if (mode != "on" && mode != "off" && !(auto_ok && mode == "auto"))
    throw SettingsError(fmt::format("{} must be {}, got '{}'", option_name(r.program, "optimize"),
                                    auto_ok ? "auto, on or off" : "on or off", mode));
  s.optimize = mode == "on" || (mode == "auto" && s.metric.target_triangles <= defaults::optimize_auto_max);
  s.sliverness_weight = checked(r.program, "sliverness-weight", r.sliverness_weight,
                                default_sliverness_weight(s.metric.spec, r.program), 0, kHuge, ">= 0 (0 = the error alone)");
}

void resolve_loop(const RunRequest& r, RunSettings& s) {
  const Program pr = r.program;
  const bool study = pr == Program::Study;
  LoopSettings& l = s.loop;
  l.iterations = checked(pr, "iterations", r.iterations, study ? defaults::study_iterations : defaults::iterations, 1,
                         study ? defaults::max_study_iterations : defaults::max_iterations);
  l.tolerance = checked(pr, "tolerance", r.tolerance, study ? defaults::study_tolerance : defaults::tolerance, 1e-12, 1,
                        "in (0, 1] (relative, on the triangle count)");
  l.retries = checked(pr, "retries", r.retries, defaults::retries, 0, defaults::max_retries);
  l.initial_resolution = checked(pr, "initial-resolution", r.initial_resolution, 0, 0, defaults::max_initial_resolution);
  const int auto_refinement = s.metric.target_triangles < defaults::refine_background_below ? 1 : 0;
  l.background_refinement = checked(pr, "background-refinement", r.background_refinement, -1, -1,
                                    defaults::max_background_refinement);
  if (l.background_refinement < 0) l.background_refinement = auto_refinement;
  const int auto_quadrature = !study && s.metric.target_triangles >= defaults::quadrature_large_from
                                  ? defaults::quadrature_large
                                  : defaults::quadrature;
  l.quadrature_subdivisions = checked(pr, "quadrature", r.quadrature, auto_quadrature, 1, defaults::max_quadrature);
  s.hmax_factor = checked(pr, "hmax-factor", r.hmax_factor, defaults::hmax_factor, 0, kHuge, ">= 0 (0: the domain's size)");
  s.diameter_factor = checked(pr, "diameter", r.diameter, defaults::diameter, 0, kHuge, ">= 0 (0 = off)");
}

}  // namespace

RegularisationOptions default_regularisation(const MetricSpec& s) {
  const bool stretched_w1p_p1 =
      s.norm == Norm::W1p && s.degree == 1 && (s.alpha == 0 || s.alpha >= defaults::stretched_alpha_from);
  return stretched_w1p_p1 ? RegularisationOptions{0, defaults::lipschitz_stretched}
                          : RegularisationOptions{defaults::grading, 0};
}

double default_sliverness_weight(const MetricSpec& s, Program program) {
  if (program == Program::Adapt) return defaults::sliverness_adapt;
  return s.norm == Norm::W1p && s.degree == 1 ? defaults::sliverness_w1p_p1 : defaults::sliverness_other;
}

double Extent::size() const { return std::max(width, height); }
double Extent::diameter() const { return std::hypot(width, height); }

double smallest_remeshed_size(const Extent& extent) { return defaults::smallest_relative_size * extent.diameter(); }

// adapt: hmin at least the smallest size BAMG realises; a smaller value the user gave is
// raised, and the user is told.
void floor_hmin(const RunRequest& r, RunSettings& s) {
  if (r.program != Program::Adapt) return;
  const double floor = smallest_remeshed_size(r.extent);
  if (s.metric.hmin >= floor) return;
  if (r.hmin)
    s.notes.push_back(fmt::format("--hmin {:g} raised to {:.3g}: BAMG aborts on edges shorter than {:g} of the "
                                  "domain's diagonal",
                                  *r.hmin, floor, defaults::smallest_relative_size));
  s.metric.hmin = floor;
  if (!(s.metric.hmin < s.metric.hmax))
    throw SettingsError(fmt::format("--hmax {:g} is below the smallest edge BAMG realises on this domain ({:.3g})",
                                    s.metric.hmax, floor));
}

RunSettings resolve_settings(const RunRequest& request) {
  RunSettings s;
  s.metric = resolve_metric(request);
  floor_hmin(request, s);
  resolve_regularisation(request, s);
  resolve_optimiser(request, s);
  resolve_loop(request, s);
  return s;
}

double study_hmax(const Extent& extent, double target, double hmax_factor) {
  const double size = extent.size();
  return hmax_factor > 0 ? std::min(size, hmax_factor * std::sqrt(extent.area / target)) : size;
}

std::vector<double> parse_number_list(const std::string& text, std::string_view option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos)
      throw SettingsError(fmt::format("{}: '{}' is not a number", option, item));
    if (!std::isfinite(v)) throw SettingsError(fmt::format("{}: '{}' is not finite", option, item));
    values.push_back(v);
  }
  if (values.empty()) throw SettingsError(fmt::format("{}: give a comma-separated list of numbers", option));
  return values;
}

std::vector<double> parse_targets(const std::string& text, std::string_view option) {
  std::vector<double> t = parse_number_list(text, option);
  std::set<double> seen;
  for (double v : t) {
    if (!(v >= defaults::min_target) || !(v <= defaults::max_study_target))
      throw SettingsError(fmt::format("{}: {} is not a count in [10, 5e6]", option, v));
    if (!seen.insert(v).second)
      throw SettingsError(fmt::format("{}: {} appears twice (the slopes need distinct counts)", option, v));
  }
  return t;
}

std::string option_name(Program program, std::string_view name) {
  return program == Program::Plugin ? std::string(name) : "--" + std::string(name);
}

}  // namespace anisometric
