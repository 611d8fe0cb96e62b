#pragma once
// Error-driven optimisation of a remeshed pass (edge swaps, vertex moves): an interior edge
// whose two triangles form a convex quadrilateral is swapped when the other diagonal lowers
// the sum of the two triangles' costs, and a vertex moves when that lowers its star's. The
// cost of a triangle is its local interpolation error ||f - I_k f||^p_{X(T)} in the metric's
// own norm X (L^p or the W^{1,p} semi-norm) and degree k -- of the exact function, or of the
// local model of recovered derivatives when f is unknown -- plus an optional sliverness
// penalty w S(T)^2. The triangle count does not change and the total cost only decreases.
// This repairs BAMG's obtuse slivers along layers (measured in the reference experiment: with
// alpha = 100 they carry most of the H1-P1 error) without making new ones.
// Inputs: a mesh, the exact function or derivatives at its vertices, the local error options.
// Throws std::invalid_argument for a degree other than 1, 2, bad derivatives or a negative weight.
#include <cstddef>

#include "anisometric/derivative_field.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/norm.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

struct EdgeSwapOptions {
  int degree = 1;            // Lagrange degree k of the interpolant
  Norm norm = Norm::Lp;      // L^p or the W^{1,p} semi-norm
  double p = 2;
  int max_sweeps = 8;
  double min_gain = 1e-6;    // relative decrease required to swap
  int subdivisions = 2;      // local composite quadrature (sub-triangles per side)
  // The objective per triangle is error(T) + sliverness_penalty * S(T)^2 (S: quality.hpp);
  // 0 = the error alone.
  double sliverness_penalty = 0;
};

struct EdgeSwapReport {
  std::size_t swaps = 0;
  int sweeps = 0;
  double before = 0, after = 0;  // sum of local errors^p (the local rule's estimate)
};

EdgeSwapReport optimize_edges(TriangleMesh& mesh, const SmoothFunction& f, const EdgeSwapOptions& options);

// Error-driven relocation of interior vertices: each vertex tries moves towards / away from
// each neighbour (fractions `step`, then step/2, ...) and keeps the one that lowers the sum
// of local errors of its star while every triangle of the star stays positively oriented.
// Boundary vertices are fixed. Returns the number of moves.
std::size_t relocate_vertices(TriangleMesh& mesh, const SmoothFunction& f, const EdgeSwapOptions& options,
                              int rounds = 3, double step = 0.2);

// What optimize_mesh does: swaps, then (relocate_vertices) vertex moves and swaps again.
struct MeshOptimizationOptions {
  bool swap_edges = true;         // error-driven edge swaps (false: vertex moves only)
  bool relocate_vertices = true;  // error-driven moves of interior vertices
  // > 0 penalises S(T)^2 with the weight (sliverness_weight * mean local error per triangle of
  // the input mesh): the trade between the error and the sliverness S of thesis Proposition
  // propSTan (W^{1,p} needs bounded S). 0: the error alone.
  double sliverness_weight = 0;
  bool enabled() const { return swap_edges || relocate_vertices; }
};

struct MeshOptimizationReport {
  std::size_t swaps = 0, moves = 0;
};
// Throws std::invalid_argument for a degree other than 1, 2 or a negative or non-finite weight.
MeshOptimizationReport optimize_mesh(TriangleMesh& mesh, const SmoothFunction& f, const EdgeSwapOptions& local,
                                     const MeshOptimizationOptions& options = {});
// The same when the function is unknown (PDE solutions, a user's field): each triangle's error
// is that of its local model, the homogeneous polynomial of the mean of its vertices' m-th
// derivatives (m = degree + 1, `derivatives` given at the mesh's vertices; thesis pi_z =
// d^m f(z) / m!). Relocated vertices keep their derivatives (moves are small).
// Throws std::invalid_argument for a wrong order, size or non-finite derivatives.
MeshOptimizationReport optimize_mesh(TriangleMesh& mesh, const DerivativeField& derivatives, const EdgeSwapOptions& local,
                                     const MeshOptimizationOptions& options = {});

}  // namespace anisometric
