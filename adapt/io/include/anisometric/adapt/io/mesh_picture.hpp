#pragma once
// A PNG picture of a triangle mesh drawn with cairo (no display or OpenGL needed, unlike
// VTK's renderer): triangles filled by a per-triangle value through a colour map, thin
// edges, a colour bar and a title. Written atomically.
// Inputs: the mesh, one value per triangle (or none) and the picture options. Throws
// std::invalid_argument for an empty mesh or a wrong number of values, std::runtime_error when the
// PNG cannot be written.
#include <filesystem>
#include <span>
#include <string>

#include "anisometric/mesh.hpp"

namespace anisometric {

struct PictureOptions {
  int width = 1400;          // pixels (height follows the aspect ratio, plus the colour bar)
  std::string title;
  std::string value_label;   // caption of the colour bar
  bool log_scale = false;    // colour by log10(value) (values <= 0 clamp to the minimum)
  bool draw_edges = true;
};

// `values` has one entry per triangle (may be empty: uniform colour).
void write_mesh_png(const std::filesystem::path& path, const TriangleMesh& mesh, std::span<const double> values,
                    const PictureOptions& options = {});

}  // namespace anisometric
