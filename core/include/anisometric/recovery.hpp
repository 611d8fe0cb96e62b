#pragma once
// Derivatives d^m f at the vertices of a mesh, whatever the source:
//  - sample_derivatives: a SmoothFunction known in closed form (AnalyticFunction, parsed
//    expression): exact to rounding;
//  - recover_derivatives_p1 / _p2 / _p3: discrete data of a P1, P2 or P3 field on an
//    unstructured triangle mesh (what a PDE solver gives), derivative order m = 2, 3 or 4.
// All return a DerivativeField, the only thing metric code sees.
//
// Recovery method (local weighted least-squares polynomial fits on vertex patches):
//  1. The patch of a vertex v is its k-ring of vertices (k = 1, 2, ...), plus, for P2/P3 data,
//     the nodes of every edge with both ends in the ring and (P3) the barycentre of every
//     triangle with its three vertices in it.
//  2. The offsets d_i = z_i - v are whitened, zeta_i = A d_i with A = C^(-1/2) and
//     C = mean(d_i d_i^T): the fit is then invariant under affine maps (a patch of long
//     thin triangles is as well conditioned as an isotropic one) and scale-free.
//  3. A polynomial of degree q = order + extra_degree (default: one degree above the
//     derivative order, so the m-th derivatives converge like h^2 instead of h) is fitted
//     to the values by weighted least squares, with weights 1/(1 + |zeta|^2/2) that favour
//     the nearest nodes (fixed-size, on the stack, one instantiation per q): by the normal
//     equations (the Gram matrix is a matrix of dim(P_2q) weighted moments of the patch;
//     Jacobi-scaled Cholesky, one step of iterative refinement) when a guaranteed bound on
//     their condition number shows them safe and shows that the QR below would pass its
//     rank test (detail/normal_equations.hpp), else by column-pivoted Householder QR.
//  4. The patch grows (next ring) until it holds at least points_ratio * dim(P_q) nodes
//     (boundary_points_ratio, larger, at boundary vertices whose patches are one-sided) and
//     the fit passes the QR's rank test |R_jj| >= rank_tolerance |R_00|. If no patch up
//     to max_rings passes, the fit degree drops to q = order; if that fails too (collinear
//     or too few nodes) the basic least-squares solution of the rank-deficient system is
//     used, which sets undetermined derivatives to 0: finite, never NaN.
//  5. The m-th derivatives of the fitted polynomial at v are pulled back by A
//     (d^m f = d^m g o A, a tensor congruence).
//  6. Optionally (smoothing_sweeps > 0) the field is averaged over vertex neighbourhoods.
// Vertices are processed in parallel (OpenMP, see parallel.hpp); each result depends on its
// patch only, so the field is bitwise the same for any number of threads.
// Polynomials of degree <= q are reproduced exactly (up to rounding) on any patch that
// passes the rank test, interior or boundary.
//
// Measured (bench_recovery, smooth f, perturbed unstructured meshes of [-1,1]^2, h = 2/n,
// n = 8..512): the rms error converges like h^2.0 for the P1 Hessian (q = 3), the P2
// Hessian (q = 3), the P2 third derivatives (q = 4) and the P1 third derivatives (q = 4),
// at interior and at boundary vertices alike (boundary errors 2-4x larger); the max error
// like h^1.6..2. With q = order (extra_degree = 0) the order drops to h^1.
// Compared with the Green-formula recovery + Jacobi smoothing of FreeFem's MetricPk (also
// in the bench): on these meshes the latter stops converging (rms ~1e-2 of max|d^m f|),
// the unsmoothed Green formula has an O(1) error (12%), and even on structured meshes its
// boundary values (copied from the interior) converge like h only.
// Inputs: a mesh, the nodal values (P1, P2 or P3 layout) or a closed-form function, the derivative
// order and the recovery options. Throws std::invalid_argument on sizes, orders or non-finite
// values, std::domain_error where a closed-form function is not finite.
#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "anisometric/derivative_field.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

struct RecoveryOptions {
  int extra_degree = 1;              // fit degree = order + extra_degree (0 or 1)
  int max_rings = 5;                 // largest patch tried
  double points_ratio = 1.25;        // interior: nodes >= ratio * number of coefficients
  double boundary_points_ratio = 2;  // boundary vertices: larger patches
  double rank_tolerance = 1e-6;      // relative pivot threshold of the whitened QR
  bool weighted = true;              // weights 1/(1 + |zeta|^2/2), else uniform
  // Optional Jacobi sweeps afterwards, each replacing d^m f(v) by its mean over v and its
  // neighbours: damps noise of rough data (e.g. a PDE solution), at the price of exactness
  // for polynomials of degree > m and of an O(h^2) smoothing bias. 0 = off (default).
  int smoothing_sweeps = 0;
  // m-th derivatives whose variation across the (whitened, unit-size) patch is below
  // noise_floor * max|nodal value| are rounding noise of the data and are set to 0, so that
  // e.g. the third derivatives of a quadratic do not get scaled up into a metric.
  double noise_floor = 1e-12;

