#pragma once
// Parsers of users' mesh files, from bytes in memory, with no gmsh or VTK behind them: gmsh's
// and VTK's own readers crash, hang or allocate without bound on hostile files (a node
// reference -1, a tag 99999999999, NumberOfComponents="4294967296", a corrupted zlib header),
// so every count, tag, reference and coordinate is checked here first.
//   parse_msh:   gmsh .msh 4.1 and 2.2, ASCII (the same mesh given twice, as gmsh.write then
//                gmsh.view.write(append) produce, is one mesh); binary files are refused.
//   parse_vtu:   VTK XML UnstructuredGrid, DataArray format ascii / binary (base64) / appended
//                (raw or base64), uncompressed or vtkZLibDataCompressor, header UInt32/UInt64.
//   parse_medit: medit .mesh (Vertices, Triangles), with an optional .sol (SolAtVertices).
// validate_mesh_data then keeps the vertices used by triangles, orients them counter-
// clockwise and refuses non-finite or out-of-range coordinates (|x|, |y| <= 1e12), zero-area
// triangles and folded or overlapping triangles (an edge used twice in one direction).
// All throw std::runtime_error with a one-line reason (no "cannot read ..." prefix).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "anisometric/mesh.hpp"

namespace anisometric {

struct MeshData {
  TriangleMesh mesh;                                   // corner nodes of the triangles, CCW
  std::map<std::string, std::vector<double>> point_fields;  // scalar nodal fields by name
};

// Largest accepted |coordinate|: beyond it gmsh's octree (remeshing) grows without bound.
inline constexpr double kMaxMeshCoordinate = 1e12;

// A file's content before validation: triangles index `vertices`; fields hold one value per
// vertex (NaN where the file gives none).
struct RawMeshData {
  std::vector<Vec2> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::map<std::string, std::vector<double>> point_fields;
};

RawMeshData parse_msh(std::string_view text);
RawMeshData parse_vtu(std::string_view bytes);
RawMeshData parse_medit(std::string_view mesh_text, std::string_view sol_text = {});
MeshData validate_mesh_data(RawMeshData raw);

}  // namespace anisometric
