// Hostile input through the program: every reproducer of a crash, hang or blow-up ends with a
// clean message (or a run that says how it recovered), never a signal.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "anisometric/adapt/remesh/domain.hpp"
#include "cli_runner.hpp"

using namespace anisometric::test;
namespace fs = std::filesystem;

namespace {
const fs::path kData = fs::path(ANISOMETRIC_SOURCE_DIR) / "tests" / "adapt" / "data";
}

TEST_CASE("tanh(1e6 x): BAMG meshes it (sizes >= 1e-5 of the domain's diagonal), the run completes") {
  // BAMG aborted here ("area of Triangle < 0"; then the run went on with the metric of --alpha
  // 1000, test_loop.cpp checks that fallback); the loop's metrics no longer ask for edges
  // below 1e-5 of the domain's diagonal, where BAMG fails.
  const fs::path tmp = process_tmp("hostile-bamg");
  fs::remove_all(tmp);
  const Run r = run_anisometric("adapt --function 'tanh(1e6*x)' --target 500 --iterations 2 --accept-count-miss --out " + (tmp / "out").string(), tmp);
  CHECK(r.status == 0);  // before: "terminate called after throwing ... std::string", SIGABRT
  CHECK(r.out.find("warning: gmsh BAMG remeshing") == std::string::npos);
  CHECK(fs::exists(tmp / "out" / "final.msh"));
}

