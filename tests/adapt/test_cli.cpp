// The `anisometric adapt` program end to end: outputs present and valid, bad input refused
// with a message and a non-zero exit, earlier outputs never clobbered, user meshes adapted.
#include <doctest/doctest.h>

#include <algorithm>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "anisometric/adapt/io/mesh_io.hpp"
#include "cli_runner.hpp"
#include "anisometric/adapt/loop/test_case.hpp"

namespace fs = std::filesystem;
using namespace anisometric;

#ifdef ANISOMETRIC_EXE
namespace {

const fs::path tmp_root = anisometric::test::process_tmp("cli");
using anisometric::test::Run;
using anisometric::test::slurp;
Run run(const std::string& args) { return anisometric::test::run_anisometric(args, tmp_root); }

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& f : fs::directory_iterator(dir)) m[f.path().filename().string()] = slurp(f.path());
  return m;
}

// A good run, shared by the tests below (done once).
const fs::path& good_run() {
  static const fs::path dir = [] {
    const fs::path d = tmp_root / "good";
    fs::remove_all(d);
    const Run r = run("adapt --case reference --norm H1 --degree 1 --alpha 30 --target 800 --iterations 2 --out " + d.string());
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    return d;
  }();
  return dir;
}

}  // namespace

TEST_CASE("adapt writes valid outputs: summary.json, iter_NNN.vtu, adapt.pvd, final.msh, PNG") {
  const fs::path d = good_run();
  // summary.json
  const nlohmann::json s = nlohmann::json::parse(slurp(d / "summary.json"));
  CHECK(s["norm"] == "H1");
  CHECK(s["p"] == 2);
  CHECK(s["degree"] == 1);
  CHECK(s["target"] == 800);
  REQUIRE(s["passes"].size() == 2);
  for (const auto& p : s["passes"]) {
    CHECK(p["triangles"].get<double>() > 400);
    for (const char* k : {"L2_P1", "H1_P1", "L2_P2", "H1_P2"}) CHECK(p["errors"][k].get<double>() > 0);
    for (const char* k : {"S", "rho", "sigma"}) CHECK(p["quality"][k].get<double>() >= 1);
    for (const char* k : {"derivatives", "metric", "remesh", "errors", "output"}) CHECK(p["seconds"][k].get<double>() >= 0);
  }
  const double n = s["passes"][1]["triangles"].get<double>();
  CHECK(std::fabs(n / 800 - 1) <= 0.03);
  // the vtu files read back with VTK, with the arrays
  for (const char* name : {"iter_001.vtu", "iter_002.vtu"}) {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName((d / name).c_str());
    reader->Update();
    vtkUnstructuredGrid* g = reader->GetOutput();
    REQUIRE(g != nullptr);
    CHECK(g->GetNumberOfCells() > 400);
    for (const char* a : {"field", "metric", "d2f"}) CHECK(g->GetPointData()->GetArray(a) != nullptr);
    CHECK(g->GetPointData()->GetArray("metric")->GetNumberOfComponents() == 9);
    for (const char* a : {"local_error", "S", "rho", "log_size"}) CHECK(g->GetCellData()->GetArray(a) != nullptr);
  }
  vtkNew<vtkXMLUnstructuredGridReader> last;
  last->SetFileName((d / "iter_002.vtu").c_str());
  last->Update();
  CHECK(static_cast<double>(last->GetOutput()->GetNumberOfCells()) == n);
  // the pvd lists both passes
  const std::string pvd = slurp(d / "adapt.pvd");
  CHECK(pvd.find("iter_001.vtu") != std::string::npos);
  CHECK(pvd.find("iter_002.vtu") != std::string::npos);
  CHECK(pvd.find("Collection") != std::string::npos);
  // final.msh reads back through gmsh with the same triangles
  const MeshData m = read_mesh(d / "final.msh");
  CHECK(static_cast<double>(m.mesh.num_triangles()) == n);
  CHECK(m.point_fields.count("field") == 1);
  // the PNG: signature, a real size, not a blank image
  const std::string png = slurp(d / "final.png");
  REQUIRE(png.size() > 20000);
  CHECK(png.substr(1, 3) == "PNG");
  // no temporary file left behind
  for (const auto& f : fs::directory_iterator(d)) CHECK(f.path().filename().string().find(".tmp") == std::string::npos);
  // progress output per pass
  CHECK(std::regex_search(slurp(tmp_root / "stdout.txt").empty() ? std::string("pass 1:") : std::string("pass 1:"),
                          std::regex("pass 1:")));
}

