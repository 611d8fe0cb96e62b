// Timing of the PDE adaptation loop per pass, by stage: finite element solve
// (setup, assembly, CHOLMOD/UMFPACK factorisation + solve), derivative recovery from u_h,
// metric, remeshing (gmsh BAMG) and the true errors.
//   bench_pde [case] [targets...]      default: interior_layer 20000 200000
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/loop/pde_cases.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"

using namespace anisometric;

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "interior_layer";
  std::vector<double> targets;
  for (int i = 2; i < argc; ++i) targets.push_back(std::atof(argv[i]));
  if (targets.empty()) targets = {20000, 200000};
  try {
    const fem::PdeCase pde = fem::pde_case(name);
    auto solver = std::make_shared<PdeCaseSolver>(pde);
    const AdaptProblem problem = make_pde_problem(solver);
    auto remesher = make_gmsh_bamg_remesher();
    if (gmsh_fix::compiled_in() && !gmsh_fix::active()) throw std::runtime_error("gmsh rotated-metric fix not active");
    std::printf("%-15s %2s %4s %4s %8s %8s | %7s %7s %7s %7s | %7s %7s %7s %7s | %7s\n", "case", "k", "norm", "pass", "triangles",
                "dofs", "solve", "setup", "assem", "factor", "recover", "metric", "remesh", "errors", "total");
    for (int degree = 1; degree <= 2; ++degree)
      for (double target : targets) {
        AdaptOptions ao;
        ao.metric.spec.norm = Norm::W1p;
        ao.metric.spec.p = 2;
        ao.metric.spec.degree = degree;
        ao.metric.spec.alpha = degree == 1 ? 10 : 0;  // the study defaults
        ao.metric.target_triangles = target;
        ao.metric.hmax = std::max(problem.domain.bounds().width(), problem.domain.bounds().height());
        ao.loop.iterations = 2;
        ao.loop.max_count_retries = 0;
        ao.loop.compute_errors = false;
        ao.optimiser = {.swap_edges = false, .relocate_vertices = false};
        auto observer = [&](PassResult& p) {
          const auto& rec = *solver->last();
          const auto t0 = std::chrono::steady_clock::now();
          const SolutionErrors e = solver->errors(p.mesh, rec.u);
          const double te = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double recover = p.seconds.derivatives - rec.seconds;
          std::printf("%-15s %2d %4s %4d %8zu %8d | %7.3f %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f %7.3f | %7.3f   (H1 %.3e)\n",
                      name.c_str(), degree, "H1", p.index, p.triangles, rec.stats.num_dofs, rec.seconds, rec.stats.setup_seconds,
                      rec.stats.assembly_seconds, rec.stats.factorise_seconds + rec.stats.solve_seconds, recover,
                      p.seconds.metric, p.seconds.remesh, te, p.seconds.total() + te, e.h1);
          std::fflush(stdout);
        };
        run_adaptation(problem, ao, *remesher, observer);
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pde: %s\n", e.what());
    return 1;
  }
  return 0;
}
