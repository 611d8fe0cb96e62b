#include "anisometric/adapt/io/mesh_io.hpp"

#include <gmsh.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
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

// Keep only the vertices used by triangles, orient, validate.
MeshData finish(TriangleMesh raw, std::map<std::string, std::vector<double>> fields, const std::string& where) {
  if (raw.triangles.empty()) throw std::runtime_error(where + ": no triangle in the file");
  std::vector<int> index(raw.vertices.size(), -1);
  MeshData out;
  std::vector<std::size_t> kept;
  for (auto& t : raw.triangles)
    for (int& v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= raw.vertices.size()) throw std::runtime_error(where + ": a triangle refers to a missing node");
      if (index[static_cast<std::size_t>(v)] < 0) {
        index[static_cast<std::size_t>(v)] = static_cast<int>(kept.size());
        kept.push_back(static_cast<std::size_t>(v));
      }
      v = index[static_cast<std::size_t>(v)];
    }
  for (std::size_t k : kept) out.mesh.vertices.push_back(raw.vertices[k]);
  out.mesh.triangles = std::move(raw.triangles);
  out.mesh.orient();
  try {
    out.mesh.validate();
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  for (auto& [name, values] : fields) {
    std::vector<double> v(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) v[i] = values[kept[i]];
    out.point_fields[name] = std::move(v);
  }
  return out;
}

MeshData read_msh(const std::filesystem::path& path, const std::string& where) {
  TriangleMesh raw;
  std::map<std::string, std::vector<double>> fields;
  gmsh_session::guarded("reading " + path.string(), [&] {
    gmsh::clear();
    gmsh::open(path.string());
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, param;
    gmsh::model::mesh::getNodes(node_tags, coords, param, -1, -1, false, false);
    std::size_t max_tag = 0;
    for (std::size_t t : node_tags) max_tag = std::max(max_tag, t);
    std::vector<int> index(max_tag + 1, -1);
    for (std::size_t i = 0; i < node_tags.size(); ++i) {
      index[node_tags[i]] = static_cast<int>(raw.vertices.size());
      raw.vertices.push_back({coords[3 * i], coords[3 * i + 1]});
    }
    for (int type : {2, 9}) {  // 3-node and 6-node triangles (corners first)
      std::vector<std::size_t> elem_tags, elem_nodes;
      gmsh::model::mesh::getElementsByType(type, elem_tags, elem_nodes, -1);
      const std::size_t per = type == 2 ? 3 : 6;
      for (std::size_t e = 0; e + per <= elem_nodes.size(); e += per) {
        std::array<int, 3> t{};
        for (std::size_t k = 0; k < 3; ++k) {
          const std::size_t tag = elem_nodes[e + k];
          t[k] = tag <= max_tag ? index[tag] : -1;
        }
        raw.triangles.push_back(t);
      }
    }
    std::vector<int> views;
    gmsh::view::getTags(views);
    for (int v : views) {
      std::string name;
      gmsh::option::getString(fmt::format("View[{}].Name", gmsh::view::getIndex(v)), name);
      std::string type;
      std::vector<std::size_t> tags;
      std::vector<double> data;
      double time = 0;
      int comps = 0;
      gmsh::view::getHomogeneousModelData(v, 0, type, tags, data, time, comps);
      if (type != "NodeData" || comps != 1) continue;
      std::vector<double> values(raw.vertices.size(), std::nan(""));
      for (std::size_t i = 0; i < tags.size(); ++i)
        if (tags[i] <= max_tag && index[tags[i]] >= 0) values[static_cast<std::size_t>(index[tags[i]])] = data[i];
      fields[name] = std::move(values);
    }
    gmsh::clear();
  });
  return finish(std::move(raw), std::move(fields), where);
}

MeshData read_vtu(const std::filesystem::path& path, const std::string& where) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(where + ": not a VTK XML unstructured grid file");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!grid || !grid->GetPoints()) throw std::runtime_error(where + ": no points in the file");
  TriangleMesh raw;
  const vtkIdType np = grid->GetNumberOfPoints();
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    raw.vertices.push_back({p[0], p[1]});
  }
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    const int type = grid->GetCellType(c);
    if (type != VTK_TRIANGLE && type != VTK_QUADRATIC_TRIANGLE) continue;
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, n, ids);
    raw.triangles.push_back({static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2])});
  }
  std::map<std::string, std::vector<double>> fields;
  vtkPointData* pd = grid->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = pd->GetArray(a);
    if (!arr || arr->GetNumberOfComponents() != 1 || !arr->GetName()) continue;
    std::vector<double> v(static_cast<std::size_t>(np));
    for (vtkIdType i = 0; i < np; ++i) v[static_cast<std::size_t>(i)] = arr->GetComponent(i, 0);
    fields[arr->GetName()] = std::move(v);
  }
  return finish(std::move(raw), std::move(fields), where);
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
  try {
    // gmsh reads medit .mesh files too (vertices and triangles; no nodal fields)
    if (ext == ".msh" || ext == ".mesh") return read_msh(path, where);
    if (ext == ".vtu") return read_vtu(path, where);
  } catch (const GmshError& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  throw std::runtime_error(where + ": unknown format (expected .msh, .vtu or .mesh)");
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
