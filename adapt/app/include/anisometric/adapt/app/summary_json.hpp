#pragma once
// summary.json: the run's parameters and, per pass, counts, the four interpolation errors,
// the quality measures and the per-stage timings. Written atomically.
// Inputs: the run's parameters and the pass summaries. Throws std::runtime_error when the file
// cannot be written.
#include <filesystem>
#include <string>
#include <vector>

#include "anisometric/adapt/loop/adaptation_loop.hpp"

namespace anisometric {

struct RunInfo {
  std::string norm = "L2";  // L2, Lp, H1, W1p
  double p = 2;
  int degree = 1;
  double target = 2000;
  double alpha = 0, hmin = 0, hmax = 0;
  double grading = 0, lipschitz = 0;  // metric regularisation (thesis Part III; 0 = off)
  double sliverness_weight = 0;       // the optimiser's S(T)^2 penalty (0 = off or no optimiser)
  std::string optimize;               // error-driven post-processing: on / off
  std::string function, domain, derivatives, remesher;
  bool gmsh_fix = false;
  bool converged = false;
  double final_output_seconds = 0;  // final.msh + final.png (after the last pass)
};

std::string summary_json(const RunInfo& info, const std::vector<PassSummary>& passes);
void write_summary(const std::filesystem::path& path, const RunInfo& info, const std::vector<PassSummary>& passes);

}  // namespace anisometric
