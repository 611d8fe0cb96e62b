#pragma once
// A scalar elliptic problem on a triangle mesh:
//   Poisson:                -eps Laplace(u)            = f
//   convection-diffusion:   -eps Laplace(u) + b.grad u = f     (constant eps > 0, b)
// with Dirichlet data u = g_D on the boundary edges not marked Neumann, and the Neumann
// condition grad u . n = grad(g_N) . n (n the outward normal) on the marked ones.
// Inputs: the coefficients of the PDE. Throws nothing (the assembly checks them).
#include <functional>
#include <memory>
#include <string>

#include "anisometric/smooth_function.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::fem {

enum class PdeKind { Poisson, ConvectionDiffusion };

// SUPG (streamline upwind Petrov-Galerkin, Brooks-Hughes) adds
// sum_T tau_T (L u_h - f, b.grad v)_T with L u = -eps Laplace(u) + b.grad u; the element
// Laplacian of u_h is kept, so the scheme is consistent (see convection_diffusion.hpp).
enum class Stabilisation { None, SUPG };

struct PdeCoefficients {
  PdeKind kind = PdeKind::Poisson;
  double eps = 1.0;  // diffusion coefficient
  Vec2 b{};          // convection velocity (ConvectionDiffusion only)
  Stabilisation stabilisation = Stabilisation::SUPG;
};

// Predicate on the midpoint of a boundary edge.
using EdgePredicate = std::function<bool(Vec2 midpoint)>;

struct BoundaryConditions {
  std::shared_ptr<const SmoothFunction> dirichlet;  // g_D, required unless every boundary edge is Neumann
  EdgePredicate is_neumann;                         // empty: the whole boundary is Dirichlet
  std::shared_ptr<const SmoothFunction> neumann;    // g_N: the flux is grad(g_N) . n
};

struct PdeProblem {
  PdeCoefficients pde;
  std::shared_ptr<const SmoothFunction> source;  // f (value only); null means f = 0
  BoundaryConditions bc;
};

struct SolveOptions {
  // Degree of exactness of the quadrature for the source term and the Neumann flux;
  // -1: 2k + 4 (6 for P1, 8 for P2). The element matrices use exact rules of degree 2k.
  int source_quadrature_degree = -1;
};

}  // namespace anisometric::fem