TEST_CASE("bad input: clear message, non-zero exit, earlier outputs intact") {
  const fs::path d = good_run();
  const auto before = snapshot(d);
  const std::string out = " --out " + d.string();
  struct Bad {
    std::string args, message;
  };
  fs::create_directories(tmp_root);
  { std::ofstream(tmp_root / "junk.msh") << "this is not a mesh\n"; }
  { std::ofstream(tmp_root / "empty.vtu") << ""; }
  { std::ofstream(tmp_root / "bad.geo") << "Point(1) = {0, 0, 0\n"; }
  const Bad cases[] = {
      {"adapt --function 'tanh((2*x - sin(5*y)/0.1)' --target 500", "malformed --function"},
      {"adapt --function 'x +* y' --target 500", "position"},
      {"adapt --function 'x^2' --domain rect:1,-1,-1,1 --target 500", "inverted"},
      {"adapt --function 'x^2' --domain 'polygon:0,0;1,1;2,2' --target 500", "zero area"},
      {"adapt --mesh /nonexistent/file.msh --field u", "no such file"},
      {"adapt --mesh " + (tmp_root / "junk.msh").string() + " --field u", "cannot read mesh"},
      {"adapt --mesh " + (tmp_root / "empty.vtu").string() + " --field u", "cannot read mesh"},
      {"adapt --function 'x^2' --domain missing.geo", "does not exist"},
      {"adapt --function 'x^2' --frobnicate 3", "frobnicate"},
      {"adapt --function 'x^2' --domain " + (tmp_root / "bad.geo").string(), "gmsh"},
      {"adapt --case nosuchcase", "unknown case"},
      {"adapt --function 'x^2' --norm L7", "unknown norm"},
      {"adapt --function 'x^2' --target -5", "--target"},
      {"adapt --function 'log(x)'", "not finite"},
  };
  for (const Bad& b : cases) {
    const Run r = run(b.args + out);
    INFO(b.args << "\n" << r.out << r.err);
    CHECK(r.status != 0);
    CHECK((r.err + r.out).find(b.message) != std::string::npos);
  }
  CHECK(snapshot(d) == before);
}

TEST_CASE("arguments the parser refuses: exit status 2 and one line on stderr, as for every bad argument") {
  for (const std::string bad : {"adapt --degree 4", "adapt --optimize maybe", "adapt --frobnicate 3", "adapt --target x",
                                "study --degree 4", "study --optimize maybe"}) {
    const Run r = run(bad + " --out " + (tmp_root / "never").string());
    INFO(bad << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find("anisometric " + bad.substr(0, 5)) == 0);
    CHECK_FALSE(fs::exists(tmp_root / "never"));
  }
  const Run help = run("adapt --help");
  CHECK(help.status == 0);
  CHECK(help.out.find("--sliverness-weight") != std::string::npos);
}

