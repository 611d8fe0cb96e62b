// For the PDE studies: `anisometric study --grading G --lipschitz L --remesher R
// --gradation X --smoothing K` reach the adaptation loop (a 'regularise' time, S/rho/sigma and
// the settings in study.csv), default per metric as in `anisometric adapt`, and bad values are
// refused with exit status 2 and a one-line message.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/loop/pde_cases_study.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace anisometric;

TEST_CASE("default_regularisation: lipschitz 0.5 only for the stretched H1/W1p P1 metric, else grading 1") {
  MetricSpec s;
  s.norm = Norm::W1p;
  s.degree = 1;
  for (double alpha : {0.0, 30.0, 100.0}) {
    s.alpha = alpha;
    CHECK(default_regularisation(s).lipschitz == 0.5);
    CHECK(default_regularisation(s).grading == 0);
  }
  s.alpha = 10;
  CHECK(default_regularisation(s).lipschitz == 0);
  CHECK(default_regularisation(s).grading == 1);
  s.alpha = 100;
  s.degree = 2;
  CHECK(default_regularisation(s).grading == 1);
  s.degree = 1;
  s.norm = Norm::Lp;
  CHECK(default_regularisation(s).lipschitz == 0);
}

TEST_CASE("run_study refuses negative or non-finite regularisation and unknown remeshers") {
  StudyOptions o;
  o.targets = {300};
  o.uniform = false;
  o.regularisation.grading = -1;
  CHECK_THROWS_AS(run_study(o), std::invalid_argument);
  o.regularisation.grading = 0;
  o.regularisation.lipschitz = INFINITY;
  CHECK_THROWS_AS(run_study(o), std::invalid_argument);
  o.regularisation.lipschitz = 0;
  o.remesher = "triangle";
  CHECK_THROWS_AS(run_study(o), std::invalid_argument);
}

#ifdef ANISOMETRIC_EXE
namespace {

// The adapted row of study.csv, by column name.
std::map<std::string, std::string> adapted_row(const fs::path& csv) {
  for (const auto& row : test::csv_rows(csv))
    if (row.count("mesh") && row.at("mesh") == "adapted") return row;
  return {};
}

double num(const std::map<std::string, std::string>& row, const std::string& key) {
  auto it = row.find(key);
  REQUIRE_MESSAGE(it != row.end(), "study.csv has no column " << key);
  return std::stod(it->second);
}

}  // namespace

TEST_CASE("study --lipschitz/--grading reach the loop: regularise time, S/rho/sigma and the settings in study.csv") {
  const fs::path tmp = test::process_tmp("study-reg");
  const std::string base = "study --case interior_layer --norm H1 --degree 1 --alpha 30 --targets 600 -i 2 --tolerance 0.1 --no-uniform -q ";
  const std::string metric_only = "--optimize off ";
  // off: no regularisation time
  const test::Run off = test::run_anisometric(base + metric_only + "--grading 0 --lipschitz 0 --out " + (tmp / "off").string(), tmp);
  REQUIRE_MESSAGE(off.status == 0, off.err);
  const auto a = adapted_row(tmp / "off" / "study.csv");
  REQUIRE_FALSE(a.empty());
  CHECK(num(a, "regularise_passes_s") == 0);
  CHECK(num(a, "lipschitz") == 0);
  CHECK(num(a, "grading") == 0);
  CHECK(num(a, "S") >= 1);
  CHECK(num(a, "rho") > 1);
  CHECK(num(a, "sigma") >= 1);
  CHECK(a.at("remesher") == "gmsh");
  CHECK(a.at("optimize") == "off");
  // a firm bound: time spent regularising, fewer slivers, BAMG gradation/smoothing off
  const test::Run on = test::run_anisometric(base + metric_only + "--grading 0 --lipschitz 0.35 --out " + (tmp / "on").string(), tmp);
  REQUIRE_MESSAGE(on.status == 0, on.err);
  const auto b = adapted_row(tmp / "on" / "study.csv");
  REQUIRE_FALSE(b.empty());
  MESSAGE("S " << num(a, "S") << " -> " << num(b, "S") << ", H1 " << num(a, "h1_error") << " -> " << num(b, "h1_error"));
  CHECK(num(b, "regularise_passes_s") > 0);
  CHECK(num(b, "lipschitz") == doctest::Approx(0.35));
  CHECK(num(b, "gradation") == 0);
  CHECK(num(b, "smoothing") == 0);
  CHECK(num(b, "S") < num(a, "S"));
  CHECK(std::fabs(num(b, "triangles") / 600 - 1) <= 0.1);
  // the defaults of `anisometric adapt`: H1-P1 alpha 30 -> lipschitz 0.5; L2 -> grading 1
  const test::Run d1 = test::run_anisometric(base + "--out " + (tmp / "d1").string(), tmp);
  REQUIRE_MESSAGE(d1.status == 0, d1.err);
  const auto c = adapted_row(tmp / "d1" / "study.csv");
  CHECK(num(c, "lipschitz") == 0.5);
  CHECK(num(c, "grading") == 0);
  CHECK(num(c, "gradation") == 0);
  CHECK(c.at("optimize") == "on");  // the optimiser with the recovered derivatives, by default
  CHECK(num(c, "sliverness_weight") == doctest::Approx(0.01));
  const test::Run d2 = test::run_anisometric(
      "study --case interior_layer --norm L2 --targets 400 -i 1 --tolerance 0.2 --no-uniform -q --out " + (tmp / "d2").string(), tmp);
  REQUIRE_MESSAGE(d2.status == 0, d2.err);
  const auto e = adapted_row(tmp / "d2" / "study.csv");
  CHECK(num(e, "grading") == 1);
  CHECK(num(e, "lipschitz") == 0);
  CHECK(num(e, "regularise_passes_s") > 0);
  CHECK(num(e, "sliverness_weight") == doctest::Approx(0.003));
  fs::remove_all(tmp);
}

TEST_CASE("study: negative --grading/--lipschitz and unknown --remesher are refused with exit 2 and one line") {
  const fs::path tmp = test::process_tmp("study-bad");
  for (const std::string bad : {"--grading -1", "--lipschitz -0.5", "--lipschitz inf", "--remesher triangle",
                                 "--sliverness-weight -1", "--sliverness-weight nan", "--optimize maybe"}) {
    const test::Run r = test::run_anisometric("study --targets 400 -i 1 --no-uniform -q " + bad + " --out " + (tmp / "out").string(), tmp);
    INFO(bad << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(bad.substr(0, bad.find(' '))) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find("anisometric study: ") == 0);
  }
  fs::remove_all(tmp);
}
#endif
