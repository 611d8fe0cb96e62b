#include "anisometric/adapt/app/summary_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "anisometric/adapt/io/atomic_file.hpp"

namespace anisometric {

namespace {
nlohmann::json number(double x) {
  if (std::isfinite(x)) return x;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return nullptr;
}
}  // namespace

std::string summary_json(const RunInfo& info, const std::vector<PassSummary>& passes) {
  nlohmann::json j;
  j["norm"] = info.norm;
  j["p"] = number(info.p);
  j["degree"] = info.degree;
  j["target"] = info.target;
  j["alpha"] = info.alpha;
  j["hmin"] = info.hmin;
  j["hmax"] = info.hmax;
  j["grading"] = info.grading;
  j["lipschitz"] = info.lipschitz;
  j["sliverness_weight"] = info.sliverness_weight;
  if (!info.optimize.empty()) j["optimize"] = info.optimize;
  j["function"] = info.function;
  j["domain"] = info.domain;
  j["derivatives"] = info.derivatives;
  j["remesher"] = info.remesher;
  j["gmsh_rotated_metric_fix"] = info.gmsh_fix;
  j["converged"] = info.converged;
  j["final_output_seconds"] = info.final_output_seconds;
  nlohmann::json arr = nlohmann::json::array();
  for (const PassSummary& p : passes) {
    nlohmann::json q;
    q["pass"] = p.index;
    q["triangles"] = p.triangles;
    q["vertices"] = p.vertices;
    q["requested"] = number(p.requested);
    q["remeshings"] = p.remeshings;
    if (p.has_errors) {
      q["errors"] = {{"L2_P1", number(p.errors.L2_P1)}, {"H1_P1", number(p.errors.H1_P1)},
                     {"L2_P2", number(p.errors.L2_P2)}, {"H1_P2", number(p.errors.H1_P2)}};
      if (p.errors.has_p3) q["errors"]["L2_P3"] = number(p.errors.L2_P3), q["errors"]["H1_P3"] = number(p.errors.H1_P3);
    } else
      q["errors"] = nullptr;
    if (p.has_solution_errors)  // PDE cases: the finite element solution's true errors
      q["solution_errors"] = {{"L2", number(p.solution_l2)}, {"H1", number(p.solution_h1)}};
    q["quality"] = {{"S", number(p.quality.S)}, {"rho", number(p.quality.rho)}, {"sigma", number(p.quality.sigma)}};
    q["seconds"] = {{"derivatives", p.seconds.derivatives}, {"metric", p.seconds.metric},
                    {"regularise", p.seconds.regularise}, {"remesh", p.seconds.remesh},
                    {"errors", p.seconds.errors}, {"output", p.seconds.output}};
    q["edge_swaps"] = p.edge_swaps;
    q["vertex_moves"] = p.vertex_moves;
    q["optimization_seconds"] = p.swap_seconds;
    q["gmsh_seconds"] = {{"background", p.remesh_timings.background}, {"generate", p.remesh_timings.generate},
                         {"extract", p.remesh_timings.extract}};
    arr.push_back(std::move(q));
  }
  j["passes"] = std::move(arr);
  return j.dump(2) + "\n";
}

void write_summary(const std::filesystem::path& path, const RunInfo& info, const std::vector<PassSummary>& passes) {
  write_text_atomically(path, summary_json(info, passes));
}

}  // namespace anisometric
