#pragma once
// Reading a user's mesh and nodal fields (gmsh .msh and medit .mesh through the gmsh API, VTK
// .vtu through VTK) and writing meshes in these formats.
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
// missing file, an unknown extension (.msh, .vtu, .mesh are known), a file without triangles, or unreadable content.
MeshData read_mesh(const std::filesystem::path& path);

// gmsh .msh (format 4.1, or 2.2 if `msh2`), with optional scalar nodal fields as $NodeData.
void write_msh(const std::filesystem::path& path, const TriangleMesh& mesh,
               const std::map<std::string, std::vector<double>>& point_fields = {}, bool msh2 = false);

// The format of the extension: .msh (4.1, fields as $NodeData), .vtu (fields as point data) or
// medit .mesh (no fields). Throws std::invalid_argument for another extension, fields of the
// wrong size or fields for .mesh; GmshError / std::runtime_error when writing fails.
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                const std::map<std::string, std::vector<double>>& point_fields = {});

}  // namespace anisometric
