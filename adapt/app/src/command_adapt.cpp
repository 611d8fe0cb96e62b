// `anisometric adapt`: the standalone adaptation program.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <regex>

#include <fmt/format.h>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/app/command_line.hpp"
#include "anisometric/adapt/app/commands.hpp"
#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/adapt/io/mesh_io.hpp"
#include "anisometric/adapt/io/mesh_picture.hpp"
#include "anisometric/adapt/io/staged_output.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/adapt/app/summary_json.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/adapt/io/vtk_output.hpp"
#include "anisometric/expression.hpp"
#include "anisometric/function_check.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "anisometric/stopwatch.hpp"

namespace anisometric::cli {

namespace {

namespace fs = std::filesystem;

struct BadInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The command line as typed; the values whose defaults depend on the metric or the domain go
// to `request` (resolved by resolve_settings, run_settings.hpp).
struct Settings {
  std::string function, case_name, mesh_file, field_name, domain_text;
  std::string out = "adapt_out";
  std::string output_mesh;
  bool recover = false;
  bool no_errors = false;
  bool no_swaps = false;
  bool no_moves = false;
  bool quiet = false;
  bool accept_count_miss = false;
  int gmsh_verbosity = 0;
  std::string colour_by = "auto";
  std::string remesher = "gmsh";
  RunRequest request;
};

// The values typed for the options of `request` (read into `request` once parsed).
struct TypedValues {
  double p = 0, alpha = 0, target = 0, hmin = 0, hmax = 0, tolerance = 0, gradation = 0, sliverness_weight = 0;
  double diameter = 0;
  bool patch = false, any_orientation = false;
  double grading = 0, lipschitz = 0;
  int iterations = 0, retries = 0, smoothing = 0, initial_resolution = 0, background_refinement = 0, quadrature = 0;
};

std::vector<DataArray> point_arrays(const PassResult& p, int order) {
  std::vector<DataArray> a;
  if (!p.field.empty()) a.push_back({"field", 1, p.field, {}});
  DataArray m{"metric", 9, {}, {"h11", "h12", "h13", "h21", "h22", "h23", "h31", "h32", "h33"}};
  m.values.reserve(9 * p.metric.size());
  for (const Sym2& h : p.metric) m.values.insert(m.values.end(), {h.a, h.b, 0, h.b, h.c, 0, 0, 0, 0});
  a.push_back(std::move(m));
  DataArray d{fmt::format("d{}f", order), order + 1, p.derivatives.values, {}};
  for (int i = 0; i <= order; ++i)  // f_xx, f_xy, f_yy / f_xxx, ... / f_xxxx, ...
    d.component_names.push_back("f_" + std::string(static_cast<std::size_t>(order - i), 'x') +
                                std::string(static_cast<std::size_t>(i), 'y'));
  if (d.values.size() == p.mesh.num_vertices() * static_cast<std::size_t>(order + 1)) a.push_back(std::move(d));
  return a;
}

std::vector<DataArray> cell_arrays(const PassResult& p) {
  std::vector<DataArray> a;
  if (!p.local_error.empty()) a.push_back({"local_error", 1, p.local_error, {}});
  a.push_back({"S", 1, p.triangle_quality.sliverness, {}});
  a.push_back({"rho", 1, p.triangle_quality.rho, {}});
  a.push_back({"log_size", 1, p.triangle_quality.log_size, {}});
  return a;
}

std::string format_pass(const PassResult& p, double target, bool has_exact, int degree) {
  std::string s = fmt::format("pass {}: {} triangles ({:+.1f}% of {}), {} vertices", p.index, p.triangles,
                              100.0 * (static_cast<double>(p.triangles) / target - 1), target, p.vertices);
  if (p.remeshings > 1) s += fmt::format(" [{} remeshings]", p.remeshings);
  if (p.edge_swaps + p.vertex_moves > 0) s += fmt::format(", {} edge swaps, {} vertex moves", p.edge_swaps, p.vertex_moves);
  if (p.has_solution_errors)
    s += fmt::format("\n  solution (P{} finite elements): ||u - u_h||_L2 {:.4g}  |u - u_h|_H1 {:.4g}", degree, p.solution_l2,
                     p.solution_h1);
  if (has_exact && p.has_errors)
    s += fmt::format("\n  interpolation errors  L2-P1 {:.4g}  H1-P1 {:.4g}  L2-P2 {:.4g}  H1-P2 {:.4g}", p.errors.L2_P1, p.errors.H1_P1,
                     p.errors.L2_P2, p.errors.H1_P2);
  if (has_exact && p.has_errors && p.errors.has_p3)
    s += fmt::format("  L2-P3 {:.4g}  H1-P3 {:.4g}", p.errors.L2_P3, p.errors.H1_P3);
  s += fmt::format("\n  quality S {:.3f}  rho {:.3f}  sigma {:.3f}", p.quality.S, p.quality.rho, p.quality.sigma);
  s += fmt::format("\n  time    {:.2f} s: derivatives {:.3f}, metric {:.3f}, regularise {:.3f}, remesh {:.3f}, errors {:.3f}, output {:.3f}",
                   p.seconds.total(), p.seconds.derivatives, p.seconds.metric, p.seconds.regularise, p.seconds.remesh,
                   p.seconds.errors, p.seconds.output);
  if (!p.remesh_note.empty()) s += "\n  warning: " + p.remesh_note;
  return s;
}

// A final count outside --tolerance of --target (the size bounds can forbid it: --hmin 0.5
// on [-1,1]^2 leaves room for ~40 triangles, not 500): a warning and exit status 3, or 0
// with --accept-count-miss. The outputs are written either way.
int count_miss_status(bool accept, const Domain& domain, const MetricOptions& m, double tolerance, std::size_t triangles) {
  const double target = m.target_triangles;
  const double miss = static_cast<double>(triangles) / target - 1;
  if (std::fabs(miss) <= tolerance) return 0;
  const BoundingBox& b = domain.bounds();
  const double area = domain.area() > 0 ? domain.area() : b.width() * b.height();
  // equilateral triangles of side h have area sqrt(3)/4 h^2
  const double most = 4 / std::sqrt(3.0) * area / (m.hmin * m.hmin), least = 4 / std::sqrt(3.0) * area / (m.hmax * m.hmax);
  std::string why = "the remesher did not meet it";
  if (target > 0.5 * most) why = fmt::format("--hmin {} leaves room for about {:.0f} triangles at most", m.hmin, most);
  else if (target < 2 * least) why = fmt::format("--hmax {} needs about {:.0f} triangles at least", m.hmax, least);
  std::cerr << fmt::format("anisometric adapt: warning: the final mesh has {} triangles, {:+.0f}% of --target {} (tolerance "
                           "{:g}%): {}{}\n",
                           triangles, 100 * miss, target, 100 * tolerance, why,
                           accept ? "" : " (exit status 3; --accept-count-miss accepts it)");
  return accept ? 0 : 3;
}

std::string caret_message(const std::string& text, const ExpressionError& e) {
  return fmt::format("malformed --function: {}\n  {}\n  {}^", e.what(), text, std::string(std::min(e.position(), text.size()), ' '));
}

using SolutionErrorsFn = std::function<std::optional<SolutionErrors>(const TriangleMesh&, const QuadratureOptions&)>;

// What the run adapts to, validated.
struct Source {
  AdaptProblem problem;
  std::string label;
  SolutionErrorsFn solution_errors;  // PDE cases: the true errors of u_h on a mesh (empty otherwise)
};

Source from_function(const Settings& s) {
  Source src;
  try {
    src.problem.exact = parse_expression(s.function);
  } catch (const ExpressionError& e) {
    throw BadInput(caret_message(s.function, e));
  }
  src.label = s.function;
  src.problem.domain = Domain::parse(s.domain_text.empty() ? "square" : s.domain_text);
  return src;
}

Source from_case(const Settings& s) {
  const TestCase* c = test_cases().find(s.case_name);
  if (!c) {
    std::string names;
    for (const TestCase& t : test_cases().all()) names += (names.empty() ? "" : ", ") + t.name;
    throw BadInput(fmt::format("unknown case '{}' (known: {}; --case list describes them)", s.case_name, names));
  }
  Source src;
  src.problem.exact = c->exact;
  src.problem.solve = c->solve;
  src.solution_errors = c->solution_errors;
  src.problem.domain = s.domain_text.empty() ? c->domain() : Domain::parse(s.domain_text);
  src.label = "case " + c->name + ": " + c->description;
  return src;
}

Source from_mesh(const Settings& s) {
  MeshData data;
  try {
    data = read_mesh(s.mesh_file);
  } catch (const std::exception& e) {
    throw BadInput(e.what());
  }
  auto it = data.point_fields.find(s.field_name);
  if (it == data.point_fields.end()) {
    std::string names;
    for (const auto& [n, v] : data.point_fields) names += (names.empty() ? "" : ", ") + n;
    throw BadInput(fmt::format("mesh '{}' has no scalar nodal field '{}' (fields: {})", s.mesh_file, s.field_name,
                               names.empty() ? "none" : names));
  }
  for (double v : it->second)
    if (!std::isfinite(v)) throw BadInput(fmt::format("field '{}' of '{}' has missing or non-finite values", s.field_name, s.mesh_file));
  Source src;
  src.problem.domain = s.domain_text.empty() ? Domain::mesh_boundary(data.mesh) : Domain::parse(s.domain_text);
  src.problem.input_field = it->second;
  src.problem.input_mesh = std::move(data.mesh);
  src.label = fmt::format("field '{}' of {}", s.field_name, s.mesh_file);
  return src;
}

Source read_source(const Settings& s) {
  const int chosen = !s.function.empty() + !s.case_name.empty() + !s.mesh_file.empty();
  if (chosen != 1) throw BadInput("give exactly one of --function EXPR, --case NAME or --mesh FILE --field NAME");
  if (!s.mesh_file.empty() && s.field_name.empty()) throw BadInput("--mesh needs --field NAME (a nodal field of the mesh)");
  if (s.mesh_file.empty() && !s.field_name.empty()) throw BadInput("--field only goes with --mesh");
  if (!s.function.empty()) return from_function(s);
  if (!s.case_name.empty()) return from_case(s);
  return from_mesh(s);
}

// The loop's options from the resolved settings and the command's own flags.
AdaptOptions adapt_options(const Settings& s, const RunSettings& rs) {
  AdaptOptions options;
  options.metric = rs.metric;
  options.loop.iterations = rs.loop.iterations;
  options.loop.target_tolerance = rs.loop.tolerance;
  options.loop.max_count_retries = rs.loop.retries;
  options.loop.source = s.recover ? DerivativeSource::Recovered : DerivativeSource::Exact;
  options.loop.initial_resolution = rs.loop.initial_resolution;
  options.loop.background_refinement = rs.loop.background_refinement;
  options.loop.compute_errors = !s.no_errors;
  options.optimiser.swap_edges = rs.optimize && !s.no_swaps;
  options.optimiser.relocate_vertices = rs.optimize && !s.no_moves;
  // without a usable exact function (PDE cases, --mesh) the objective is the local models of the
  // recovered derivatives: measured on the PDE cases at 2000 triangles (median of 5, true errors
  // of u_h): interior_layer H1-P1 |u - u_h|_H1 -11% (alpha 10) / -9% (alpha 100), L2-P1
  // ||u - u_h||_L2 -23%, H1-P2 -10%, boundary_layer H1-P1 -13% (examples/regularisation_study.md)
  options.loop.optimize_from_derivatives = rs.optimize;
  options.optimiser.sliverness_weight = rs.sliverness_weight;
  options.regularisation = rs.regularisation;
  options.quadrature.subdivisions = rs.loop.quadrature_subdivisions;
  return options;
}

// The function must be finite (with the derivatives the metric takes from it) and bounded on the
// domain (function_check.hpp: log(x) at x <= 0, poles of 1/(x - 0.3) or tan that no sample
// hits), and finite where the first background (a grid on the bounding box) takes it: at the
// nearest domain point of each of its vertices.
void check_function_on_domain(const AdaptProblem& problem, const AdaptOptions& options) {
  if (problem.input_mesh || problem.solve || !problem.exact) return;
  const Domain& domain = problem.domain;
  const BoundingBox& b = domain.bounds();
  const int order = options.loop.source == DerivativeSource::Exact ? std::min(options.metric.spec.order(), 3) : 0;
  try {
    check_function_on_region(*problem.exact, order, {b.x0, b.x1, b.y0, b.y1, [&domain](Vec2 p) { return domain.contains(p); }});
  } catch (const SingularFunction& e) {
    throw BadInput(fmt::format("--function is singular on the domain: {}", e.what()));
  }
  const TriangleMesh bg = initial_background(problem.domain, options.metric.target_triangles, options.loop.initial_resolution);
  try {
    (void)sample_values(bg, FunctionOnDomain(*problem.exact, domain));
  } catch (const std::exception& e) {
    throw BadInput(fmt::format("--function cannot be evaluated on the domain: {}", e.what()));
  }
}

std::unique_ptr<Remesher> make_remesher(const Settings& s, const RunSettings& rs) {
  RemeshOptions ro;
  ro.gradation = rs.remesh.gradation;
  ro.smoothing = rs.remesh.smoothing;
  ro.verbosity = s.gmsh_verbosity;
  if (s.remesher == "gmsh") return make_gmsh_bamg_remesher(ro);
  if (s.remesher == "ffbamg") return make_ffbamg_remesher(ro);
  throw BadInput(fmt::format("unknown --remesher '{}' (gmsh or ffbamg)", s.remesher));
}

// --output-mesh checked; the files besides --out that the run writes (published with it).
std::vector<fs::path> extra_outputs(const Settings& s) {
  if (s.output_mesh.empty()) return {};
  const std::string ext = fs::path(s.output_mesh).extension().string();
  if (ext != ".msh" && ext != ".vtu") throw BadInput(fmt::format("--output-mesh '{}': use a .msh or .vtu name", s.output_mesh));
  const fs::path parent = fs::absolute(s.output_mesh).parent_path();
  if (!fs::is_directory(parent)) throw BadInput(fmt::format("--output-mesh '{}': folder '{}' does not exist", s.output_mesh, parent.string()));
  return {s.output_mesh};
}

RunInfo run_info(const Settings& s, const Source& src, const AdaptOptions& options, const Remesher& remesher) {
  RunInfo info;
  const MetricSpec& spec = options.metric.spec;
  info.norm = norm_name(spec.norm, spec.p);
  info.p = spec.p;
  info.degree = spec.degree;
  info.target = options.metric.target_triangles;
  info.alpha = spec.alpha;
  info.hmin = options.metric.hmin;
  info.hmax = options.metric.hmax;
  info.grading = options.regularisation.grading;
  info.lipschitz = options.regularisation.lipschitz;
  info.optimize = options.optimiser.enabled() ? "on" : "off";
  info.sliverness_weight = info.optimize == "on" ? options.optimiser.sliverness_weight : 0;
  info.function = src.label;
  info.domain = src.problem.domain.describe();
  info.derivatives = src.problem.input_mesh || src.problem.solve || s.recover ? "recovered" : "exact";
  info.remesher = remesher.name();
  info.gmsh_fix = gmsh_fix::active();
  return info;
}

void print_header(std::ostream& log, const RunInfo& info, const AdaptOptions& options, bool one_pass) {
  log << fmt::format("anisometric adapt: {} | {} | metric {} P{}{} | target {} triangles | {} pass(es)\n", info.function,
                     info.domain, info.norm == "Lp" || info.norm == "W1p" ? fmt::format("{} p={}", info.norm, info.p) : info.norm,
                     info.degree, info.alpha > 0 ? fmt::format(" alpha={}", info.alpha) : "", info.target,
                     one_pass ? 1 : options.loop.iterations);
  log << fmt::format("  derivatives {}, remesher {}, regularisation {}{}\n", info.derivatives, info.remesher,
                     options.regularisation.enabled()
                         ? fmt::format("grading {} lipschitz {}", options.regularisation.grading, options.regularisation.lipschitz)
                         : std::string("off"),
                     gmsh_fix::compiled_in() ? (info.gmsh_fix ? " (rotated-metric fix for gmsh < 4.9 active)"
                                                              : " (WARNING: gmsh < 4.9 fix NOT active: link with -rdynamic)")
                                             : "");
  if (info.optimize == "on")
    log << fmt::format("  error-driven optimiser on the final mesh, sliverness weight {}\n", options.optimiser.sliverness_weight);
  log.flush();
}

// The per-triangle values and the legend of final.png (--colour-by).
std::vector<double> picture_values(const PassResult& last, const std::string& colour_by, PictureOptions& po) {
  std::string by = colour_by;
  if (by == "auto") by = last.field.empty() ? "sliverness" : "field";
  if (by == "field" && !last.field.empty()) {
    std::vector<double> colour(last.mesh.num_triangles());
    for (std::size_t t = 0; t < colour.size(); ++t) {
      const auto& tri = last.mesh.triangles[t];
      colour[t] = (last.field[static_cast<std::size_t>(tri[0])] + last.field[static_cast<std::size_t>(tri[1])] +
                   last.field[static_cast<std::size_t>(tri[2])]) / 3;
    }
    po.value_label = "field (mean of the vertex values)";
    return colour;
  }
  po.log_scale = true;
  if (by == "error" && !last.local_error.empty()) {
    po.value_label = "local error in the metric's norm";
    return last.local_error;
  }
  po.value_label = "sliverness S(T)";
  return last.triangle_quality.sliverness;
}

// The output observer: after each pass iter_NNN.vtu, adapt.pvd and summary.json; at the end
// final.msh (and --output-mesh), final.png and the summary with the final outputs' time.
class OutputWriter {
 public:
  OutputWriter(const Settings& s, const Source& src, const AdaptOptions& options, RunInfo info, StagedOutput& staged,
               std::ostream& log)
      : s_(s), src_(src), options_(options), info_(std::move(info)), log_(log), staged_(staged), out_(staged.dir()) {}

