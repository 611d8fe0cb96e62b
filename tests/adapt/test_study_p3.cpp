// P3 on the interior-layer PDE case (`anisometric study --case interior_layer --degree 3`): the
// errors on the adapted meshes converge at the optimal rates of degree 3 or faster, N^-3/2 in
// the H1 semi-norm (the H1 metric) and N^-2 in L2 (the L2 metric), for the P3 interpolant of
// the exact solution and for the finite element solution alike (section secOptAniso4p2: the
// error of the optimal metric at N triangles is C N^-(m-1)/2 in W^{1,p}, C N^-m/2 in L^p, m = 4).
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "anisometric/adapt/loop/pde_cases_study.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace anisometric;

#ifdef ANISOMETRIC_EXE
namespace {

// Fitted slope of log(column) against log(triangles) over the adapted rows of study.csv.
double adapted_slope(const fs::path& csv, const std::string& column) {
  std::vector<double> n, e;
  for (const auto& row : test::csv_rows(csv)) {
    if (!row.count("mesh") || row.at("mesh") != "adapted") continue;
    n.push_back(std::stod(row.at("triangles")));
    e.push_back(std::stod(row.at(column)));
  }
  REQUIRE(n.size() == 3);
  return fit_slope(n, e).slope;
}

}  // namespace

// Measured (one run each): H1 metric, interpolant -1.58, u_h -1.64; L2 metric, interpolant
// -2.28, u_h -2.26. The bounds leave 0.1 for BAMG's scatter between runs of other versions.
TEST_CASE("P3 on the interior layer: adapted errors at N^-1.5 (H1) and N^-2 (L2) or steeper") {
  const fs::path tmp = test::process_tmp("study-p3");
  const std::string base = "study --case interior_layer --degree 3 --targets 1000,2000,4000 -i 3 --no-uniform -q ";
  for (const auto& [norm, interp, fe, optimal] :
       {std::tuple{"H1", "interp_h1", "h1_error", -1.5}, std::tuple{"L2", "interp_l2", "l2_error", -2.0}}) {
    INFO("norm " << std::string(norm));
    const fs::path out = tmp / norm;
    const test::Run r = test::run_anisometric(base + "--norm " + norm + " --out " + out.string(), tmp);
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const double s_interp = adapted_slope(out / "study.csv", interp), s_fe = adapted_slope(out / "study.csv", fe);
    MESSAGE(std::string(norm) << "-P3 slopes: interpolant " << s_interp << ", u_h " << s_fe << " (optimal " << optimal << ")");
    CHECK(s_interp < optimal + 0.1);
    CHECK(s_fe < optimal + 0.1);
  }
  fs::remove_all(tmp);
}
#endif
