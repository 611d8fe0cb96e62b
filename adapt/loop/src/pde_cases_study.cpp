// Convergence studies of the PDE cases.
#include "anisometric/adapt/loop/pde_cases_study.hpp"

#include <cairo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/io/atomic_file.hpp"
#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/loop/pde_cases.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/quality.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "anisometric/stopwatch.hpp"

namespace anisometric {
namespace {

const char* norm_label(Norm n) { return n == Norm::Lp ? "L2" : "H1"; }

}  // namespace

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

StudyResult run_study(const StudyOptions& options, std::ostream* log) {
  if (options.targets.empty()) throw std::invalid_argument("study: no target triangle counts");
  for (double t : options.targets)
    if (!(t >= 10) || !(t <= 5e6)) throw std::invalid_argument(fmt::format("study: target {} not in [10, 5e6]", t));
  if (options.degree < 1 || options.degree > 3) throw std::invalid_argument("study: degree must be 1, 2 or 3");
  if (options.iterations < 1 || options.iterations > 50) throw std::invalid_argument("study: iterations must be in 1..50");
  for (auto [name, v] : {std::pair{"grading", options.grading}, std::pair{"lipschitz", options.lipschitz}})
    if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("study: {} must be >= 0 (0 = off), got {}", name, v));
  if (options.remesher != "gmsh" && options.remesher != "ffbamg")
    throw std::invalid_argument(fmt::format("study: unknown remesher '{}' (gmsh or ffbamg)", options.remesher));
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
  const BoundingBox& box = problem.domain.bounds();

