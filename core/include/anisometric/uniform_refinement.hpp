#pragma once
// Uniform refinement of a triangle mesh: each triangle split into 4 similar ones by its edge
// midpoints (the new vertices appended after the old ones, in build_edges order).
// Inputs: a mesh and the number of levels (0: a copy). Throws nothing beyond std::bad_alloc.
#include <span>

#include "anisometric/mesh.hpp"

namespace anisometric {

TriangleMesh refine_uniformly(const TriangleMesh& mesh, int levels);

// Local refinement at vertices: every edge from a listed vertex v is split at its midpoint and
// each triangle (v, a, b) of v's star becomes (v, m_a, m_b), (m_a, a, b), (m_a, b, m_b), so the
// star shrinks by 1/2 around v and the mesh stays conforming (no edge outside the stars is
// split). Two listed vertices must not share an edge (throws std::invalid_argument); the new
// vertices are appended after the old ones.
TriangleMesh refine_stars(const TriangleMesh& mesh, std::span<const int> centres);

}  // namespace anisometric