  void on_pass(PassResult& p) {
    if (src_.solution_errors) {  // PDE case: the true error of the pass' u_h (timed as "errors")
      const auto t1 = Clock::now();
      if (const auto e = src_.solution_errors(p.mesh, options_.quadrature)) {
        p.has_solution_errors = true;
        p.solution_l2 = e->l2, p.solution_h1 = e->h1;
      }
      p.seconds.errors += since(t1);
    }
    const auto t0 = Clock::now();
    const std::string name = fmt::format("iter_{:03d}.vtu", p.index);
    write_vtu(out_ / name, p.mesh, point_arrays(p, order()), cell_arrays(p));
    series_.push_back({static_cast<double>(p.index), name});
    write_pvd(out_ / "adapt.pvd", series_);
    done_.push_back(p);  // the pass' summary, without its mesh and fields
    done_.back().seconds.output += since(t0);
    write_summary(out_ / "summary.json", info_, done_);
    p.seconds.output += since(t0);
    done_.back().seconds.output = p.seconds.output;
    if (!s_.quiet)
      log_ << format_pass(p, info_.target, static_cast<bool>(src_.problem.exact), info_.degree) << "\n" << std::flush;
  }

  void finish(const AdaptResult& result) {
    info_.converged = result.converged;
    const auto t0 = Clock::now();
    const PassResult& last = result.passes.back();
    write_final_meshes(last);
    const double msh_seconds = since(t0);
    PictureOptions po;
    const std::vector<double> colour = picture_values(last, s_.colour_by, po);
    po.title = fmt::format("{} P{} metric, {} triangles (pass {})", info_.norm, info_.degree, last.triangles, last.index);
    write_mesh_png(out_ / "final.png", last.mesh, colour, po);
    if (std::getenv("ANISOMETRIC_TIMING"))
      std::cerr << fmt::format("final outputs: msh {:.3f} s, png {:.3f} s\n", msh_seconds, since(t0) - msh_seconds);
    // final.msh and the picture belong to the run, not to a pass: reported apart
    info_.final_output_seconds = since(t0);
    write_summary(out_ / "summary.json", info_, done_);
    // all-or-nothing: the staging folder replaces the run's files in --out at once; the passes
    // of an earlier, longer run in the same folder go, nothing else of the folder's
    static const std::regex pass_file(R"(iter_\d{3}\.vtu)");
    staged_.commit([](const std::string& name) { return std::regex_match(name, pass_file); });
    if (!s_.quiet)
      log_ << fmt::format("wrote {}/: iter_001..{:03d}.vtu, adapt.pvd, final.msh, final.png, summary.json{}\n", s_.out,
                          result.passes.size(), result.converged ? " (stopped: the mesh settled)" : "");
  }