TEST_CASE("BAMG failure on a mesh whose boundary has a triangle of height 1e-9: a clean error, exit 1") {
  const fs::path tmp = process_tmp("hostile-sliver");
  fs::remove_all(tmp);
  const Run r = run_anisometric(
      "adapt --mesh " + (kData / "sliver_boundary.msh").string() + " --field u --target 500 --out " + (tmp / "out").string(), tmp);
  CHECK(r.status == 1);  // before: SIGABRT
  CHECK(r.err.find("gmsh BAMG remeshing") != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
  // height 1e-14: the boundary touches itself within rounding, refused before BAMG (exit 2)
  std::string text = slurp(kData / "sliver_boundary.msh");
  text.replace(text.find("1e-09"), 5, "1e-14");
  { std::ofstream(tmp / "sliver14.msh") << text; }
  const Run r14 = run_anisometric("adapt --mesh " + (tmp / "sliver14.msh").string() + " --field u --out " + (tmp / "out").string(), tmp);
  CHECK(r14.status == 2);
  CHECK(r14.err.find("must not touch") != std::string::npos);
}

TEST_CASE("metric never prints null: an overflowing shape matrix is an error") {
  const fs::path tmp = process_tmp("hostile-metric");
  // det = 1e400 and eigenvalues 1e308^2 overflowed to inf, printed as "det": null (exit 0)
  for (const std::string args : {"--norm L2 --degree 1 --derivatives 1e200,0,1e200",
                                 "--norm Lp --p 2 --degree 1 --derivatives 1,0,1 --floor 1e308"}) {
    const Run r = run_anisometric("metric " + args, tmp);
    CHECK_MESSAGE(r.status == 2, args);
    CHECK(r.out.find("null") == std::string::npos);
    CHECK(r.err.find("overflows") != std::string::npos);
  }
}

TEST_CASE("polygon domains: holes must lie inside the outer loop; no crossing or touching loops") {
  using anisometric::Domain;
  auto refused = [](const std::string& text, const std::string& why) {
    try {
      (void)Domain::parse(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(why) != std::string::npos;
    }
    return false;
  };
  // the hole outside the outer loop was meshed as domain (area 1 reported)
  CHECK(refused("polygon:0,0;1,0;0,1|5,5;6,5;5,6", "not inside the outer loop"));
  CHECK(refused("polygon:0,0;2,0;2,2;0,2|1,1;3,1;3,1.5", "cross"));                      // hole across the boundary
  CHECK(refused("polygon:0,0;2,2;2,0;0,1", "cross"));                                    // bow tie
  CHECK(refused("polygon:0,0;2,0;2,2;0,2|0,1;1,0.5;1,1.5", "lies on the edge"));         // hole touching it
  CHECK(refused("polygon:0,0;4,0;4,4;0,4|1,1;3,1;3,3;1,3|1.5,1.5;2.5,1.5;2,2.5", "inside hole"));
  const Domain ok = Domain::parse("polygon:0,0;2,0;2,2;0,2|0.5,0.5;1.5,0.5;1.5,1.5;0.5,1.5");
  CHECK(ok.area() == doctest::Approx(3.0));
  const Run r = run_anisometric("adapt --function x --domain 'polygon:0,0;1,0;0,1|5,5;6,5;5,6' --out " +
                                    (process_tmp("hostile-domain") / "out").string(), process_tmp("hostile-domain"));
  CHECK(r.status == 2);
  CHECK(r.err.find("hole 1 is not inside the outer loop") != std::string::npos);
}

TEST_CASE("a count that --hmin forbids: a warning and exit 3, or 0 with --accept-count-miss") {
  const fs::path tmp = process_tmp("hostile-count");
  fs::remove_all(tmp);
  const std::string args = "adapt --function 'x^2' --hmin 0.5 --target 500 -q --out " + (tmp / "out").string();
  const Run r = run_anisometric(args, tmp);
  CHECK(r.status == 3);  // before: 40 triangles (-92%), exit 0, no word
  CHECK(r.err.find("--hmin 0.5 leaves room for about") != std::string::npos);
  CHECK(fs::exists(tmp / "out" / "final.msh"));  // the outputs are complete
  const Run accepted = run_anisometric(args + " --accept-count-miss", tmp);
  CHECK(accepted.status == 0);
  CHECK(accepted.err.find("warning: the final mesh has") != std::string::npos);
}

namespace {
std::map<std::string, std::string> folder_content(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = slurp(e.path());
  return files;
}
std::size_t staging_folders(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".staging-") != std::string::npos;
  return n;
}
}  // namespace

TEST_CASE("all-or-nothing outputs: a failed run leaves the output folder exactly as it was") {
  const fs::path tmp = process_tmp("hostile-staged");
  fs::remove_all(tmp);
  fs::create_directories(tmp / "out");
  { std::ofstream(tmp / "out" / "notes.txt") << "the user's own file\n"; }
  const std::string out = " -q --out " + (tmp / "out").string();
  REQUIRE(run_anisometric("adapt --function 'x^2' --target 300 --iterations 3" + out, tmp).status == 0);
  const auto before = folder_content(tmp / "out");
  REQUIRE(before.count("iter_003.vtu") == 1);
  // BAMG fails in pass 1 (the tanh(1e6 x) abort used to leave new iter_001.vtu, summary.json
  // and adapt.pvd next to the old final.msh and iter_002/003)
  const Run failed = run_anisometric("adapt --mesh " + (kData / "sliver_boundary.msh").string() + " --field u --target 500" + out, tmp);
  CHECK(failed.status == 1);
  CHECK(folder_content(tmp / "out") == before);
  // an unwritable --output-mesh is refused before the run (it replaced 5 files first)
  const Run unwritable = run_anisometric("adapt --function 'x^2' --target 300 --output-mesh /proc/x.msh" + out, tmp);
  CHECK(unwritable.status == 2);
  CHECK(unwritable.err.find("/proc/x.msh") != std::string::npos);
  CHECK(folder_content(tmp / "out") == before);
  CHECK(staging_folders(tmp) == 0);
  // a shorter successful run replaces the outputs and drops the stale pass files only
  REQUIRE(run_anisometric("adapt --function 'y^2' --target 300 --iterations 1 --output-mesh " + (tmp / "m.vtu").string() + out, tmp)
              .status == 0);
  const auto after = folder_content(tmp / "out");
  CHECK(after.count("iter_002.vtu") == 0);
  CHECK(after.count("iter_003.vtu") == 0);
  CHECK(after.at("notes.txt") == before.at("notes.txt"));
  CHECK(after.at("iter_001.vtu") != before.at("iter_001.vtu"));
  CHECK(fs::exists(tmp / "m.vtu"));
  CHECK(staging_folders(tmp) == 0);
}

TEST_CASE("a function singular on the domain is refused with the point; steep ones still run") {
  const fs::path tmp = process_tmp("hostile-singular");
  fs::remove_all(tmp);
  // before: 1/(x-0.3) and tan(5x) exited 0 (L2 error 1.1e4); log and sqrt named a point outside the domain
  const std::map<std::string, std::string> where{{"1/(x-0.3)", "unbounded near (x, y) = (0.3, "},
                                                 {"tan(5*x)", "unbounded near (x, y) = (-0.314159"},
                                                 {"log(x)", "not finite at (x, y) = (-1, -1)"},
                                                 {"sqrt(x-0.5)", "not finite at (x, y) = (-1, -1)"},
                                                 {"1/(x^2+y^2)", "not finite at (x, y) = (0, 0)"}};
  for (const auto& [f, said] : where) {
    const Run r = run_anisometric("adapt --function '" + f + "' --target 300 --out " + (tmp / "out").string(), tmp);
    CHECK_MESSAGE(r.status == 2, f);
    CHECK_MESSAGE(r.err.find("--function is singular on the domain") != std::string::npos, f << ": " << r.err);
    CHECK_MESSAGE(r.err.find(said) != std::string::npos, f << ": " << r.err);
    CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
    CHECK_FALSE(fs::exists(tmp / "out"));
  }
  // the pole outside the domain: runs
  const Run outside = run_anisometric("adapt --function '1/(x-0.3)' --domain rect:0.5,1,0,1 --target 200 --iterations 1 "
                                      "--optimize off --accept-count-miss --out " + (tmp / "out").string(), tmp);
  CHECK(outside.status == 0);
  const Run steep = run_anisometric("adapt --function 'tanh(1e4*x)' --target 300 --iterations 1 --optimize off "
                                    "--accept-count-miss --out " + (tmp / "steep").string(), tmp);
  CHECK(steep.status == 0);
  CHECK(fs::exists(tmp / "steep" / "final.msh"));
}

TEST_CASE("constant powers GiNaC would evaluate exactly are refused at once: exit 2 with the reason") {
  const fs::path tmp = process_tmp("hostile-power");
  fs::remove_all(tmp);
  // before: `adapt --function '2^222222222*x'` hung with growing memory inside GiNaC's parser
  const std::map<std::string, std::string> said{{"2^222222222*x", "\"2^222222222\" is out of the range of double precision"},
                                                {"9^+-9^26 ", "\"9^+-9^26\" is out of the range of double precision"},
                                                {"(1+1/2^222222222)(x)", "\"2^222222222\" is out of the range"},
                                                {"(2*x)^99999999", "too large an exponent"}};
  for (const auto& [f, reason] : said) {
    const Run r = run_anisometric("adapt --function '" + f + "' --target 300 --out " + (tmp / "out").string(), tmp);
    CHECK_MESSAGE(r.status == 2, f);
    CHECK_MESSAGE(r.err.find("malformed --function: position ") != std::string::npos, f << ": " << r.err);
    CHECK_MESSAGE(r.err.find(reason) != std::string::npos, f << ": " << r.err);
    CHECK_FALSE(fs::exists(tmp / "out"));
  }
}

TEST_CASE("a pole just outside the L-shape: the first background takes the function on the domain only") {
  const fs::path tmp = process_tmp("hostile-pole-outside");
  fs::remove_all(tmp);
  // (0.5, 0.5) is in the removed quadrant. Before, the first background (a grid on the bounding
  // box) sampled the function at the pole's neighbours: its metric there took the whole count,
  // the pass gave 130 triangles for 2000 and the run exited 3
  const Run r = run_anisometric("adapt --function '1/((x-0.5)^2+(y-0.5)^2)' --domain lshape --target 2000 --iterations 1 "
                                "--optimize off --out " + (tmp / "out").string(), tmp);
  CHECK_MESSAGE(r.status == 0, r.err);
  CHECK(r.err.find("warning") == std::string::npos);
  CHECK(fs::exists(tmp / "out" / "final.msh"));
}
