// `anisometric study`: convergence studies of the PDE cases.
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/app/command_line.hpp"
#include "anisometric/adapt/app/commands.hpp"
#include "anisometric/adapt/io/atomic_file.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/adapt/loop/pde_cases_study.hpp"
#include "anisometric/fem/cases.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/settings/run_settings.hpp"

namespace anisometric::cli {

namespace {

struct StudyCommandLine {
  std::string case_name = "interior_layer", targets = "1000,2000,4000,8000,16000", out = "study_out";
  std::string remesher = "gmsh";
  bool no_uniform = false, quiet = false;
  RunRequest request;
  // typed values of the options whose defaults resolve_settings decides
  double alpha = 0, tolerance = 0, hmax_factor = 0, grading = 0, lipschitz = 0, sliverness_weight = 0, gradation = 0;
  double diameter = 0;
  int iterations = 0, quadrature = 0, smoothing = 0;
};

void add_study_options(CLI::App& app, StudyCommandLine& c) {
  const auto help = [](std::string_view name) { return option_help(Program::Study, name); };
  RunRequest& r = c.request;
  app.add_option("--case,-c", c.case_name, "PDE case ('list' to print them)")->capture_default_str();
  app.add_option("--norm,-n", r.norm, "error norm of the metric: L2 or H1")->capture_default_str()->check(CLI::IsMember({"L2", "H1", "l2", "h1"}));
  app.add_option("--degree,-k", r.degree, "finite element degree 1, 2 or 3")->capture_default_str()->check(CLI::IsMember({1, 2, 3}));
  app.add_option("--alpha", c.alpha, help("alpha"));
  app.add_option("--targets,-t", c.targets, "comma-separated distinct triangle counts, each in [10, 5e6]")->capture_default_str();
  app.add_option("--iterations,-i", c.iterations, help("iterations"));
  app.add_option("--tolerance", c.tolerance, help("tolerance"));
  app.add_option("--quadrature", c.quadrature, help("quadrature"));
  app.add_flag("--no-uniform", c.no_uniform, "skip the uniform meshes");
  app.add_option("--hmax-factor", c.hmax_factor, help("hmax-factor"));
  app.add_option("--diameter", c.diameter, help("diameter"));
  app.add_option("--grading", c.grading, help("grading"));
  app.add_option("--lipschitz", c.lipschitz, help("lipschitz"));
  app.add_option("--optimize", r.optimize, help("optimize"))->check(CLI::IsMember({"on", "off"}));
  app.add_option("--sliverness-weight", c.sliverness_weight, help("sliverness-weight"));
  app.add_option("--remesher", c.remesher, "gmsh (BAMG in gmsh) or ffbamg (FreeFem's BAMG)")->capture_default_str();
  app.add_option("--gradation", c.gradation, help("gradation"));
  app.add_option("--smoothing", c.smoothing, help("smoothing"));
  app.add_option("--out,-o", c.out, "output folder (study.csv, study.png, slopes.txt)")->capture_default_str();
  app.add_flag("--quiet,-q", c.quiet, "no progress output");
  app.footer(
      "Example:\n"
      "  anisometric study --case interior_layer --norm H1 --degree 1 --targets 1000,2000,4000,8000,16000,32000,64000\n"
      "Prints the least-squares slopes of log(error) against log(triangles) (optimal: L2 -(k+1)/2, H1 -k/2).\n"
      "Regularisation (--grading, --lipschitz, --gradation, --smoothing): the defaults of `anisometric adapt`\n"
      "(default_regularisation): lipschitz 0.5 with BAMG gradation and smoothing off for --norm H1 --degree 1\n"
      "with --alpha 0 or >= 30, grading 1 otherwise. Measured with true FE errors on interior_layer at ~2000\n"
      "triangles in examples/regularisation_study.md (\"PDE case\").");
}

void read_study_options(const CLI::App& app, StudyCommandLine& c) {
  const auto given = [&](const char* name, auto value) {
    return app.count(name) > 0 ? std::optional<decltype(value)>(value) : std::nullopt;
  };
  RunRequest& r = c.request;
  r.program = Program::Study;
  r.alpha = given("--alpha", c.alpha), r.tolerance = given("--tolerance", c.tolerance);
  r.hmax_factor = given("--hmax-factor", c.hmax_factor), r.grading = given("--grading", c.grading);
  r.diameter = given("--diameter", c.diameter);
  r.lipschitz = given("--lipschitz", c.lipschitz), r.sliverness_weight = given("--sliverness-weight", c.sliverness_weight);
  r.gradation = given("--gradation", c.gradation), r.smoothing = given("--smoothing", c.smoothing);
  r.iterations = given("--iterations", c.iterations), r.quadrature = given("--quadrature", c.quadrature);
}

// The study's options from the resolved settings (every value checked there).
StudyOptions study_options(const StudyCommandLine& c) {
  const RunSettings rs = resolve_settings(c.request);
  if (c.remesher != "gmsh" && c.remesher != "ffbamg")
    throw std::invalid_argument(fmt::format("unknown --remesher '{}' (gmsh or ffbamg)", c.remesher));
  StudyOptions o;
  o.case_name = c.case_name;
  o.norm = rs.metric.spec.norm;
  o.degree = rs.metric.spec.degree;
  o.alpha = rs.metric.spec.alpha;
  o.targets = parse_targets(c.targets, "--targets");
  o.iterations = rs.loop.iterations;
  o.tolerance = rs.loop.tolerance;
  o.uniform = !c.no_uniform;
  o.hmax_factor = rs.hmax_factor;
  o.diameter_factor = rs.diameter_factor;
  o.quadrature.subdivisions = rs.loop.quadrature_subdivisions;
  o.regularisation = rs.regularisation;
  o.remesher = c.remesher;
  o.remesh.gradation = rs.remesh.gradation;
  o.remesh.smoothing = rs.remesh.smoothing;
  o.optimiser = {.swap_edges = rs.optimize, .relocate_vertices = rs.optimize, .sliverness_weight = rs.sliverness_weight};
  return o;
}

std::string describe_study(const StudyOptions& o) {
  return fmt::format("anisometric study: case {} | metric {} P{}{} | {} target(s) | {} pass(es) each\n"
                     "  remesher {}, regularisation {}, optimiser {}\n",
                     o.case_name, norm_name(o.norm, 2), o.degree, o.alpha > 0 ? fmt::format(" alpha={}", o.alpha) : "",
                     o.targets.size(), o.iterations, o.remesher,
                     o.regularisation.enabled() ? fmt::format("grading {} lipschitz {}", o.regularisation.grading, o.regularisation.lipschitz)
                                                      : std::string("off"),
                     o.optimiser.enabled() ? fmt::format("on (recovered derivatives, sliverness weight {})", o.optimiser.sliverness_weight)
                                : std::string("off"));
}

int run_study_outputs(const StudyCommandLine& c) {
  const StudyOptions o = study_options(c);
  (void)fem::pde_case(c.case_name);  // unknown names fail before any work
  namespace fs = std::filesystem;
  const fs::path dir = c.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw std::invalid_argument(fmt::format("cannot create --out folder '{}'", c.out));
  if (!c.quiet) std::cout << describe_study(o) << std::flush;
  const StudyResult r = run_study(o, c.quiet ? nullptr : &std::cout);
  write_study_csv(dir / "study.csv", r);
  write_study_png(dir / "study.png", r);
  const std::string slopes = describe_slopes(r);
  write_text_atomically(dir / "slopes.txt", slopes);
  std::cout << slopes;
  if (!c.quiet) std::cout << fmt::format("wrote {}/study.csv, study.png, slopes.txt\n", c.out);
  return 0;
}

}  // namespace

int run_study_command(int argc, char** argv) {
  CLI::App app{"anisometric study: convergence of finite element solutions on adapted meshes (solve -> recover\n"
               "derivatives of u_h -> metric -> remesh, per pass) and on uniform meshes, for a PDE case"};
  app.name("anisometric study");
  StudyCommandLine c;
  add_study_options(app, c);
  int threads = 0;
  add_threads_option(app, threads);
  if (const auto done = parse_command_line(app, argc, argv, "anisometric study")) return *done;
  read_study_options(app, c);
  set_thread_count(threads);
  if (c.case_name == "list") {
    for (const fem::PdeCase& pc : fem::pde_cases()) std::cout << fmt::format("  {:16s} {}\n", pc.name, pc.description);
    return 0;
  }
  return run_reporting("anisometric study", [&] { return run_study_outputs(c); });
}

}  // namespace anisometric::cli