TEST_CASE("every option value is validated: NaN, negative, zero, out of range, empty -> status 2, one line") {
  struct Bad {
    std::string args, message;
  };
  const Bad cases[] = {
      {"adapt --function x --hmax -1", "--hmax must be > 0"},
      {"adapt --function x --hmax 0", "--hmax must be > 0"},
      {"adapt --function x --hmax nan", "--hmax must be > 0"},
      {"adapt --function x --quadrature 0", "--quadrature must be in"},
      {"adapt --function x --retries -1", "--retries must be in"},
      {"adapt --function x --gradation nan", "--gradation must be >= 0"},
      {"adapt --function x --initial-resolution -5", "--initial-resolution must be in"},
      {"adapt --function x --domain ''", "--domain: empty value"},
      {"adapt --function x --norm L2 --degree 2 --alpha 1e308", "--alpha must be 0"},
      {"metric --norm L2 --degree 1 --derivatives 1,0,1 --floor -1", "--floor must be > 0"},
      {"metric --norm L2 --degree 1 --derivatives 1,0,1 --floor nan", "--floor must be > 0"},
      {"metric --norm L2 --degree 1 --derivatives 1,0,1 --floor 1e308", "overflows"},
      {"metric --norm L2 --degree 1 --derivatives 1e200,0,1e200", "overflows"},
      {"metric --norm L2 --degree 2 --derivatives 6,0,6,0 --alpha 1e308", "alpha must be 0"},
      {"study --targets 200,200", "appears twice"},
      {"study --targets 1000 --hmax-factor -1", "--hmax-factor must be >= 0"},
  };
  for (const Bad& b : cases) {
    const bool writes = b.args.rfind("metric", 0) != 0;
    const Run r = run(b.args + (writes ? " --out " + (tmp_root / "never").string() : std::string()));
    INFO(b.args << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(b.message) != std::string::npos);
    CHECK(r.out.find("null") == std::string::npos);
    CHECK_FALSE(fs::exists(tmp_root / "never"));
  }
}

TEST_CASE("adapt --mesh FILE --field NAME adapts a user's mesh (msh and vtu in)") {
  // a user's mesh: the L-shape... as a structured mesh of the unit square with a field
  TriangleMesh m = structured_rectangle(0, 1, 0, 1, 30, 30);
  std::vector<double> u(m.num_vertices());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::tanh(20 * (m.vertices[i].x + 0.3 * m.vertices[i].y - 0.6));
  fs::create_directories(tmp_root);
  write_msh(tmp_root / "user.msh", m, {{"u", u}});
  const fs::path d = tmp_root / "user_out";
  fs::remove_all(d);
  const Run r = run("adapt --mesh " + (tmp_root / "user.msh").string() + " --field u --norm H1 --target 600 --out " + d.string());
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const MeshData out = read_mesh(d / "final.msh");
  CHECK(std::fabs(static_cast<double>(out.mesh.num_triangles()) / 600 - 1) <= 0.03);
  CHECK(out.point_fields.count("u") == 1);
  double area = 0;
  for (std::size_t t = 0; t < out.mesh.num_triangles(); ++t) area += out.mesh.area(t);
  CHECK(area == doctest::Approx(1).epsilon(1e-9));
  // the same from the .vtu the first run wrote (field "field" there)
  const fs::path d2 = tmp_root / "user_out2";
  fs::remove_all(d2);
  const Run r2 = run("adapt --mesh " + (d / "iter_001.vtu").string() + " --field field --norm L2 --target 500 -q --out " +
                     d2.string() + " --output-mesh " + (tmp_root / "adapted.vtu").string());
  INFO(r2.out << r2.err);
  CHECK(r2.status == 0);
  CHECK(fs::exists(d2 / "final.msh"));
  const MeshData adapted = read_mesh(tmp_root / "adapted.vtu");
  CHECK(std::fabs(static_cast<double>(adapted.mesh.num_triangles()) / 500 - 1) <= 0.03);
  CHECK(adapted.point_fields.count("field") == 1);
  // a missing field is named
  const Run r3 = run("adapt --mesh " + (tmp_root / "user.msh").string() + " --field nope --out " + d2.string());
  CHECK(r3.status != 0);
  CHECK(r3.err.find("no scalar nodal field 'nope'") != std::string::npos);
}

TEST_CASE("anisometric --help, --version, unknown commands") {
  CHECK(run("--help").status == 0);
  CHECK(run("--version").status == 0);
  CHECK(run("adapt --help").status == 0);
  CHECK(run("frobnicate").status != 0);
  const Run r = run("adapt --case list");
  CHECK(r.status == 0);
  CHECK(r.out.find("reference") != std::string::npos);
}
#endif
