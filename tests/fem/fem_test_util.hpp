#pragma once
// Test helpers: polynomial SmoothFunctions and a local error routine (an independent check
// of the solver output with a high-order quadrature).
// Inputs: a mesh, a finite element function, the exact solution. Throws what fem/lagrange.hpp
// throws (std::invalid_argument for a bad degree).
#include <cmath>
#include <functional>

#include "anisometric/fem/lagrange.hpp"
#include "anisometric/quadrature.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/jet.hpp"

namespace fem_test {

using namespace anisometric;

struct Errors {
  double l2 = 0, h1 = 0;  // ||u - u_h||_L2, |u - u_h|_H1
};

inline Errors errors(const TriangleMesh& mesh, const EdgeTable& edges, const FeFunction& uh, const SmoothFunction& u,
                     int quadrature_degree = 12) {
  const fem::DofMap dofs = fem::build_dof_map(mesh, edges, uh.degree);
  const std::vector<double> x = fem::to_coefficients(dofs, uh);
  const TriangleRule& rule = triangle_rule(quadrature_degree);
  Errors e;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const fem::TriangleGeometry g = fem::triangle_geometry(mesh, t);
    for (std::size_t q = 0; q < rule.weights.size(); ++q) {
      const auto& l = rule.barycentric[q];
      const fem::ShapeValues s = fem::shape_functions(uh.degree, g, l);
      double v = 0, gx = 0, gy = 0;
      for (int i = 0; i < dofs.local_size; ++i) {
        const double c = x[dofs.cell_dofs[t][i]];
        v += c * s.value[i];
        gx += c * s.grad[i].x;
        gy += c * s.grad[i].y;
      }
      const double px = l[0] * g.vertices[0].x + l[1] * g.vertices[1].x + l[2] * g.vertices[2].x;
      const double py = l[0] * g.vertices[0].y + l[1] * g.vertices[1].y + l[2] * g.vertices[2].y;
      const Taylor3 d = u.taylor(px, py, 1);
      const double w = rule.weights[q] * g.area;
      e.l2 += w * (v - d.f) * (v - d.f);
      e.h1 += w * ((gx - d.d1[0]) * (gx - d.d1[0]) + (gy - d.d1[1]) * (gy - d.d1[1]));
    }
  }
  e.l2 = std::sqrt(e.l2);
  e.h1 = std::sqrt(e.h1);
  return e;
}

inline double max_nodal_error(const fem::DofMap& dofs, const FeFunction& uh, const SmoothFunction& u) {
  const std::vector<double> x = fem::to_coefficients(dofs, uh);
  double m = 0;
  for (int d = 0; d < dofs.num_dofs; ++d)
    m = std::max(m, std::fabs(x[d] - u.value(dofs.node_positions[d].x, dofs.node_positions[d].y)));
  return m;
}

}  // namespace fem_test