 private:
  int order() const { return options_.metric.spec.order(); }

  void write_final_meshes(const PassResult& last) {
    std::map<std::string, std::vector<double>> fields;
    if (!last.field.empty()) fields[src_.problem.input_mesh ? s_.field_name : "field"] = last.field;
    write_msh(out_ / "final.msh", last.mesh, fields);
    if (s_.output_mesh.empty()) return;
    if (s_.output_mesh.ends_with(".msh")) write_msh(staged_.staged(0), last.mesh, fields);
    else write_vtu(staged_.staged(0), last.mesh, point_arrays(last, order()), cell_arrays(last));
  }

  const Settings& s_;
  const Source& src_;
  const AdaptOptions& options_;
  RunInfo info_;
  std::ostream& log_;
  StagedOutput& staged_;
  fs::path out_;
  std::vector<PassSummary> done_;
  std::vector<PvdEntry> series_;
};

// Everything is validated before the output folder is touched; then the loop runs with the
// output observer.
int run(const Settings& s, std::ostream& log) {
  const Source src = read_source(s);
  const BoundingBox& box = src.problem.domain.bounds();
  RunRequest request = s.request;
  request.extent = {box.width(), box.height(), src.problem.domain.area()};
  const RunSettings rs = resolve_settings(request);
  for (const std::string& note : rs.notes) std::cerr << "anisometric adapt: note: " << note << "\n";
  const AdaptOptions options = adapt_options(s, rs);
  check_function_on_domain(src.problem, options);
  const std::unique_ptr<Remesher> remesher = make_remesher(s, rs);
  StagedOutput staged(s.out, extra_outputs(s));  // all-or-nothing: published at the end
  RunInfo info = run_info(s, src, options, *remesher);
  if (!s.quiet) print_header(log, info, options, src.problem.input_mesh.has_value());
  OutputWriter writer(s, src, options, std::move(info), staged, log);
  const AdaptResult result =
      run_adaptation(src.problem, options, *remesher, [&](PassResult& p) { writer.on_pass(p); });
  writer.finish(result);
  return count_miss_status(s.accept_count_miss, src.problem.domain, options.metric, options.loop.target_tolerance,
                           result.passes.back().triangles);
}

// The options whose defaults resolve_settings decides: typed into `v`, read back into the
// request once parsed (an option not given stays std::nullopt).
void add_setting_options(CLI::App& app, TypedValues& v, RunRequest& r) {
  const auto help = [](std::string_view name) { return option_help(Program::Adapt, name); };
  app.add_option("--norm,-n", r.norm, "error norm the metric is optimal for: L2, Lp, H1, W1p")->capture_default_str();
  app.add_option("--p,--exponent", v.p, "exponent p of Lp / W1p (1..inf)");
  app.add_option("--degree,-k", r.degree,
                 "finite element degree 1, 2 or 3 (3: fourth derivatives recovered from the P3 interpolant or "
                 "solution; no final-mesh optimisation)")
      ->capture_default_str()
      ->check(CLI::IsMember({1, 2, 3}));
  app.add_option("--alpha", v.alpha, help("alpha"));
  app.add_option("--target,-N", v.target, help("target"));
  app.add_option("--iterations,-i", v.iterations, help("iterations"));
  app.add_option("--hmin", v.hmin, help("hmin"));
  app.add_option("--hmax", v.hmax, help("hmax"));
  app.add_option("--diameter", v.diameter, help("diameter"));
  app.add_option("--patch", v.patch, help("patch"));
  app.add_option("--any-orientation", v.any_orientation, help("any-orientation"));
  app.add_option("--tolerance", v.tolerance, help("tolerance"));
  app.add_option("--retries", v.retries, help("retries"));
  app.add_option("--gradation", v.gradation, help("gradation"));
  app.add_option("--smoothing", v.smoothing, help("smoothing"));
  app.add_option("--initial-resolution", v.initial_resolution, help("initial-resolution"));
  app.add_option("--background-refinement", v.background_refinement, help("background-refinement"));
  app.add_option("--quadrature", v.quadrature, help("quadrature"));
  app.add_option("--optimize", r.optimize, help("optimize"))->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--sliverness-weight", v.sliverness_weight, help("sliverness-weight"));
  app.add_option("--grading", v.grading, help("grading"));
  app.add_option("--lipschitz", v.lipschitz, help("lipschitz"));
}

void read_setting_options(const CLI::App& app, const TypedValues& v, RunRequest& r) {
  const auto given = [&](const char* name, auto value) {
    return app.count(name) > 0 ? std::optional<decltype(value)>(value) : std::nullopt;
  };
  r.p = given("--p", v.p), r.alpha = given("--alpha", v.alpha), r.target = given("--target", v.target);
  r.hmin = given("--hmin", v.hmin), r.hmax = given("--hmax", v.hmax), r.tolerance = given("--tolerance", v.tolerance);
  r.diameter = given("--diameter", v.diameter), r.patch = given("--patch", v.patch);
  r.any_orientation = given("--any-orientation", v.any_orientation);
  r.gradation = given("--gradation", v.gradation), r.smoothing = given("--smoothing", v.smoothing);
  r.sliverness_weight = given("--sliverness-weight", v.sliverness_weight);
  r.grading = given("--grading", v.grading), r.lipschitz = given("--lipschitz", v.lipschitz);
  r.iterations = given("--iterations", v.iterations), r.retries = given("--retries", v.retries);
  r.initial_resolution = given("--initial-resolution", v.initial_resolution);
  r.background_refinement = given("--background-refinement", v.background_refinement);
  r.quadrature = given("--quadrature", v.quadrature);
}

void add_program_options(CLI::App& app, Settings& s) {
  auto* source = app.add_option_group("source", "what to adapt to (exactly one)");
  source->add_option("--function,-f", s.function, "expression in x, y, e.g. 'tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2'");
  source->add_option("--case,-c", s.case_name, "a named test case ('list' to print them)");
  source->add_option("--mesh", s.mesh_file, "a user's mesh (.msh or .vtu) with a nodal field (see --field)");
  app.add_option("--field", s.field_name, "name of the nodal field in --mesh to adapt to");
  app.add_option("--domain,-d", s.domain_text,
                 "rect:x0,x1,y0,y1 | square | lshape | polygon:x,y;x,y;...[|hole] | file.geo "
                 "(default: [-1,1]^2, the case's domain, or the mesh's boundary)");
  app.add_option("--out,-o", s.out, "output folder")->capture_default_str();
  app.add_option("--output-mesh", s.output_mesh, "also write the adapted mesh (and field) to this .msh or .vtu file");
  app.add_flag("--recover", s.recover, "recover derivatives from the interpolant even when the function is known");
  app.add_flag("--no-swaps", s.no_swaps, "the optimiser makes no edge swaps (vertex moves only)");
  app.add_flag("--no-moves", s.no_moves, "the optimiser makes no vertex moves (edge swaps only)");
  app.add_flag("--no-errors", s.no_errors, "skip the interpolation errors");
  app.add_option("--colour-by", s.colour_by, "picture colouring: auto, field, error, sliverness")
      ->check(CLI::IsMember({"auto", "field", "error", "sliverness"}));
  app.add_option("--remesher", s.remesher, "gmsh (BAMG in gmsh) or ffbamg (FreeFem's BAMG, cross-check)")->capture_default_str();
  app.add_option("--gmsh-verbosity", s.gmsh_verbosity, "gmsh's own messages (0..5)");
  app.add_flag("--quiet,-q", s.quiet, "no progress output");
  app.add_flag("--accept-count-miss", s.accept_count_miss,
               "exit 0 even when the final triangle count is outside --tolerance of --target (a warning is printed; "
               "without this flag the exit status is then 3)");
  app.footer(
      "Examples:\n"
      "  anisometric adapt --case reference --norm H1 --alpha 100 --target 2000 --out out\n"
      "  anisometric adapt --function 'tanh(50*(x^2+y^2-0.5))' --domain lshape --norm L2 --degree 2\n"
      "  anisometric adapt --mesh solution.msh --field u --norm H1 --target 5000 --out adapted\n"
      "Outputs in --out: iter_NNN.vtu per pass, adapt.pvd, final.msh, final.png, summary.json.");
}

}  // namespace

int run_adapt_command(int argc, char** argv) {
  CLI::App app{"anisometric adapt: adapt a triangle mesh to a function with an optimal anisotropic metric\n"
               "(J.-M. Mirebeau's thesis). Each pass: derivatives -> metric -> remesh (gmsh BAMG)."};
  app.name("anisometric adapt");
  Settings s;
  TypedValues typed;
  add_setting_options(app, typed, s.request);
  add_program_options(app, s);
  int threads = 0;
  add_threads_option(app, threads);
  if (const auto done = parse_command_line(app, argc, argv, "anisometric adapt")) return *done;
  read_setting_options(app, typed, s.request);
  set_thread_count(threads);
  if (s.case_name == "list") {
    for (const TestCase& c : test_cases().all())
      std::cout << fmt::format("  {:18s} {}{}\n", c.name, c.description, c.solve ? " [PDE]" : "");
    return 0;
  }
  return run_reporting("anisometric adapt", [&] { return run(s, std::cout); });
}

}  // namespace anisometric::cli
