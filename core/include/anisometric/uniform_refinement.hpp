#pragma once
// Uniform refinement of a triangle mesh: each triangle split into 4 similar ones by its edge
// midpoints (the new vertices appended after the old ones, in build_edges order).
// Inputs: a mesh and the number of levels (0: a copy). Throws nothing beyond std::bad_alloc.
#include "anisometric/mesh.hpp"

namespace anisometric {

TriangleMesh refine_uniformly(const TriangleMesh& mesh, int levels);

}  // namespace anisometric
