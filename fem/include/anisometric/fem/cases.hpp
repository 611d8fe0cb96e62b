#pragma once
// PDE test cases with exact solutions. Each case gives its domain, the
// exact solution u (a SmoothFunction with derivatives up to order 3), the source
// f = L u written in closed form, the boundary conditions and the PDE coefficients.
//
//   interior_layer  -Laplace u = f on [-1,1]^2, u = tanh((2x - sin 5y)/delta), delta = 0.1;
//                   Dirichlet u on the whole boundary.
//   boundary_layer  -eps Laplace u + (1,1).grad u = f on [0,1]^2, eps = 1e-2,
//                   u = X(x) X(y), X(s) = s - (e^{(s-1)/eps} - e^{-1/eps}) / (1 - e^{-1/eps}),
//                   which solves -eps X'' + X' = 1, X(0) = X(1) = 0, hence f = X(x) + X(y);
//                   exponential layers of width eps along x = 1 and y = 1; u = 0 on the
//                   boundary. SUPG stabilisation.
//   l_shape         -Laplace u = 0 on (-1,1)^2 minus [0,1)x(-1,0], u = r^(2/3) sin(2 theta/3)
//                   (theta in [0, 3 pi/2]), the corner singularity of the reentrant corner;
//                   Dirichlet u on the whole boundary (u = 0 on the two edges at the corner).
// Inputs: a case name. Throws std::invalid_argument for an unknown name.
#include <memory>
#include <string>
#include <vector>

#include "anisometric/fem/problem.hpp"
#include "anisometric/mesh.hpp"

namespace anisometric::fem {

struct PdeCase {
  std::string name;
  std::string description;
  std::vector<Vec2> domain;                      // boundary polygon, counter-clockwise
  std::shared_ptr<const SmoothFunction> exact;   // u
  PdeProblem problem;                            // coefficients, f, boundary conditions

  // A structured mesh of the domain with about `triangles` triangles.
  TriangleMesh uniform_mesh(int triangles) const;
};

PdeCase interior_layer_case(double delta = 0.1);
PdeCase boundary_layer_case(double eps = 1e-2);
PdeCase l_shape_case();

// All cases with their default parameters, and lookup by name (throws std::invalid_argument
// listing the known names).
std::vector<PdeCase> pde_cases();
PdeCase pde_case(const std::string& name);

// f = -eps Laplace(u) + b.grad u (b ignored for Poisson) from u's second derivatives, and
// the problem with that source, Dirichlet data u and, on edges where `neumann` holds (if
// given), the Neumann flux grad u . n: a manufactured problem whose solution is u.
std::shared_ptr<const SmoothFunction> manufactured_source(std::shared_ptr<const SmoothFunction> u, const PdeCoefficients& pde);
PdeProblem manufactured_problem(std::shared_ptr<const SmoothFunction> u, const PdeCoefficients& pde,
                                EdgePredicate neumann = {});

// The exact solutions on their own (closed-form derivatives up to order 3).
std::shared_ptr<const SmoothFunction> interior_layer_solution(double delta);
std::shared_ptr<const SmoothFunction> boundary_layer_solution(double eps);
// Singular at the origin: there the value 0 and zero derivatives are returned.
std::shared_ptr<const SmoothFunction> l_shape_solution();

}  // namespace anisometric::fem
