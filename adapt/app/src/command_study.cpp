// `anisometric study`: convergence studies of the PDE cases (issue 6, item 3).
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/app/commands.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/adapt/loop/pde_cases_study.hpp"
#include "anisometric/fem/cases.hpp"

namespace anisometric::cli {

namespace {

std::vector<double> parse_targets(const std::string& text) {
  std::vector<double> t;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(v >= 10)) throw std::invalid_argument(fmt::format("--targets: '{}' is not a count >= 10", item));
    t.push_back(v);
  }
  if (t.empty()) throw std::invalid_argument("--targets: give a comma-separated list, e.g. 1000,2000,4000");
  return t;
}

}  // namespace

int run_study_command(int argc, char** argv) {
  CLI::App app{"anisometric study: convergence of finite element solutions on adapted meshes (solve -> recover\n"
               "derivatives of u_h -> metric -> remesh, per pass) and on uniform meshes, for a PDE case"};
  app.name("anisometric study");
  std::string case_name = "interior_layer", norm = "L2", targets = "1000,2000,4000,8000,16000", out = "study_out";
  StudyOptions o;
  bool no_uniform = false, quiet = false;
  app.add_option("--case,-c", case_name, "PDE case ('list' to print them)")->capture_default_str();
  app.add_option("--norm,-n", norm, "error norm of the metric: L2 or H1")->capture_default_str()->check(CLI::IsMember({"L2", "H1", "l2", "h1"}));
  app.add_option("--degree,-k", o.degree, "finite element degree 1, 2 or 3")->capture_default_str()->check(CLI::IsMember({1, 2, 3}));
  double alpha = -1;
  app.add_option("--alpha", alpha,
                 "anisotropy limit of the metric: cond(h) <= alpha^2 (0: none; default 10 for P1, none for P2: "
                 "on more stretched P1 meshes the Galerkin L2 error and the recovered Hessians of u_h degrade)");
  app.add_option("--targets,-t", targets, "comma-separated triangle counts")->capture_default_str();
  app.add_option("--iterations,-i", o.iterations, "adaptation passes per target")->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "relative tolerance on the adapted triangle count")->capture_default_str();
  app.add_option("--quadrature", o.quadrature.subdivisions, "error quadrature: sub-triangles per side")->capture_default_str();
  app.add_flag("--no-uniform", no_uniform, "skip the uniform meshes");
  app.add_option("--hmax-factor", o.hmax_factor,
                 "largest edge = factor * sqrt(area / N), the uniform edge scale (0: domain size)")->capture_default_str();
  double grading = std::numeric_limits<double>::quiet_NaN(), lipschitz = grading;  // NaN: the metric's default
  app.add_option("--grading", grading,
                 "grade the metric before each remeshing (thesis Part III, eq. eqLipMult), then rescale to the count; "
                 "0: off (default: as `anisometric adapt`, 1, or 0 where --lipschitz defaults on)");
  app.add_option("--lipschitz", lipschitz,
                 "quasi-acute size bound before each remeshing (eq. eqLipAdd: |H^-1/2(z) - H^-1/2(z')| <= L |z - z'|), "
                 "then rescale to the count; 0: off (default: as `anisometric adapt`, 0.5 for --norm H1 --degree 1 "
                 "with --alpha 0 or >= 30, else 0). When > 0, --gradation and --smoothing default to 0");
  std::string optimize = "on";
  app.add_option("--optimize", optimize,
                 "optimise each final mesh (edge swaps, vertex moves) with the local models of the derivatives "
                 "recovered from u_h plus the sliverness penalty (never the exact solution): on, off")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  double sliverness_weight = std::numeric_limits<double>::quiet_NaN();
  app.add_option("--sliverness-weight", sliverness_weight,
                 "the optimiser's penalty W * (mean error per triangle) * S(T)^2 (default: as `anisometric adapt`, "
                 "0.01 for --norm H1 --degree 1, else 0.003)");
  std::string remesher = "gmsh";
  app.add_option("--remesher", remesher, "gmsh (BAMG in gmsh) or ffbamg (FreeFem's BAMG)")->capture_default_str();
  app.add_option("--gradation", o.remesh.gradation,
                 "BAMG gradation (gmsh Mesh.SmoothRatio, ffbamg -ratio; < 1.1 disables; default: gmsh 1.8, ffbamg off, "
                 "0 with --lipschitz)");
  app.add_option("--smoothing", o.remesh.smoothing, "gmsh Mesh.Smoothing passes (default 1, 0 with --lipschitz)");
  app.add_option("--out,-o", out, "output folder (study.csv, study.png, slopes.txt)")->capture_default_str();
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.footer(
      "Example:\n"
      "  anisometric study --case interior_layer --norm H1 --degree 1 --targets 1000,2000,4000,8000,16000,32000,64000\n"
      "Prints the least-squares slopes of log(error) against log(triangles) (optimal: L2 -(k+1)/2, H1 -k/2).\n"
      "Regularisation (--grading, --lipschitz, --gradation, --smoothing): the defaults of `anisometric adapt`\n"
      "(default_regularisation): lipschitz 0.5 with BAMG gradation and smoothing off for --norm H1 --degree 1\n"
      "with --alpha 0 or >= 30, grading 1 otherwise. Measured with true FE errors on interior_layer at ~2000\n"
      "triangles in examples/regularisation_study.md (\"PDE case\").");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "anisometric study: " << e.what() << " (see --help)\n";  // bad arguments: one line, status 2
    return 2;
  }
  // NaN marks "not given" (the per-metric default): a NaN typed by the user is an error
  for (auto [name, v] : {std::pair{"--grading", grading}, std::pair{"--lipschitz", lipschitz},
                         std::pair{"--sliverness-weight", sliverness_weight}})
    if (app.count(name) > 0 && std::isnan(v)) {
      std::cerr << "anisometric study: " << name << " must be >= 0, got nan\n";
      return 2;
    }
  if (case_name == "list") {
    for (const fem::PdeCase& c : fem::pde_cases()) std::cout << fmt::format("  {:16s} {}\n", c.name, c.description);
    return 0;
  }
  try {
    o.case_name = case_name;
    o.norm = (norm == "L2" || norm == "l2") ? Norm::Lp : Norm::W1p;
    o.targets = parse_targets(targets);
    o.uniform = !no_uniform;
    o.alpha = alpha >= 0 ? alpha : (o.degree == 1 ? 10.0 : 0.0);
    if (!(o.alpha == 0 || o.alpha >= 1)) throw std::invalid_argument("--alpha must be 0 or >= 1");
    for (auto [name, v] : {std::pair{"--grading", grading}, std::pair{"--lipschitz", lipschitz},
                           std::pair{"--sliverness-weight", sliverness_weight}})
      if (!std::isnan(v) && !(v >= 0 && std::isfinite(v))) throw std::invalid_argument(fmt::format("{} must be >= 0 (0 = off), got {}", name, v));
    if (remesher != "gmsh" && remesher != "ffbamg")
      throw std::invalid_argument(fmt::format("unknown --remesher '{}' (gmsh or ffbamg)", remesher));
    o.remesher = remesher;
    {
      MetricSpec spec;
      spec.norm = o.norm;
      spec.p = 2;
      spec.degree = o.degree;
      spec.alpha = o.alpha;
      const RegularisationDefaults d = default_regularisation(spec);
      o.grading = std::isnan(grading) ? d.grading : grading;
      o.lipschitz = std::isnan(lipschitz) ? d.lipschitz : lipschitz;
      o.optimize = optimize == "on";
      o.sliverness_weight = std::isnan(sliverness_weight) ? default_sliverness_weight(spec) : sliverness_weight;
    }
    // as `anisometric adapt`: a Lipschitz-bounded metric is already graded, BAMG's isotropic
    // gradation and gmsh's smoothing would only spoil it
    if (o.lipschitz > 0 && o.remesh.gradation < 0) o.remesh.gradation = 0;
    if (o.lipschitz > 0 && o.remesh.smoothing < 0) o.remesh.smoothing = 0;
    (void)fem::pde_case(case_name);  // unknown names fail before any work
    namespace fs = std::filesystem;
    const fs::path dir = out;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw std::invalid_argument(fmt::format("cannot create --out folder '{}'", out));
    if (!quiet)
      std::cout << fmt::format("anisometric study: case {} | metric {} P{}{} | {} target(s) | {} pass(es) each\n"
                               "  remesher {}, regularisation {}, optimiser {}\n",
                               case_name, o.norm == Norm::Lp ? "L2" : "H1", o.degree, o.alpha > 0 ? fmt::format(" alpha={}", o.alpha) : "",
                               o.targets.size(), o.iterations, o.remesher,
                               o.grading > 0 || o.lipschitz > 0 ? fmt::format("grading {} lipschitz {}", o.grading, o.lipschitz)
                                                                : std::string("off"),
                               o.optimize ? fmt::format("on (recovered derivatives, sliverness weight {})", o.sliverness_weight)
                                          : std::string("off"))
                << std::flush;
    const StudyResult r = run_study(o, quiet ? nullptr : &std::cout);
    write_study_csv(dir / "study.csv", r);
    write_study_png(dir / "study.png", r);
    const std::string slopes = describe_slopes(r);
    {
      std::ofstream f(dir / "slopes.txt");
      f << slopes;
    }
    std::cout << slopes;
    if (!quiet) std::cout << fmt::format("wrote {}/study.csv, study.png, slopes.txt\n", out);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "anisometric study: " << e.what() << "\n";
    return 2;
  } catch (const GmshError& e) {
    std::cerr << "anisometric study: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "anisometric study: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace anisometric::cli
