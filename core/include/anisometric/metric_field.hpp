#pragma once
// From derivatives to a Riemannian metric: shape matrix -> equidistribution exponent ->
// global scaling to a requested number of triangles -> h_min/h_max clamps.
// Thesis section secOptAniso4p2 and eq. optMetric.
// Inputs: a mesh, the m-th derivatives at its vertices and the metric options. Throws
// std::invalid_argument on bad options or non-finite derivatives.
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "anisometric/derivative_field.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/norm.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

struct MetricSpec {
  Norm norm = Norm::Lp;
  double p = 2;      // 1 <= p <= infinity (std::numeric_limits<double>::infinity())
  int degree = 1;    // Lagrange degree k; derivative order m = k + 1
  double alpha = 0;  // anisotropy limit (cond(h) <= alpha^2); 0 = the generator's raw form
  // W^{1,p} P1 only: the shape for unit triangles of any orientation, 4 ||[pi]|| |[pi]|
  // (shape_w1p_p1_any_orientation), instead of the thesis' 4 [pi]^2 (eq. defMP1), which is
  // optimal only on triangles of bounded sliverness, an orientation a mesher does not choose.
  bool any_orientation = false;

  int order() const { return degree + 1; }
  // Throws std::invalid_argument when p < 1, degree not in {1,2,3}, alpha neither 0 nor in [1, 1e6].
  void validate() const;
};

// Shape matrix of one point from the m-th derivatives v_i = d^m f/dx^(m-i)dy^i.
// Applies the anisotropy limit alpha (see metric_field.cpp for how, per generator).
// Throws std::invalid_argument on non-finite input.
Sym2 shape_matrix(const MetricSpec& spec, std::span<const double> derivatives);
// The diameter-constrained shape matrix, >= floor * Id (floor > 0): L^p P1 eigenvalues
// max(|lambda_i|, floor) (eq. family2), L^p P2 h_{pi,floor} (Proposition family3), W^{1,p}
// eigenvalues max(lambda_i, floor); then the anisotropy limit alpha as in shape_matrix.
Sym2 shape_matrix(const MetricSpec& spec, std::span<const double> derivatives, double floor);

// The equidistribution exponent e: h = C (det H)^e H.
//   L^p:     e = -1 / (m p + 2)                 (p = inf: 0)
//   W^{1,p}: e = -tau / (2 p), 1/tau = (m-1)/2 + 1/p   (p = inf: 0)
//   (p = 2: L2 -1/6, -1/8, -1/10 and H1 -1/4, -1/6, -1/8 for P1, P2, P3)
double equidistribution_exponent(const MetricSpec& spec);

struct MetricOptions {
  MetricSpec spec;
  double target_triangles = 2000;  // requested complexity
  double hmin = 1e-6;              // smallest edge length allowed (eigenvalues <= 1/hmin^2)
  double hmax = 1.0;               // largest edge length allowed (eigenvalues >= 1/hmax^2)
  // > 0: the thesis' diameter constraint on the final metric, eigenvalues >= 1/max_diameter^2,
  // reached through the constrained optimum h_{pi,delta} (not by clamping after the
  // equidistribution): delta_v = 1 / (C (det h_v)^e max_diameter^2) per vertex, a fixed point
  // with the global scale C. 0 = off (then only the hmax clamp bounds the diameter).
  double max_diameter = 0;
  // true: the shape matrix of a vertex is the smallest one above those of its vertex patch
  // (the vertex and its edge neighbours, metric intersection), so that the metric sees the
  // m-th derivative at the scale of the mesh rather than at a point: the thesis' local
  // estimates hold with pi up to its modulus of continuity omega(diam T) (section
  // secOptAniso3), and where pi_z degenerates at a point (the inflection line of a layer,
  // f'' = 0 where |f'| is largest) the point value alone would leave a hole in the mesh.
  bool patch_supremum = false;
  void validate() const;
};

// The diameter constraint in edges of the uniform mesh of N triangles on |Omega|:
// factor * sqrt(4 |Omega| / (sqrt3 N)), the edge of the equilateral triangle of area |Omega|/N.
double diameter_bound(double factor, double area, double target_triangles);

struct MetricFieldResult {
  std::vector<Sym2> metric;     // per vertex
  double scale = 1;             // the global constant C
  double predicted_triangles = 0;  // (4/sqrt 3) * integral of sqrt(det h) after clamps
};

// Metric at every vertex of `mesh`, scaled so that the predicted triangle count
// (4/sqrt 3) * integral sqrt(det h) equals target_triangles (to 1e-6 relative, clamps
// included) when the clamps allow it. Never returns NaN/Inf; every metric is SPD with
// eigenvalues in [1/hmax^2, 1/hmin^2].
MetricFieldResult build_metric_field(const TriangleMesh& mesh, const DerivativeField& derivatives,
                                     const MetricOptions& options);

// Multiply a metric field by the constant that brings its predicted triangle count to
// `target`, with eigenvalues clamped to [1/hmax^2, 1/hmin^2] (the same solver as
// build_metric_field). Returns the factor applied.
double rescale_to_target(const TriangleMesh& mesh, std::vector<Sym2>& metric, double target, double hmin,
                         double hmax);

// (4/sqrt 3) * integral of sqrt(det h) over the mesh, with sqrt(det h) interpolated linearly
// between the vertices (the mean of the three vertex values times |T|).
double predicted_triangle_count(const TriangleMesh& mesh, std::span<const Sym2> metric);

}  // namespace anisometric
