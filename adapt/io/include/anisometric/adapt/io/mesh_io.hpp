#pragma once
// Reading a user's mesh and nodal fields (.msh, .vtu, medit .mesh + .sol: our own parsers,
// mesh_readers.hpp, never gmsh's or VTK's) and writing meshes in gmsh format.
// Inputs: a file name (.msh, .vtu, .mesh) and, to write, the mesh and its nodal fields. Throws
// std::invalid_argument for an unknown extension, std::runtime_error for an unreadable, malformed
// or unwritable file.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "anisometric/adapt/io/mesh_readers.hpp"
#include "anisometric/mesh.hpp"

namespace anisometric {

// Throws std::runtime_error with a one-line reason ("cannot read mesh 'f.msh': ...") for a
// missing file, an unknown extension, a file without triangles, or unreadable content, and
// for every check of validate_mesh_data. A medit "f.mesh" takes its field "sol" from "f.sol".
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
