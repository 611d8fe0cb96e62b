#pragma once
// The planar domain to mesh: polygons (rectangles, an L-shape, any simple polygon with
// holes), a gmsh .geo file, or the boundary of an input mesh.
// Inputs: a rectangle, polygons, a text description or a .geo file. Throws std::invalid_argument
// for malformed descriptions or degenerate polygons.
#include <string>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

struct BoundingBox {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

// A closed polygonal loop (the last point is not repeated).
using Loop = std::vector<Vec2>;

class Domain {
 public:
  enum class Kind { Polygons, GeoFile };

  // [x0,x1]x[y0,y1]; throws std::invalid_argument unless x0 < x1 and y0 < y1 (finite).
  static Domain rectangle(double x0, double x1, double y0, double y1);
  // [-1,1]^2 minus the quadrant (0,1]x(0,1].
  static Domain l_shape();
  // Simple polygons: outer loops and holes in any order and orientation; loops are
  // re-oriented (outer counter-clockwise, holes clockwise) and checked: at least 3
  // points, non-zero area, no self-intersection. Throws std::invalid_argument.
  static Domain polygons(std::vector<Loop> loops);
  // A gmsh .geo (or .brep/.step) file; throws if it does not exist. The bounding box is
  // read through gmsh (throws std::runtime_error with gmsh's message if it cannot be read).
  static Domain geo_file(const std::string& path);
  // The boundary of a triangle mesh (all components and holes), straight runs merged.
  static Domain mesh_boundary(const TriangleMesh& mesh);
  // Text forms: "rect:x0,x1,y0,y1", "square" (= [-1,1]^2), "lshape",
  // "polygon:x,y;x,y;x,y[|hole x,y;...]", or a path ending in .geo/.brep/.step.
  static Domain parse(const std::string& text);

  Kind kind() const { return kind_; }
  // Outer loops counter-clockwise; hole_of[i] = index of the outer loop containing hole i
  // (-1 for outer loops themselves).
  const std::vector<Loop>& loops() const { return loops_; }
  const std::vector<int>& parent() const { return parent_; }
  const std::string& geo_path() const { return geo_path_; }
  const BoundingBox& bounds() const { return bounds_; }
  double area() const { return area_; }  // polygons only (0 for files)
  // p in the closed domain: inside an outer loop and not strictly inside one of its holes,
  // boundary points (within 1e-12 of the bounding box's size) included. Files: the bounding box.
  bool contains(Vec2 p) const;
  // The point of the closed domain nearest to p: p itself when contains(p), otherwise the
  // nearest point of the boundary loops (files: p clamped to the bounding box).
  Vec2 closest_point(Vec2 p) const;
  std::string describe() const;

 private:
  Kind kind_ = Kind::Polygons;
  std::vector<Loop> loops_;
  std::vector<int> parent_;
  std::string geo_path_;
  BoundingBox bounds_;
  double area_ = 0;
  std::string description_;
};

double signed_area(const Loop& loop);
bool point_in_loop(const Loop& loop, Vec2 p);

}  // namespace anisometric
