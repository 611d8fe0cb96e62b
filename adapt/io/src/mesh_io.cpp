#include "anisometric/adapt/io/mesh_io.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/io/atomic_file.hpp"
#include "anisometric/adapt/io/vtk_output.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"

namespace anisometric {

namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// The whole file in memory (bounded: the parsers check every count against its size).
std::string slurp(const std::filesystem::path& path, const std::string& where) {
  constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{4} << 30;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(where + ": " + ec.message());
  if (size > kMaxFileBytes) throw std::runtime_error(where + ": larger than 4 GiB");
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) throw std::runtime_error(where + ": cannot read the file");
  return bytes;
}

// gmsh chooses the format from the file name's extension (.msh: 2.2 if `msh2`, else 4.1;
// .mesh: medit).
void write_through_gmsh(const std::filesystem::path& path, const TriangleMesh& mesh,
                        const std::map<std::string, std::vector<double>>& point_fields, bool msh2) {
  write_atomically(path, [&](const std::filesystem::path& temp) {
    gmsh_session::guarded("writing " + path.string(), [&] {
      gmsh::clear();
      gmsh::model::add("anisometric_output");
      const int s = gmsh::model::addDiscreteEntity(2);
      const std::size_t nv = mesh.num_vertices();
      std::vector<std::size_t> tags(nv);
      std::vector<double> xyz(3 * nv);
      for (std::size_t i = 0; i < nv; ++i) {
        tags[i] = i + 1;
        xyz[3 * i] = mesh.vertices[i].x, xyz[3 * i + 1] = mesh.vertices[i].y, xyz[3 * i + 2] = 0;
      }
      gmsh::model::mesh::addNodes(2, s, tags, xyz);
      std::vector<std::size_t> conn;
      conn.reserve(3 * mesh.num_triangles());
      for (const auto& t : mesh.triangles)
        for (int v : t) conn.push_back(static_cast<std::size_t>(v) + 1);
      gmsh::model::mesh::addElementsByType(s, 2, {}, conn);
      gmsh::option::setNumber("Mesh.MshFileVersion", msh2 ? 2.2 : 4.1);
      gmsh::option::setNumber("Mesh.Binary", 0);
      gmsh::option::setNumber("Mesh.SaveAll", 1);
      gmsh::write(temp.string());
      gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
      for (const auto& [name, values] : point_fields) {
        if (values.size() != nv) throw std::string("field '" + name + "' has the wrong size");
        const int v = gmsh::view::add(name);
        gmsh::view::addHomogeneousModelData(v, 0, "anisometric_output", "NodeData", tags, values, 0, 1);
        gmsh::view::write(v, temp.string(), true);
      }
      gmsh::clear();
    });
  });
}

}  // namespace

MeshData read_mesh(const std::filesystem::path& path) {
  const std::string where = fmt::format("cannot read mesh '{}'", path.string());
  if (!std::filesystem::exists(path)) throw std::runtime_error(where + ": no such file");
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(where + ": not a regular file");
  const std::string ext = lower_extension(path);
  if (ext != ".msh" && ext != ".vtu" && ext != ".mesh")
    throw std::runtime_error(where + ": unknown format (expected .msh, .vtu or medit .mesh)");
  const std::string bytes = slurp(path, where);
  try {
    if (ext == ".msh") return validate_mesh_data(parse_msh(bytes));
    if (ext == ".vtu") return validate_mesh_data(parse_vtu(bytes));
    std::filesystem::path sol = path;
    sol.replace_extension(".sol");
    const std::string sol_bytes = std::filesystem::is_regular_file(sol) ? slurp(sol, where) : std::string();
    return validate_mesh_data(parse_medit(bytes, sol_bytes));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
}

void write_msh(const std::filesystem::path& path, const TriangleMesh& mesh,
               const std::map<std::string, std::vector<double>>& point_fields, bool msh2) {
  write_through_gmsh(path, mesh, point_fields, msh2);
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                const std::map<std::string, std::vector<double>>& point_fields) {
  const std::string ext = lower_extension(path);
  if (ext == ".msh") return write_msh(path, mesh, point_fields);
  if (ext == ".mesh") {
    if (!point_fields.empty())
      throw std::invalid_argument(fmt::format("cannot write '{}': medit .mesh files hold no nodal fields", path.string()));
    return write_through_gmsh(path, mesh, {}, false);
  }
  if (ext == ".vtu") {
    std::vector<DataArray> arrays;
    for (const auto& [name, values] : point_fields) {
      if (values.size() != mesh.num_vertices())
        throw std::invalid_argument(fmt::format("cannot write '{}': field '{}' has {} values for {} vertices", path.string(),
                                                name, values.size(), mesh.num_vertices()));
      arrays.push_back({name, 1, values, {}});
    }
    return write_vtu(path, mesh, arrays, {});
  }
  throw std::invalid_argument(
      fmt::format("cannot write '{}': unknown format (expected .msh, .vtu or .mesh)", path.string()));
}

}  // namespace anisometric