  for (double target : options.targets) {
    AdaptOptions ao;
    ao.metric.spec.norm = options.norm;
    ao.metric.spec.p = 2;
    ao.metric.spec.degree = options.degree;
    ao.metric.spec.alpha = options.alpha;
    ao.metric.target_triangles = target;
    ao.metric.hmax = study_hmax({box.width(), box.height(), problem.domain.area()}, target, options.hmax_factor);
    if (options.diameter_factor > 0)
      ao.metric.max_diameter = diameter_bound(options.diameter_factor,
                                              problem.domain.area() > 0 ? problem.domain.area() : box.width() * box.height(), target);
    ao.iterations = options.iterations;
    ao.target_tolerance = options.tolerance;
    ao.compute_errors = false;  // interpolation errors are not wanted here; true errors below
    // the mesh follows from u_h alone: the optimiser (if on) uses the recovered derivatives
    ao.optimize_edges = ao.relocate_vertices = ao.optimize_from_derivatives = options.optimize;
    ao.sliverness_weight = options.sliverness_weight;
    ao.grading = options.grading;
    ao.lipschitz = options.lipschitz;
    StudyRow row;
    row.mesh = "adapted";
    row.target = target;
    auto observer = [&](PassResult& p) {
      const auto& rec = solver->last();
      if (!rec || rec->vertices != p.vertices || rec->triangles != p.triangles)
        throw std::logic_error("study: the last solve is not on the pass's mesh");
      const auto t0 = Clock::now();
      const SolutionErrors e = solver->errors(p.mesh, rec->u, options.quadrature);
      row.triangles = p.triangles;
      row.vertices = p.vertices;
      row.dofs = rec->stats.num_dofs;
      row.l2 = e.l2;
      row.h1 = e.h1;
      row.interp_l2 = e.interp_l2;
      row.interp_h1 = e.interp_h1;
      row.passes = p.index;
      row.S = p.quality.S;
      row.rho = p.quality.rho;
      row.sigma = p.quality.sigma;
      row.regularise += p.seconds.regularise;
      row.solve = rec->seconds;
      row.assembly = rec->stats.assembly_seconds;
      row.factorise = rec->stats.factorise_seconds + rec->stats.solve_seconds;
      row.recover = std::max(0.0, p.seconds.derivatives - rec->seconds);
      row.metric = p.seconds.metric;
      row.remesh = p.seconds.remesh;
      row.errors = since(t0);
      row.total = p.seconds.total() + row.errors;
      if (log)
        *log << fmt::format("  target {:>7g} pass {}: {:>7} triangles, {:>7} dofs  L2 {:.4e}  H1 {:.4e}  (interpolant {:.3e} {:.3e}; "
                            "S {:.2f} rho {:.2f} sigma {:.2f}; {:.2f} s)\n",
                            target, p.index, p.triangles, row.dofs, e.l2, e.h1, e.interp_l2, e.interp_h1, row.S, row.rho, row.sigma,
                            row.total)
             << std::flush;
    };
    run_adaptation(problem, ao, *remesher, observer);
    result.rows.push_back(row);

    if (options.uniform) {
      StudyRow u;
      u.mesh = "uniform";
      u.target = target;
      const TriangleMesh mesh = pde.uniform_mesh(static_cast<int>(std::lround(target)));
      auto t0 = Clock::now();
      const FeFunction uh = solver->solve(mesh, options.degree);
      u.solve = since(t0);
      t0 = Clock::now();
      const SolutionErrors e = solver->errors(mesh, uh, options.quadrature);
      u.errors = since(t0);
      u.triangles = mesh.num_triangles();
      u.vertices = mesh.num_vertices();
      u.dofs = solver->last()->stats.num_dofs;
      u.assembly = solver->last()->stats.assembly_seconds;
      u.factorise = solver->last()->stats.factorise_seconds + solver->last()->stats.solve_seconds;
      u.l2 = e.l2;
      u.h1 = e.h1;
      u.interp_l2 = e.interp_l2;
      u.interp_h1 = e.interp_h1;
      {
        double s2 = 0;  // the same S = sqrt(mean S(T)^2) as the adapted rows (Euclidean)
        for (const auto& t : mesh.triangles) {
          const double st = sliverness(mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                                       mesh.vertices[static_cast<std::size_t>(t[2])]);
          s2 += st * st;
        }
        u.S = mesh.num_triangles() > 0 ? std::sqrt(s2 / static_cast<double>(mesh.num_triangles())) : 0;
        u.rho = u.sigma = NAN;  // no metric on a uniform mesh
      }
      u.total = u.solve + u.errors;
      if (log)
        *log << fmt::format("  target {:>7g} uniform: {:>7} triangles, {:>7} dofs  L2 {:.4e}  H1 {:.4e}  (interpolant {:.3e} {:.3e})\n", target,
                            u.triangles, u.dofs, e.l2, e.h1, e.interp_l2, e.interp_h1)
             << std::flush;
      result.rows.push_back(u);
    }
  }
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
                       r.options.case_name, norm_label(r.options.norm), r.options.degree, r.options.alpha, w.mesh, w.target,
                       w.triangles, w.vertices, w.dofs, w.l2, w.h1, w.interp_l2, w.interp_h1, w.passes, w.solve, w.assembly, w.factorise, w.recover,
                       w.metric, w.remesh, w.errors, w.total, opt(w.S), opt(w.rho), opt(w.sigma), w.regularise, r.options.grading,
                       r.options.lipschitz, r.options.remesher, r.options.remesh.gradation, r.options.remesh.smoothing,
                       r.options.optimize ? "on" : "off", r.options.optimize ? r.options.sliverness_weight : 0.0);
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
      r.options.case_name, norm_label(r.options.norm), r.options.degree, s(r.adapted_l2), s(r.uniform_l2), r.optimal_l2,
      s(r.adapted_h1), s(r.uniform_h1), r.optimal_h1);
}

