#pragma once
// Errors of P1/P2/P3 Lagrange finite element functions against a known function, in L^p and
// the W^{1,p} semi-norm: the interpolation errors of the thesis' tables, and the true errors
// ||u - u_h|| of a discrete solution.
// Inputs: a mesh and its edge table, Lagrange functions of degree 1..3, the exact function, the
// norm, p and the quadrature. Throws std::invalid_argument on bad input, std::overflow_error
// beyond the double range (details below).
#include <limits>
#include <span>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/norm.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

struct QuadratureOptions {
  // Composite rule: each triangle is split into subdivisions^2 similar sub-triangles and a
  // degree-`degree`-exact Dunavant rule is applied on each (see interpolation_error.cpp).
  int subdivisions = 4;
  // Exactness degree of the rule on each sub-triangle (1..8; 6 = Dunavant 12 points, 8 =
  // Dunavant 16 points; see quadrature.hpp).
  int degree = 6;
  // > 0: adaptive instead (finite p only; p = inf always uses the fixed rule): per triangle,
  // s = 1, 2, 4, ... up to max_subdivisions, stopping when two successive levels agree:
  // |e_T(s) - e_T(s/2)| <= tol (e_T(s) + e_typ), e_typ = total / n_T^(1/p) (estimated at
  // s = 2). Costs 60 evaluations of u per triangle where u is resolved, against 192 at s = 4.
  double adaptive_tolerance = 0;
  int max_subdivisions = 32;
  // p = infinity: the max over the sub-triangle quadrature points and vertices.
};

// A P1 (degree 1: values at vertices), P2 (degree 2: values at vertices then at edge
// midpoints in build_edges(mesh) order) or P3 Lagrange function (degree 3: vertices, two
// values per edge, one per triangle at its centroid; the layout of lagrange_basis.hpp).
struct FeFunction {
  int degree = 1;
  std::vector<double> vertex_values;
  std::vector<double> edge_values;  // degree 2: one per edge; degree 3: two per edge
  std::vector<double> cell_values;  // degree 3 only: one per triangle
};

// The Lagrange interpolant of f of degree 1, 2 or 3.
FeFunction interpolate(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f, int degree);

struct ErrorResult {
  double total = 0;                       // (sum_T e_T^p)^(1/p), or max for p = inf
  std::vector<double> per_triangle;       // e_T = ||.||_{L^p(T)} (or the max on T)
};

// Number of evaluations of u at quadrature points made by the last fe_errors / fe_error /
// interpolation_error(s) call in this thread (for cost measurements and tests).
std::size_t last_error_evaluation_count();

// Bad input (sizes not matching the mesh / edge table, non-finite nodal values, u not finite
// at a quadrature point, p < 1 or NaN, bad quadrature options) throws std::invalid_argument;
// a norm beyond the double range throws std::overflow_error (|e|^p itself never overflows:
// p != 1, 2 is computed scaled by the max).
ErrorResult fe_error(const TriangleMesh& mesh, const EdgeTable& edges, const FeFunction& uh,
                     const SmoothFunction& u, Norm norm, double p,
                     const QuadratureOptions& quadrature = {});

// Several errors against the same u in one pass (u is evaluated once per quadrature point).
struct ErrorRequest {
  const FeFunction* uh = nullptr;
  Norm norm = Norm::Lp;
};
std::vector<ErrorResult> fe_errors(const TriangleMesh& mesh, const EdgeTable& edges,
                                   std::span<const ErrorRequest> requests, const SmoothFunction& u, double p,
                                   const QuadratureOptions& quadrature = {});

// ||f - I_k f|| for the Lagrange interpolant of degree k.
ErrorResult interpolation_error(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f,
                                int degree, Norm norm, double p,
                                const QuadratureOptions& quadrature = {});

// The four errors of the thesis' table (p = 2); the P3 pair is filled by degree-3 runs only.
struct InterpolationErrors {
  double L2_P1 = 0, H1_P1 = 0, L2_P2 = 0, H1_P2 = 0;
  double L2_P3 = 0, H1_P3 = 0;
  bool has_p3 = false;
};
InterpolationErrors interpolation_errors(const TriangleMesh& mesh, const SmoothFunction& f,
                                         const QuadratureOptions& quadrature = {});

}  // namespace anisometric
