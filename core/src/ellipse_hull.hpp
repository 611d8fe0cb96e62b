#pragma once
// The sampled relaxation of the largest-ellipse problem of shape_p3.cpp (internal to the core),
// solved globally. With z = (cos theta, sin theta) and H = [[m + d, b], [b, m - d]],
//
//   z^T H z = m + d cos 2theta + b sin 2theta,   det H = m^2 - d^2 - b^2,
//
// so the constraints z_i^T H z_i >= W_i on the directions theta_i = pi i / kDirections are
// linear in (m, d, b) while det H is concave: its minimum over the feasible polyhedron is at a
// vertex (a concave function on a polyhedron is no lower inside than at some vertex). The
// vertices are the planes of the faces of the upper convex hull of the lifted points
// (cos 2theta_i, sin 2theta_i, W_i); these lie on a cylinder, so the faces triangulate the
// polygon of the directions (kDirections - 2 triangles, every boundary edge a hull edge), built
// by inserting the lifted points in a fixed random order (O(kDirections) expected work). The floor H >= r Id is applied to each vertex by adding the
// multiple of Id that lifts its least eigenvalue to r (the matrix stays above the samples).
// Returned: the vertices of least det, by increasing det, one for each set of contacts (a vertex
// whose samples all neighbour those of a lower one is skipped: they stand for the same optimum of
// the exact problem). Not only the local minima over the vertices: two basins of the exact
// problem may share one basin of the relaxation, the higher one showing only as a vertex next to
// the lower one's (a contact moved to another bump).
// Inputs: kDirections values W_i > 0 (ellipse_contacts.hpp's directions), r >= 0. Throws nothing.
#include "anisometric/sym2.hpp"
#include "ellipse_contacts.hpp"

namespace anisometric::detail {

struct HullVertex {
  Sym2 h;
  double det = 0;
  int at[3] = {0, 0, 0};  // the directions of the three samples on the vertex's plane, increasing
};

// Writes the (at most) max_out vertices of least det (one per set of contacts) to out and
// returns their number.
int sampled_vertices(const double* w, double r, HullVertex* out, int max_out);

}  // namespace anisometric::detail
