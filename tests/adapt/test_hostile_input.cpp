// Hostile input through the program: every reproducer of a crash, hang or blow-up ends with a
// clean message (or a run that says how it recovered), never a signal.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "cli_runner.hpp"

using namespace anisometric::test;
namespace fs = std::filesystem;

namespace {
const fs::path kData = fs::path(ANISOMETRIC_SOURCE_DIR) / "tests" / "adapt" / "data";
}

TEST_CASE("BAMG failure on tanh(1e6 x): the run goes on with the metric of --alpha 1000 and says so") {
  const fs::path tmp = process_tmp("hostile-bamg");
  fs::remove_all(tmp);
  const Run r = run_anisometric("adapt --function 'tanh(1e6*x)' --target 500 --iterations 2 --out " + (tmp / "out").string(), tmp);
  CHECK(r.status == 0);  // before: "terminate called after throwing ... std::string", SIGABRT
  CHECK(r.out.find("warning: gmsh BAMG remeshing") != std::string::npos);
  CHECK(r.out.find("--alpha 1000") != std::string::npos);
  CHECK(fs::exists(tmp / "out" / "final.msh"));
}

TEST_CASE("BAMG failure on a mesh whose boundary has a triangle of height 1e-14: a clean error, exit 1") {
  const fs::path tmp = process_tmp("hostile-sliver");
  fs::remove_all(tmp);
  const Run r = run_anisometric(
      "adapt --mesh " + (kData / "sliver_boundary.msh").string() + " --field u --target 500 --out " + (tmp / "out").string(), tmp);
  CHECK(r.status == 1);  // before: SIGABRT
  CHECK(r.err.find("gmsh BAMG remeshing") != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
}
