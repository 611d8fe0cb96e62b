#pragma once
// VTK XML output written with VTK: one .vtu per pass (point and cell data), and the .pvd
// collection that lets ParaView open the passes as a series. All writes are atomic.
// Inputs: the mesh and point/cell arrays (sizes matching it), the pass series. Throws
// std::invalid_argument for an array of the wrong size, std::runtime_error when a file cannot be
// written.
#include <filesystem>
#include <string>
#include <vector>

#include "anisometric/mesh.hpp"

namespace anisometric {

struct DataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;            // components per point (or cell), interleaved
  std::vector<std::string> component_names;  // optional
};

void write_vtu(const std::filesystem::path& path, const TriangleMesh& mesh, const std::vector<DataArray>& point_data,
               const std::vector<DataArray>& cell_data);

struct PvdEntry {
  double time = 0;
  std::string file;  // relative to the .pvd
};
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

}  // namespace anisometric
