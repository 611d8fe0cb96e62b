// Convergence studies of the PDE cases.
#include "anisometric/adapt/loop/pde_cases_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "anisometric/adapt/io/atomic_file.hpp"
#include "anisometric/adapt/io/loglog_plot.hpp"
#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/loop/pde_cases.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/quality.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "anisometric/stopwatch.hpp"

namespace anisometric {
Slope fit_slope(const std::vector<double>& n, const std::vector<double>& e) {
  if (n.size() != e.size()) throw std::invalid_argument("fit_slope: sizes differ");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!(n[i] > 0) || !(e[i] > 0) || !std::isfinite(n[i]) || !std::isfinite(e[i])) continue;
    const double x = std::log(n[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
    ++k;
  }
  Slope s;
  s.points = k;
  const double d = k * sxx - sx * sx;
  if (k < 2 || !(d > 1e-12 * k * sxx)) return s;  // slope 0 with points < 2: nothing to fit
  s.slope = (k * sxy - sx * sy) / d;
  s.intercept = (sy - s.slope * sx) / k;
  return s;
}

namespace {

void check_study_options(const StudyOptions& options) {
  if (options.targets.empty()) throw std::invalid_argument("study: no target triangle counts");
  for (double t : options.targets)
    if (!(t >= 10) || !(t <= 5e6)) throw std::invalid_argument(fmt::format("study: target {} not in [10, 5e6]", t));
  if (options.degree < 1 || options.degree > 3) throw std::invalid_argument("study: degree must be 1, 2 or 3");
  if (options.iterations < 1 || options.iterations > 50) throw std::invalid_argument("study: iterations must be in 1..50");
  for (auto [name, v] : {std::pair{"grading", options.regularisation.grading}, std::pair{"lipschitz", options.regularisation.lipschitz}})
    if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("study: {} must be >= 0 (0 = off), got {}", name, v));
  if (options.remesher != "gmsh" && options.remesher != "ffbamg")
    throw std::invalid_argument(fmt::format("study: unknown remesher '{}' (gmsh or ffbamg)", options.remesher));
}

// The loop's options for one target: the study's metric, hmax and diameter scaled to the
// target, no interpolation errors (the true errors are measured by the observer).
AdaptOptions adapt_options_for(const StudyOptions& options, const Domain& domain, double target) {
  const BoundingBox& box = domain.bounds();
  const double area = domain.area() > 0 ? domain.area() : box.width() * box.height();
  AdaptOptions ao;
  ao.metric.spec = {options.norm, 2, options.degree, options.alpha};
  ao.metric.target_triangles = target;
  const Extent extent{box.width(), box.height(), domain.area()};
  ao.metric.hmax = study_hmax(extent, target, options.hmax_factor);
  ao.metric.hmin = std::max(ao.metric.hmin, smallest_remeshed_size(extent));
  if (options.diameter_factor > 0) ao.metric.max_diameter = diameter_bound(options.diameter_factor, area, target);
  ao.loop.iterations = options.iterations;
  ao.loop.target_tolerance = options.tolerance;
  ao.loop.compute_errors = false;
  // the mesh follows from u_h alone: the optimiser (if on) uses the recovered derivatives
  ao.optimiser = options.optimiser;
  ao.loop.optimize_from_derivatives = options.optimiser.enabled();
  ao.regularisation = options.regularisation;
  return ao;
}

// The row of one pass of the adapted run (each pass overwrites the previous one's).
void record_pass(StudyRow& row, const PassResult& p, const PdeCaseSolver::Record& rec, const SolutionErrors& e) {
  row.triangles = p.triangles;
  row.vertices = p.vertices;
  row.dofs = rec.stats.num_dofs;
  row.l2 = e.l2, row.h1 = e.h1;
  row.interp_l2 = e.interp_l2, row.interp_h1 = e.interp_h1;
  row.passes = p.index;
  row.S = p.quality.S, row.rho = p.quality.rho, row.sigma = p.quality.sigma;
  row.regularise += p.seconds.regularise;
  row.solve = rec.seconds;
  row.assembly = rec.stats.assembly_seconds;
  row.factorise = rec.stats.factorise_seconds + rec.stats.solve_seconds;
  row.recover = std::max(0.0, p.seconds.derivatives - rec.seconds);
  row.metric = p.seconds.metric;
  row.remesh = p.seconds.remesh;
}

StudyRow adapted_row(const StudyOptions& options, const AdaptProblem& problem, PdeCaseSolver& solver, Remesher& remesher,
                     double target, std::ostream* log) {
  StudyRow row;
  row.mesh = "adapted";
  row.target = target;
  auto observer = [&](PassResult& p) {
    const auto& rec = solver.last();
    if (!rec || rec->vertices != p.vertices || rec->triangles != p.triangles)
      throw std::logic_error("study: the last solve is not on the pass's mesh");
    const auto t0 = Clock::now();
    const SolutionErrors e = solver.errors(p.mesh, rec->u, options.quadrature);
    record_pass(row, p, *rec, e);
    row.errors = since(t0);
    row.total = p.seconds.total() + row.errors;
    if (log)
      *log << fmt::format("  target {:>7g} pass {}: {:>7} triangles, {:>7} dofs  L2 {:.4e}  H1 {:.4e}  (interpolant {:.3e} {:.3e}; "
                          "S {:.2f} rho {:.2f} sigma {:.2f}; {:.2f} s)\n",
                          target, p.index, p.triangles, row.dofs, e.l2, e.h1, e.interp_l2, e.interp_h1, row.S, row.rho, row.sigma,
                          row.total)
           << std::flush;
  };
  run_adaptation(problem, adapt_options_for(options, problem.domain, target), remesher, observer);
  return row;
}

// S = sqrt(mean S(T)^2) with the Euclidean sliverness, as on the adapted rows.
double euclidean_sliverness(const TriangleMesh& mesh) {
  double s2 = 0;
  for (const auto& t : mesh.triangles) {
    const double st = sliverness(mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                                 mesh.vertices[static_cast<std::size_t>(t[2])]);
    s2 += st * st;
  }
  return mesh.num_triangles() > 0 ? std::sqrt(s2 / static_cast<double>(mesh.num_triangles())) : 0;
}

StudyRow uniform_row(const StudyOptions& options, const fem::PdeCase& pde, PdeCaseSolver& solver, double target,
                     std::ostream* log) {
  StudyRow u;
  u.mesh = "uniform";
  u.target = target;
  const TriangleMesh mesh = pde.uniform_mesh(static_cast<int>(std::lround(target)));
  auto t0 = Clock::now();
  const FeFunction uh = solver.solve(mesh, options.degree);
  u.solve = since(t0);
  t0 = Clock::now();
  const SolutionErrors e = solver.errors(mesh, uh, options.quadrature);
  u.errors = since(t0);
  u.triangles = mesh.num_triangles();
  u.vertices = mesh.num_vertices();
  u.dofs = solver.last()->stats.num_dofs;
  u.assembly = solver.last()->stats.assembly_seconds;
  u.factorise = solver.last()->stats.factorise_seconds + solver.last()->stats.solve_seconds;
  u.l2 = e.l2, u.h1 = e.h1;
  u.interp_l2 = e.interp_l2, u.interp_h1 = e.interp_h1;
  u.S = euclidean_sliverness(mesh);
  u.rho = u.sigma = NAN;  // no metric on a uniform mesh
  u.total = u.solve + u.errors;
  if (log)
    *log << fmt::format("  target {:>7g} uniform: {:>7} triangles, {:>7} dofs  L2 {:.4e}  H1 {:.4e}  (interpolant {:.3e} {:.3e})\n",
                        target, u.triangles, u.dofs, e.l2, e.h1, e.interp_l2, e.interp_h1)
         << std::flush;
  return u;
}

void fit_slopes(StudyResult& result) {
  auto fit = [&](const char* kind, bool l2) {
    std::vector<double> n, e;
    for (const StudyRow& r : result.rows)
      if (r.mesh == kind) n.push_back(static_cast<double>(r.triangles)), e.push_back(l2 ? r.l2 : r.h1);
    return fit_slope(n, e);
  };
  result.adapted_l2 = fit("adapted", true);
  result.adapted_h1 = fit("adapted", false);
  result.uniform_l2 = fit("uniform", true);
  result.uniform_h1 = fit("uniform", false);
}

}  // namespace