void write_study_png(const std::filesystem::path& path, const StudyResult& r) {
  const bool l2 = r.options.norm == Norm::Lp;
  struct Series {
    std::vector<double> n, e;
  } adapted, uniform;
  for (const StudyRow& w : r.rows) {
    Series& s = w.mesh == "adapted" ? adapted : uniform;
    const double e = l2 ? w.l2 : w.h1;
    if (w.triangles > 0 && e > 0) s.n.push_back(static_cast<double>(w.triangles)), s.e.push_back(e);
  }
  if (adapted.n.empty() && uniform.n.empty()) throw std::invalid_argument("study: nothing to plot");
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const Series* s : {&adapted, &uniform})
    for (std::size_t i = 0; i < s->n.size(); ++i) {
      xmin = std::min(xmin, std::log10(s->n[i])), xmax = std::max(xmax, std::log10(s->n[i]));
      ymin = std::min(ymin, std::log10(s->e[i])), ymax = std::max(ymax, std::log10(s->e[i]));
    }
  xmin = std::floor(xmin * 4 - 0.4) / 4, xmax = std::ceil(xmax * 4 + 0.4) / 4;
  ymin = std::floor(ymin * 4 - 0.4) / 4, ymax = std::ceil(ymax * 4 + 0.4) / 4;
  if (xmax - xmin < 0.5) xmax = xmin + 0.5;
  if (ymax - ymin < 0.5) ymax = ymin + 0.5;

  const int width = 960, height = 720;
  const double left = 110, right = 30, top = 60, bottom = 80;
  const double pw = width - left - right, ph = height - top - bottom;
  auto X = [&](double lx) { return left + (lx - xmin) / (xmax - xmin) * pw; };
  auto Y = [&](double ly) { return top + (ymax - ly) / (ymax - ymin) * ph; };
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // grid and ticks: decades labelled, 2..9 minor
  cairo_set_line_width(cr, 1);
  auto grid = [&](bool vertical, double lo, double hi) {
    for (int d = static_cast<int>(std::floor(lo)); d <= static_cast<int>(std::ceil(hi)); ++d)
      for (int m = 1; m <= 9; ++m) {
        const double v = d + std::log10(static_cast<double>(m));
        if (v < lo - 1e-9 || v > hi + 1e-9) continue;
        const double g = m == 1 ? 0.80 : 0.92;
        cairo_set_source_rgb(cr, g, g, g);
        if (vertical) cairo_move_to(cr, X(v), top), cairo_line_to(cr, X(v), top + ph);
        else cairo_move_to(cr, left, Y(v)), cairo_line_to(cr, left + pw, Y(v));
        cairo_stroke(cr);
        if (m == 1 || (hi - lo < 2.6 && (m == 2 || m == 5))) {
          const std::string label = m == 1 ? fmt::format("1e{}", d) : fmt::format("{}e{}", m, d);
          cairo_set_source_rgb(cr, 0, 0, 0);
          cairo_set_font_size(cr, 15);
          cairo_text_extents_t ext;
          cairo_text_extents(cr, label.c_str(), &ext);
          if (vertical) cairo_move_to(cr, X(v) - ext.width / 2, top + ph + 22);
          else cairo_move_to(cr, left - ext.width - 8, Y(v) + ext.height / 2);
          cairo_show_text(cr, label.c_str());
        }
      }
  };
  grid(true, xmin, xmax);
  grid(false, ymin, ymax);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_stroke(cr);

  cairo_save(cr);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_clip(cr);
  // optimal slope through the centre of the adapted points (or the uniform ones)
  const double optimal = l2 ? r.optimal_l2 : r.optimal_h1;
  const Series& anchor = adapted.n.empty() ? uniform : adapted;
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < anchor.n.size(); ++i) cx += std::log10(anchor.n[i]), cy += std::log10(anchor.e[i]);
  cx /= anchor.n.size(), cy /= anchor.n.size();
  const double dash[] = {10, 6};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, X(xmin), Y(cy + optimal * (xmin - cx)));
  cairo_line_to(cr, X(xmax), Y(cy + optimal * (xmax - cx)));
  cairo_stroke(cr);
  if (!uniform.n.empty() && !adapted.n.empty()) {  // the same slope through the uniform points, fainter
    double ux = 0, uy = 0;
    for (std::size_t i = 0; i < uniform.n.size(); ++i) ux += std::log10(uniform.n[i]), uy += std::log10(uniform.e[i]);
    ux /= uniform.n.size(), uy /= uniform.n.size();
    cairo_set_source_rgb(cr, 0.65, 0.65, 0.65);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, X(xmin), Y(uy + optimal * (xmin - ux)));
    cairo_line_to(cr, X(xmax), Y(uy + optimal * (xmax - ux)));
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  auto draw = [&](const Series& s, double rr, double gg, double bb, bool squares) {
    if (s.n.empty()) return;
    cairo_set_source_rgb(cr, rr, gg, bb);
    cairo_set_line_width(cr, 2.5);
    for (std::size_t i = 0; i < s.n.size(); ++i) {
      const double x = X(std::log10(s.n[i])), y = Y(std::log10(s.e[i]));
      i == 0 ? cairo_move_to(cr, x, y) : cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    for (std::size_t i = 0; i < s.n.size(); ++i) {
      const double x = X(std::log10(s.n[i])), y = Y(std::log10(s.e[i]));
      if (squares) cairo_rectangle(cr, x - 5, y - 5, 10, 10);
      else cairo_arc(cr, x, y, 5.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  };
  draw(uniform, 0.84, 0.24, 0.16, true);
  draw(adapted, 0.12, 0.38, 0.75, false);
  cairo_restore(cr);

  // labels
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 20);
  const std::string title = fmt::format("{}: P{}, metric {}{}", r.options.case_name, r.options.degree, norm_label(r.options.norm),
                                        r.options.alpha > 0 ? fmt::format(" (alpha {})", r.options.alpha) : "");
  cairo_move_to(cr, left, 38);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, 17);
  const std::string xlabel = "number of triangles N";
  cairo_text_extents_t ext;
  cairo_text_extents(cr, xlabel.c_str(), &ext);
  cairo_move_to(cr, left + pw / 2 - ext.width / 2, height - 22);
  cairo_show_text(cr, xlabel.c_str());
  const std::string ylabel = l2 ? "||u - u_h||_L2" : "|u - u_h|_H1";
  cairo_text_extents(cr, ylabel.c_str(), &ext);
  cairo_save(cr);
  cairo_move_to(cr, 30, top + ph / 2 + ext.width / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, ylabel.c_str());
  cairo_restore(cr);

  // legend (top right)
  const Slope& fa = l2 ? r.adapted_l2 : r.adapted_h1;
  const Slope& fu = l2 ? r.uniform_l2 : r.uniform_h1;
  struct Entry {
    std::string text;
    double rgb[3];
    int kind;  // 0 circle, 1 square, 2 dashed
  };
  std::vector<Entry> entries;
  if (!adapted.n.empty())
    entries.push_back({fa.points >= 2 ? fmt::format("adapted (fitted slope {:.2f})", fa.slope) : "adapted", {0.12, 0.38, 0.75}, 0});
  if (!uniform.n.empty())
    entries.push_back({fu.points >= 2 ? fmt::format("uniform (fitted slope {:.2f})", fu.slope) : "uniform", {0.84, 0.24, 0.16}, 1});
  entries.push_back({fmt::format("optimal slope N^{:.1f}", optimal), {0.25, 0.25, 0.25}, 2});
  cairo_set_font_size(cr, 16);
  double lw = 0;
  for (const Entry& e : entries) {
    cairo_text_extents(cr, e.text.c_str(), &ext);
    lw = std::max(lw, ext.width);
  }
  const double bx = left + pw - lw - 70, by = top + 12, bh = 26.0 * entries.size() + 10;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, bx, by, lw + 60, bh);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const double y = by + 22 + 26.0 * i;
    cairo_set_source_rgb(cr, e.rgb[0], e.rgb[1], e.rgb[2]);
    if (e.kind == 2) {
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 2);
    } else {
      cairo_set_line_width(cr, 2.5);
    }
    cairo_move_to(cr, bx + 8, y - 5);
    cairo_line_to(cr, bx + 42, y - 5);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (e.kind == 0) cairo_arc(cr, bx + 25, y - 5, 5, 0, 2 * M_PI), cairo_fill(cr);
    if (e.kind == 1) cairo_rectangle(cr, bx + 20, y - 10, 10, 10), cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, bx + 50, y);
    cairo_show_text(cr, e.text.c_str());
  }

  cairo_destroy(cr);
  cairo_surface_flush(surface);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  write_atomically(path, [&](const std::filesystem::path& temp) {
    status = cairo_surface_write_to_png(surface, temp.string().c_str());
    if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(cairo_status_to_string(status));
  });
  cairo_surface_destroy(surface);
}

}  // namespace anisometric
