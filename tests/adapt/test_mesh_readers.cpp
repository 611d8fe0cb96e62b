// The mesh file parsers on hostile input: each reproducer that crashed, hung or allocated
// without bound inside gmsh or VTK is now a one-line error; valid files still read.
#include <doctest/doctest.h>

#include <gmsh.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/adapt/io/mesh_io.hpp"
#include "anisometric/adapt/io/mesh_readers.hpp"
#include "anisometric/adapt/io/vtk_output.hpp"
#include "cli_runner.hpp"

using namespace anisometric;
namespace fs = std::filesystem;

namespace {

TriangleMesh square_mesh() { return structured_rectangle(0, 1, 0, 1, 4, 4); }

std::map<std::string, std::vector<double>> x_field(const TriangleMesh& m) {
  std::vector<double> u;
  for (const Vec2& p : m.vertices) u.push_back(p.x + 2 * p.y);
  return {{"u", u}};
}

std::string written_msh(const fs::path& dir, bool msh2 = false) {
  fs::create_directories(dir);
  const TriangleMesh m = square_mesh();
  write_msh(dir / "m.msh", m, x_field(m), msh2);
  return test::slurp(dir / "m.msh");
}

// The text of `s` with the first match of `pattern` replaced.
std::string mutate(const std::string& s, const std::string& pattern, const std::string& by) {
  const std::string out = std::regex_replace(s, std::regex(pattern), by, std::regex_constants::format_first_only);
  REQUIRE(out != s);
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("msh: a valid 4.1 and 2.2 file reads as the mesh and field written") {
  const fs::path dir = test::process_tmp("readers-valid");
  for (bool msh2 : {false, true}) {
    const MeshData d = validate_mesh_data(parse_msh(written_msh(dir, msh2)));
    CHECK(d.mesh.num_triangles() == 32);
    CHECK(d.mesh.num_vertices() == 25);
    REQUIRE(d.point_fields.count("u") == 1);
    for (std::size_t i = 0; i < d.mesh.num_vertices(); ++i)
      CHECK(d.point_fields.at("u")[i] == doctest::Approx(d.mesh.vertices[i].x + 2 * d.mesh.vertices[i].y));
  }
}

TEST_CASE("msh: bad node references, tags and counts are one-line errors (gmsh crashed or hung on them)") {
  const std::string good = written_msh(test::process_tmp("readers-bad"));
  // an element's node reference set to -1 or 2^31 (SIGSEGV in gmsh's getElementsByType)
  for (const std::string ref : {"-1", "2147483648"}) {
    const std::string bad = mutate(good, R"((\$Elements\n[^\n]*\n[^\n]*\n\d+ )\d+)", "$1" + ref);
    const std::string e = error_of([&] { (void)validate_mesh_data(parse_msh(bad)); });
    CHECK_MESSAGE(!e.empty(), ref);
  }
  // a $NodeData node tag -2147483649 (SIGSEGV in gmsh's PViewDataGModel::readMSH)
  const std::string bad_data = mutate(good, R"((\$NodeData\n(?:[^\n]*\n){8})\d+)", "$1-2147483649");
  CHECK(error_of([&] { (void)parse_msh(bad_data); }).find("node tag") != std::string::npos);
  // a node tag 99999999999 (gmsh::open hung with growing memory): read in no time; the
  // elements then refer to a node the file does not give
  const auto t0 = std::chrono::steady_clock::now();
  const std::string big_tag = mutate(good, R"((\$Nodes\n[^\n]*\n[^\n]*\n)1\n)", "$0199999999999\n");
  CHECK(error_of([&] { (void)parse_msh(big_tag); }).find("refers to node 1,") != std::string::npos);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 5);
  // a count far beyond the file's size is refused before anything is allocated
  const std::string huge = mutate(good, R"(\$Nodes\n1 25 1 25\n2 1 0 25)", "$$Nodes\n1 25 1 25\n2 1 0 400000000000");
  CHECK(error_of([&] { (void)parse_msh(huge); }).find("exceeds the file's size") != std::string::npos);
}

TEST_CASE("msh and vtu: a node at y = 1e308 is refused before the remesher sees it (gmsh's octree grew without bound)") {
  const std::string good = written_msh(test::process_tmp("readers-far"));
  // node 7, at (0.25, 0.25), is interior in the 4x4 grid: its coordinates are the 7th line after the 25 tags
  const std::string far = mutate(good, R"((\$Nodes\n(?:[^\n]*\n){33})([^ ]+) [^ ]+ )", "$1$2 1e308 ");
  const std::string e = error_of([&] { (void)validate_mesh_data(parse_msh(far)); });
  CHECK(e.find("outside the accepted range") != std::string::npos);
  const std::string vtu =
      "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\"><UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 1 1e308 0 0 1 0</DataArray></Points>"
      "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 0 2 3</DataArray>"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3 6</DataArray>"
      "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">5 5</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>";
  CHECK(error_of([&] { (void)validate_mesh_data(parse_vtu(vtu)); }).find("outside the accepted range") != std::string::npos);
  const MeshData ok = validate_mesh_data(parse_vtu(std::regex_replace(vtu, std::regex("1e308"), "1")));
  CHECK(ok.mesh.num_triangles() == 2);
}

TEST_CASE("msh: a node moved across its neighbours (a fold) is refused") {
  const std::string good = written_msh(test::process_tmp("readers-fold"));
  // interior node 7 at (0.25, 0.25) moved to (0.25, 0.75), over the next row
  const std::string folded = mutate(good, R"((\$Nodes\n(?:[^\n]*\n){33})([^ ]+) [^ ]+ )", "$1$2 0.75 ");
  CHECK(error_of([&] { (void)validate_mesh_data(parse_msh(folded)); }).find("overlap") != std::string::npos);
}

TEST_CASE("msh: the mesh written twice (gmsh.write, then gmsh.view.write with append) is one mesh") {
  const fs::path dir = test::process_tmp("readers-twice");
  fs::create_directories(dir);
  const TriangleMesh m = square_mesh();
  gmsh_session::guarded("test", [&] {
    gmsh::clear();
    gmsh::model::add("twice");
    const int s = gmsh::model::addDiscreteEntity(2);
    std::vector<std::size_t> tags;
    std::vector<double> xyz, u;
    for (std::size_t i = 0; i < m.num_vertices(); ++i)
      tags.push_back(i + 1), xyz.insert(xyz.end(), {m.vertices[i].x, m.vertices[i].y, 0}), u.push_back(m.vertices[i].y);
    gmsh::model::mesh::addNodes(2, s, tags, xyz);
    std::vector<std::size_t> conn;
    for (const auto& t : m.triangles)
      for (int v : t) conn.push_back(static_cast<std::size_t>(v) + 1);
    gmsh::model::mesh::addElementsByType(s, 2, {}, conn);
    gmsh::option::setNumber("PostProcessing.SaveMesh", 1);  // gmsh's default
    gmsh::write((dir / "twice.msh").string());
    const int v = gmsh::view::add("u");
    gmsh::view::addHomogeneousModelData(v, 0, "twice", "NodeData", tags, u, 0, 1);
    gmsh::view::write(v, (dir / "twice.msh").string(), true);
    gmsh::clear();
  });
  const std::string text = test::slurp(dir / "twice.msh");
  std::size_t node_sections = 0;
  for (std::size_t p = text.find("$Nodes"); p != std::string::npos; p = text.find("$Nodes", p + 1)) ++node_sections;
  CHECK(node_sections == 2);  // the reproducer really holds the mesh twice
  const MeshData d = read_mesh(dir / "twice.msh");
  CHECK(d.mesh.num_triangles() == m.num_triangles());
  CHECK(d.mesh.num_vertices() == m.num_vertices());
  REQUIRE(d.point_fields.count("u") == 1);
  // the same tag with other coordinates is an error, not a silent choice
  const std::size_t second = text.find("$Nodes", text.find("$EndNodes"));
  const std::string clash = text.substr(0, second) + mutate(text.substr(second), R"((\$Nodes\n(?:[^\n]*\n){27})[^ ]+ )", "$1 0.3 ");
  CHECK(error_of([&] { (void)parse_msh(clash); }).find("given twice") != std::string::npos);
}

TEST_CASE("vtu: NumberOfComponents=\"4294967296\" and corrupted zlib headers are errors (VTK looped or allocated > 1 GB)") {
  const fs::path dir = test::process_tmp("readers-vtu");
  fs::create_directories(dir);
  const TriangleMesh m = square_mesh();
  write_vtu(dir / "m.vtu", m, {{"field", 1, x_field(m).at("u"), {}}}, {});
  const std::string good = test::slurp(dir / "m.vtu");
  const MeshData ok = validate_mesh_data(parse_vtu(good));
  CHECK(ok.mesh.num_triangles() == 32);
  REQUIRE(ok.point_fields.count("field") == 1);
  const std::string comps = mutate(good, R"(NumberOfComponents="3")", R"(NumberOfComponents="4294967296")");
  CHECK(error_of([&] { (void)parse_vtu(comps); }).find("NumberOfComponents") != std::string::npos);
  // the first appended array's zlib header: [blocks][block size][last size][compressed sizes]
  const std::size_t data = good.find('_', good.find("<AppendedData")) + 1;
  for (std::size_t word : {0, 2, 3}) {  // (the block size, word 1, does not matter with one block)
    std::string bad = good;
    for (std::size_t k = 0; k < 4; ++k) bad[data + 4 * word + k] = static_cast<char>(0x7f);
    const auto t0 = std::chrono::steady_clock::now();
    CHECK_MESSAGE(!error_of([&] { (void)parse_vtu(bad); }).empty(), "header word ", word);
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 2);
  }
  std::string big_block = good;
  for (std::size_t k = 0; k < 4; ++k) big_block[data + 4 + k] = static_cast<char>(0x7f);
  const MeshData same = validate_mesh_data(parse_vtu(big_block));
  CHECK(same.mesh.triangles == ok.mesh.triangles);
  CHECK(same.point_fields == ok.point_fields);
  std::string payload = good;  // the compressed bytes themselves
  for (std::size_t k = 0; k < 8; ++k) payload[data + 16 + k] ^= 0x55;
  CHECK(error_of([&] { (void)parse_vtu(payload); }).find("zlib") != std::string::npos);
}

TEST_CASE("medit: .mesh with its .sol reads; a vertex number out of range is an error") {
  const std::string mesh =
      "MeshVersionFormatted 1\nDimension 2\nVertices\n4\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "Edges\n1\n1 2 1\nTriangles\n2\n1 2 3 0\n1 3 4 0\nEnd\n";
  const std::string sol = "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n4\n1 1\n0\n1\n2\n1\nEnd\n";
  const MeshData d = validate_mesh_data(parse_medit(mesh, sol));
  CHECK(d.mesh.num_triangles() == 2);
  REQUIRE(d.point_fields.count("sol") == 1);
  CHECK(d.point_fields.at("sol")[2] == 2);
  CHECK(error_of([&] { (void)parse_medit(mutate(mesh, "1 3 4 0", "1 3 5 0")); }).find("triangle vertex") != std::string::npos);
  CHECK(error_of([&] { (void)parse_medit(mutate(mesh, "Vertices\n4", "Vertices\n400000000000")); }).find("exceeds") !=
        std::string::npos);
}