StudyResult run_study(const StudyOptions& options, std::ostream* log) {
  check_study_options(options);
  StudyResult result;
  result.options = options;
  result.optimal_l2 = -(options.degree + 1) / 2.0;
  result.optimal_h1 = -options.degree / 2.0;
  const fem::PdeCase pde = fem::pde_case(options.case_name);
  auto solver = std::make_shared<PdeCaseSolver>(pde);
  const AdaptProblem problem = make_pde_problem(solver);
  std::unique_ptr<Remesher> remesher =
      options.remesher == "ffbamg" ? make_ffbamg_remesher(options.remesh) : make_gmsh_bamg_remesher(options.remesh);
  // (referencing gmsh_fix also links the rotated-metric fix into every program using this)
  if (log && gmsh_fix::compiled_in() && !gmsh_fix::active())
    *log << "  WARNING: the gmsh < 4.9 rotated-metric fix is NOT active (link the program with -rdynamic)\n";
  for (double target : options.targets) {
    result.rows.push_back(adapted_row(options, problem, *solver, *remesher, target, log));
    if (options.uniform) result.rows.push_back(uniform_row(options, pde, *solver, target, log));
  }
  fit_slopes(result);
  return result;
}

namespace {
void write_study_rows(const std::filesystem::path& path, const StudyResult& r) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("study: cannot write " + path.string());
  out << "case,metric_norm,degree,alpha,mesh,target,triangles,vertices,dofs,l2_error,h1_error,interp_l2,interp_h1,passes,"
         "solve_s,assembly_s,factorise_solve_s,recover_s,metric_s,remesh_s,errors_s,pass_total_s,"
         "S,rho,sigma,regularise_passes_s,grading,lipschitz,remesher,gradation,smoothing,optimize,sliverness_weight\n";
  auto opt = [](double v) { return std::isfinite(v) ? fmt::format("{:.4f}", v) : std::string(); };
  for (const StudyRow& w : r.rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{:.10e},{:.10e},{:.6e},{:.6e},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},"
                       "{},{},{},{:.4f},{},{},{},{},{},{},{}\n",
                       r.options.case_name, norm_name(r.options.norm, 2), r.options.degree, r.options.alpha, w.mesh, w.target,
                       w.triangles, w.vertices, w.dofs, w.l2, w.h1, w.interp_l2, w.interp_h1, w.passes, w.solve, w.assembly, w.factorise, w.recover,
                       w.metric, w.remesh, w.errors, w.total, opt(w.S), opt(w.rho), opt(w.sigma), w.regularise, r.options.regularisation.grading,
                       r.options.regularisation.lipschitz, r.options.remesher, r.options.remesh.gradation, r.options.remesh.smoothing,
                       r.options.optimiser.enabled() ? "on" : "off",
                       r.options.optimiser.enabled() ? r.options.optimiser.sliverness_weight : 0.0);
  if (!out) throw std::runtime_error("study: error writing " + path.string());
}
}  // namespace

