// Per-stage timing of `anisometric adapt` passes at 2k, 20k and 200k triangles:
// derivatives, metric, remesh (gmsh BAMG, plus the error-driven optimisation of the final
// pass where it is on), errors, output. Runs the real command (cli::run_adapt_command) on
// the thesis' reference function and reads its summary.json.
//
// Usage: bench_adapt_stages [--norm L2|H1] [--degree 1|2] [--iterations 2]
//                           [--grading G] [--lipschitz L] [--remesher gmsh|ffbamg] [--no-errors] [N ...]
//        (default N: 2000 20000 200000). "reg" is the metric regularisation (thesis Part III), counted
//        in the non-remesh share "other%"; "reg%" is its share of the pass (the "Cost"
//        check: < 10% at 200k). The regularisation alone: bench/core/bench_regularisation.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "anisometric/adapt/app/commands.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"


int main(int argc, char** argv) {
  std::string norm = "L2", degree = "1", iterations = "2";
  std::vector<std::string> targets, extra;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--grading" || a == "--lipschitz" || a == "--remesher") && i + 1 < argc) extra.insert(extra.end(), {a, argv[++i]});
    else if (a == "--no-errors") extra.push_back(a);
    else if (a == "--norm" && i + 1 < argc) norm = argv[++i];
    else if (a == "--degree" && i + 1 < argc) degree = argv[++i];
    else if (a == "--iterations" && i + 1 < argc) iterations = argv[++i];
    else targets.push_back(a);
  }
  if (targets.empty()) targets = {"2000", "20000", "200000"};
  std::printf("gmsh rotated-metric fix active: %s\n", anisometric::gmsh_fix::active() ? "yes" : "no");
  std::printf("%8s %5s %9s %7s | %8s %8s %8s %8s %8s %8s | %8s %7s %6s | %s\n", "target", "pass", "triangles", "dev%",
              "deriv", "metric", "reg", "remesh", "errors", "output", "total", "other%", "reg%", "gmsh generate / optimise");
  for (const std::string& n : targets) {
    const std::string out = (std::filesystem::temp_directory_path() / ("bench_adapt_" + n)).string();
    std::vector<std::string> args = {"adapt", "--case", "reference", "--norm", norm, "--degree", degree, "--target", n,
                                     "--iterations", iterations, "--out", out, "--quiet"};
    if (norm == "H1" && degree == "1") args.insert(args.end(), {"--alpha", "100"});
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> av;
    for (auto& s : args) av.push_back(s.data());
    if (anisometric::cli::run_adapt_command(static_cast<int>(av.size()), av.data()) != 0) {
      std::fprintf(stderr, "run at %s failed\n", n.c_str());
      return 1;
    }
    std::ifstream in(out + "/summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& p : j["passes"]) {
      const auto& t = p["seconds"];
      const double d = t["derivatives"], m = t["metric"], r = t["remesh"], e = t["errors"], o = t["output"];
      const double g = t.value("regularise", 0.0);
      const double tri = p["triangles"], total = d + m + g + r + e + o;
      const double gen = p["gmsh_seconds"]["generate"], opt = p["optimization_seconds"];
      std::printf("%8s %5d %9.0f %+6.1f%% | %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f | %8.3f %6.1f%% %5.1f%% | %.3f / %.3f\n",
                  n.c_str(), p["pass"].get<int>(), tri, 100 * (tri / std::stod(n) - 1), d, m, g, r, e, o, total,
                  100 * (d + m + g + e + o) / total, 100 * g / total, gen, opt);
    }
    std::fflush(stdout);
  }
  return 0;
}
