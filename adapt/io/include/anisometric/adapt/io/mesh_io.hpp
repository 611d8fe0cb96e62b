#pragma once
// Reading a user's mesh and nodal fields (gmsh .msh through the gmsh API, VTK .vtu through
// VTK) and writing meshes in gmsh format.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "anisometric/mesh.hpp"

namespace anisometric {

struct MeshData {
  TriangleMesh mesh;                                   // corner nodes of the triangles, CCW
  std::map<std::string, std::vector<double>> point_fields;  // scalar nodal fields by name
};

// Throws std::runtime_error with a one-line reason ("cannot read mesh 'f.msh': ...") for a
// missing file, an unknown extension, a file without triangles, or unreadable content.
MeshData read_mesh(const std::filesystem::path& path);

// gmsh .msh (format 4.1, or 2.2 if `msh2`), with optional scalar nodal fields as $NodeData.
void write_msh(const std::filesystem::path& path, const TriangleMesh& mesh,
               const std::map<std::string, std::vector<double>>& point_fields = {}, bool msh2 = false);

}  // namespace anisometric