  // Preset for rough data such as a P1/P2 PDE solution (nodal errors ~ h^(k+1)): the lower
  // fit degree amplifies noise less and two sweeps damp it (bench_recovery, "noisy": rms
  // Hessian error 0.054 vs 0.10 for the default at noise 0.1 h^2 max|H|). For exact nodal
  // values (interpolants of known functions) the default is far more accurate.
  static RecoveryOptions rough_data() {
    RecoveryOptions o;
    o.extra_degree = 0;
    o.smoothing_sweeps = 2;
    return o;
  }
};

// Diagnostics of one recovery (optional output).
struct RecoveryReport {
  std::size_t vertices = 0;
  std::size_t boundary_vertices = 0;
  std::array<std::size_t, 9> rings{};  // rings[k]: patches that used the k-ring
  std::size_t reduced_degree = 0;      // fits that fell back to degree = order
  std::size_t degenerate = 0;          // rank-deficient patches (some derivatives set to 0)
};

// d^m f at the vertices (m = order, 2 or 3) from a closed-form function. Throws
// std::domain_error naming the vertex if a value is not finite.
DerivativeField sample_derivatives(const TriangleMesh& mesh, const SmoothFunction& f, int order);

// From nodal values of a P1 field. order 2 (Hessian), 3 or 4 (by fits of degree order + 1
// on larger patches).
DerivativeField recover_derivatives_p1(const TriangleMesh& mesh, std::span<const double> vertex_values, int order = 2,
                                       const RecoveryOptions& options = {}, RecoveryReport* report = nullptr);

// From the nodes of a P2 field: vertex values and values at the midpoints of edges.edges.
DerivativeField recover_derivatives_p2(const TriangleMesh& mesh, const EdgeTable& edges,
                                       std::span<const double> vertex_values, std::span<const double> edge_values,
                                       int order, const RecoveryOptions& options = {},
                                       RecoveryReport* report = nullptr);

// From the nodes of a P3 field: vertex values, two values per edge e = (a, b) of edges.edges
// (edge_values[2e] at (2a + b)/3, edge_values[2e + 1] at (a + 2b)/3) and one per triangle at
// its barycentre. order 2..4 (4 for P3 metrics).
DerivativeField recover_derivatives_p3(const TriangleMesh& mesh, const EdgeTable& edges,
                                       std::span<const double> vertex_values, std::span<const double> edge_values,
                                       std::span<const double> triangle_values, int order,
                                       const RecoveryOptions& options = {}, RecoveryReport* report = nullptr);

// The recovery prepared for one mesh, node layout (P1, P2 or P3 data) and order: the patch
// search and every fit depend on the geometry only (the rank test is on the weighted
// Vandermonde matrix), so each vertex's fit is stored as the linear map from its patch values
// to its whitened m-th derivatives (the rows of the pseudo-inverse: (order + 1) x patch nodes)
// and apply() costs one small matrix-vector product per vertex, then the noise floor and the
// pull-back of step 5. For a mesh whose data changes but not its geometry (repeated calls on
// one mesh). Same results as recover_derivatives_* up to rounding (the same fits, the same
// rank decisions), the same for any number of threads. Memory: 8 (order + 1) + 4 bytes per
// patch node and vertex (about 0.5 kB per vertex for P1 Hessians on 2-rings).
// The constructors throw as recover_derivatives_*; apply() throws std::invalid_argument on
// sizes or non-finite values.
class RecoveryOperator {
 public:
  static RecoveryOperator p1(const TriangleMesh& mesh, int order, const RecoveryOptions& options = {});
  static RecoveryOperator p2(const TriangleMesh& mesh, const EdgeTable& edges, int order,
                             const RecoveryOptions& options = {});
  static RecoveryOperator p3(const TriangleMesh& mesh, const EdgeTable& edges, int order,
                             const RecoveryOptions& options = {});

  // The derivatives of the data (the layout of recover_derivatives_p1/_p2/_p3: empty spans
  // for the node kinds the data degree does not have).
  DerivativeField apply(std::span<const double> vertex_values, std::span<const double> edge_values = {},
                        std::span<const double> triangle_values = {}, RecoveryReport* report = nullptr) const;

  int data_degree() const;
  int order() const;
  const RecoveryOptions& options() const;
  std::size_t memory_bytes() const;

  struct Impl;

 private:
  RecoveryOperator(const TriangleMesh& mesh, const EdgeTable* edges, int data_degree, int order,
                   const RecoveryOptions& options, const char* who);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace anisometric
