// `anisometric adapt --grading G --lipschitz L` (thesis Part III, graded and
// quasi-acute metrics) are accepted, recorded in summary.json, refused when negative, and the
// regularised metric gives BAMG meshes with fewer slivers.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/loop/test_case.hpp"

namespace fs = std::filesystem;
using namespace anisometric;

TEST_CASE("regularised metric: fewer slivers (lower mean S) for the H1-P1 alpha=100 metric, count still met") {
  // The thesis' hard case: the very anisotropic H1-P1 metric (alpha = 100) is realised by BAMG
  // as obtuse slivers; the quasi-acute bound on H^(-1/2) removes many of them.
  auto remesher = make_gmsh_bamg_remesher();
  AdaptProblem problem{Domain::rectangle(-1, 1, -1, 1), reference_function(), {}, {}, {}};
  AdaptOptions o;
  o.metric.spec.norm = Norm::W1p;
  o.metric.spec.degree = 1;
  o.metric.spec.alpha = 100;
  o.metric.target_triangles = 1000;
  o.metric.hmax = 2;
  o.loop.iterations = 2;
  o.optimiser = {.swap_edges = false, .relocate_vertices = false};
  const AdaptResult raw = run_adaptation(problem, o, *remesher);
  o.regularisation.lipschitz = 0.35;  // a firm bound: S drops by ~30% (0.5: ~20-25%, too close to run-to-run noise)
  const AdaptResult reg = run_adaptation(problem, o, *remesher);
  const PassResult &a = raw.passes.back(), &b = reg.passes.back();
  MESSAGE("S " << a.quality.S << " -> " << b.quality.S << ", H1-P1 " << a.errors.H1_P1 << " -> " << b.errors.H1_P1
               << ", regularise " << b.seconds.regularise << " s");
  CHECK(b.quality.S < 0.85 * a.quality.S);
  CHECK(std::fabs(static_cast<double>(b.triangles) / 1000 - 1) <= 0.03);
  CHECK(b.seconds.regularise > 0);
  CHECK(a.seconds.regularise == 0);
}

TEST_CASE("the loop refuses negative or non-finite regularisation strengths") {
  auto remesher = make_gmsh_bamg_remesher();
  AdaptProblem problem{Domain::rectangle(-1, 1, -1, 1), reference_function(), {}, {}, {}};
  AdaptOptions o;
  o.metric.target_triangles = 200;
  o.regularisation.grading = -1;
  CHECK_THROWS_AS(run_adaptation(problem, o, *remesher), std::invalid_argument);
  o.regularisation.grading = 0;
  o.regularisation.lipschitz = NAN;
  CHECK_THROWS_AS(run_adaptation(problem, o, *remesher), std::invalid_argument);
}

#ifdef ANISOMETRIC_EXE
namespace {
const fs::path tmp_root = fs::path(ANISOMETRIC_TEST_TMP) / ("reg-" + std::to_string(::getpid()));

int run(const std::string& args, std::string& err) {
  fs::create_directories(tmp_root);
  const fs::path e = tmp_root / "stderr.txt";
  const std::string cmd = std::string(ANISOMETRIC_EXE) + " " + args + " > /dev/null 2> " + e.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream in(e);
  std::stringstream s;
  s << in.rdbuf();
  err = s.str();
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}
}  // namespace

TEST_CASE("adapt --grading/--lipschitz: recorded in summary.json with a 'regularise' stage; negative refused") {
  const fs::path d = tmp_root / "ok";
  std::string err;
  REQUIRE(run("adapt --case reference --norm H1 --alpha 30 --target 400 -i 1 --optimize off --grading 1 --lipschitz 0.5 "
              "--no-errors --out " + d.string(), err) == 0);
  std::ifstream in(d / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["grading"].get<double>() == 1.0);
  CHECK(j["lipschitz"].get<double>() == 0.5);
  CHECK(j["optimize"] == "off");
  REQUIRE(j["passes"].size() == 1);
  CHECK(j["passes"][0]["seconds"]["regularise"].get<double>() > 0);
  for (const std::string bad : {"--grading -1", "--lipschitz -0.5", "--lipschitz inf"}) {
    const int status = run("adapt --case reference --target 400 -i 1 " + bad + " --out " + (tmp_root / "bad").string(), err);
    INFO(bad << ": " << err);
    CHECK(status == 2);
    CHECK(err.find("must be >= 0") != std::string::npos);
  }
  fs::remove_all(tmp_root);
}

TEST_CASE("adapt --sliverness-weight: the default (the error alone) recorded in summary.json, explicit value kept, negative refused") {
  std::string err;
  const auto weight_of = [&](const std::string& args) {
    const fs::path d = tmp_root / "sw";
    fs::remove_all(d);
    REQUIRE(run("adapt --case reference --target 300 -i 1 --no-errors " + args + " --out " + d.string(), err) == 0);
    std::ifstream in(d / "summary.json");
    return nlohmann::json::parse(in)["sliverness_weight"].get<double>();
  };
  CHECK(weight_of("--norm H1 --degree 1 --alpha 100") == 0.0);  // the exact W^{1,p} error pays for its slivers
  CHECK(weight_of("--norm L2 --degree 2") == 0.0);
  CHECK(weight_of("--norm H1 --degree 2") == 0.0);
  CHECK(weight_of("--norm H1 --degree 1 --sliverness-weight 0.01") == 0.01);
  CHECK(weight_of("--norm L2 --degree 1 --sliverness-weight 0.5") == 0.5);
  CHECK(weight_of("--norm L2 --degree 1 --optimize off") == 0.0);  // no optimiser, no penalty
  for (const std::string bad : {"--sliverness-weight -1", "--sliverness-weight nan"}) {
    const int status = run("adapt --case reference --target 300 -i 1 " + bad + " --out " + (tmp_root / "bad").string(), err);
    INFO(bad << ": " << err);
    CHECK(status == 2);
    CHECK(err.find("--sliverness-weight must be >= 0") != std::string::npos);
  }
  fs::remove_all(tmp_root);
}

TEST_CASE("adapt --no-swaps / --no-moves: the optimiser keeps the other half") {
  std::string err;
  const auto counts = [&](const std::string& flag) {
    const fs::path d = tmp_root / "half";
    fs::remove_all(d);
    REQUIRE(run("adapt --case reference --norm H1 --target 300 -i 1 --no-errors --optimize on " + flag + " --out " + d.string(),
                err) == 0);
    std::ifstream in(d / "summary.json");
    const nlohmann::json p = nlohmann::json::parse(in)["passes"].back();
    return std::pair{p["edge_swaps"].get<std::size_t>(), p["vertex_moves"].get<std::size_t>()};
  };
  const auto [s1, m1] = counts("--no-swaps");
  CHECK(s1 == 0);
  CHECK(m1 > 0);
  const auto [s2, m2] = counts("--no-moves");
  CHECK(s2 > 0);
  CHECK(m2 == 0);
  fs::remove_all(tmp_root);
}
#endif