void write_study_csv(const std::filesystem::path& path, const StudyResult& r) {
  write_atomically(path, [&](const std::filesystem::path& temp) { write_study_rows(temp, r); });
}

std::string describe_slopes(const StudyResult& r) {
  auto s = [](const Slope& x) { return x.points >= 2 ? fmt::format("{:+.3f}", x.slope) : std::string("n/a"); };
  return fmt::format(
      "fitted slopes of log(error) vs log(triangles), {} {} P{}:\n"
      "  L2: adapted {} uniform {} (optimal {:+.2f})\n"
      "  H1: adapted {} uniform {} (optimal {:+.2f})\n",
      r.options.case_name, norm_name(r.options.norm, 2), r.options.degree, s(r.adapted_l2), s(r.uniform_l2), r.optimal_l2,
      s(r.adapted_h1), s(r.uniform_h1), r.optimal_h1);
}

namespace {

// The point through which a line of the optimal slope is drawn: the centre (in log-log) of the
// series' points.
ReferenceLine line_through(const PlotSeries& s, double slope, Rgb colour, double width, std::string label) {
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) cx += std::log10(s.x[i]), cy += std::log10(s.y[i]);
  const double n = static_cast<double>(s.x.size());
  return {slope, std::pow(10.0, cx / n), std::pow(10.0, cy / n), colour, width, std::move(label)};
}

}  // namespace

void write_study_png(const std::filesystem::path& path, const StudyResult& r) {
  const bool l2 = r.options.norm == Norm::Lp;
  const Slope& fa = l2 ? r.adapted_l2 : r.adapted_h1;
  const Slope& fu = l2 ? r.uniform_l2 : r.uniform_h1;
  PlotSeries adapted{{}, {}, {0.12, 0.38, 0.75}, false,
                     fa.points >= 2 ? fmt::format("adapted (fitted slope {:.2f})", fa.slope) : "adapted"};
  PlotSeries uniform{{}, {}, {0.84, 0.24, 0.16}, true,
                     fu.points >= 2 ? fmt::format("uniform (fitted slope {:.2f})", fu.slope) : "uniform"};
  for (const StudyRow& w : r.rows) {
    PlotSeries& s = w.mesh == "adapted" ? adapted : uniform;
    const double e = l2 ? w.l2 : w.h1;
    if (w.triangles > 0 && e > 0) s.x.push_back(static_cast<double>(w.triangles)), s.y.push_back(e);
  }
  if (adapted.x.empty() && uniform.x.empty()) throw std::invalid_argument("study: nothing to plot");
  LogLogPlot plot;
  plot.title = fmt::format("{}: P{}, metric {}{}", r.options.case_name, r.options.degree, norm_name(r.options.norm, 2),
                           r.options.alpha > 0 ? fmt::format(" (alpha {})", r.options.alpha) : "");
  plot.x_label = "number of triangles N";
  plot.y_label = l2 ? "||u - u_h||_L2" : "|u - u_h|_H1";
  // the optimal slope through the centre of the adapted points (or the uniform ones), and
  // the same slope through the uniform points, fainter
  const double optimal = l2 ? r.optimal_l2 : r.optimal_h1;
  plot.lines.push_back(line_through(adapted.x.empty() ? uniform : adapted, optimal, {0.25, 0.25, 0.25}, 2,
                                    fmt::format("optimal slope N^{:.1f}", optimal)));
  if (!uniform.x.empty() && !adapted.x.empty()) plot.lines.push_back(line_through(uniform, optimal, {0.65, 0.65, 0.65}, 1.5, ""));
  plot.series = {std::move(adapted), std::move(uniform)};
  write_loglog_png(path, plot);
}

}  // namespace anisometric
