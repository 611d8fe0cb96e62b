#include "anisometric/fem/assembly.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "anisometric/fem/convection_diffusion.hpp"
#include "anisometric/quadrature.hpp"

namespace anisometric::fem {
namespace {

bool convective(const PdeCoefficients& pde) { return pde.kind == PdeKind::ConvectionDiffusion && (pde.b.x != 0 || pde.b.y != 0); }

double tau_of(int degree, const TriangleGeometry& g, const PdeCoefficients& pde) {
  if (!convective(pde) || pde.stabilisation != Stabilisation::SUPG) return 0;
  return supg_tau(g, pde.b, pde.eps, degree);
}

}  // namespace

ElementMatrix element_matrix(int degree, const TriangleGeometry& g, const PdeCoefficients& pde) {
  ElementMatrix k{};
  const int n = lagrange_local_size(degree);
  const bool conv = convective(pde);
  const double tau = tau_of(degree, g, pde);
  const Vec2 b = pde.b;
  const TriangleRule& rule = triangle_rule(2 * degree);
  for (std::size_t q = 0; q < rule.weights.size(); ++q) {
    const ShapeValues s = shape_functions(degree, g, rule.barycentric[q]);
    const double w = rule.weights[q] * g.area;
    std::array<double, kMaxLocalNodes> bgrad{}, residual{};
    for (int i = 0; i < n; ++i) {
      bgrad[i] = b.x * s.grad[i].x + b.y * s.grad[i].y;
      residual[i] = -pde.eps * s.laplacian[i] + bgrad[i];  // L phi_i on the element
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double v = pde.eps * (s.grad[i].x * s.grad[j].x + s.grad[i].y * s.grad[j].y);
        if (conv) v += bgrad[j] * s.value[i] + tau * residual[j] * bgrad[i];
        k[i][j] += w * v;
      }
  }
  return k;
}

ElementVector element_load(int degree, const TriangleGeometry& g, const PdeCoefficients& pde, const SmoothFunction* source,
                           int quadrature_degree) {
  ElementVector f{};
  if (!source) return f;
  const int n = lagrange_local_size(degree);
  const double tau = tau_of(degree, g, pde);
  const Vec2 b = pde.b;
  const TriangleRule& rule = triangle_rule(quadrature_degree);
  for (std::size_t q = 0; q < rule.weights.size(); ++q) {
    const auto& l = rule.barycentric[q];
    const double x = l[0] * g.vertices[0].x + l[1] * g.vertices[1].x + l[2] * g.vertices[2].x;
    const double y = l[0] * g.vertices[0].y + l[1] * g.vertices[1].y + l[2] * g.vertices[2].y;
    const double fv = source->value(x, y);
    if (!std::isfinite(fv))
      throw std::invalid_argument("fem: source term is not finite at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
    const ShapeValues s = shape_functions(degree, g, l);
    const double w = rule.weights[q] * g.area * fv;
    for (int i = 0; i < n; ++i) f[i] += w * (s.value[i] + tau * (b.x * s.grad[i].x + b.y * s.grad[i].y));
  }
  return f;
}

LinearSystem assemble(const TriangleMesh& mesh, const DofMap& dofs, const PdeProblem& problem,
                      const DirichletConstraints& constraints, const std::vector<double>& boundary_load,
                      int source_quadrature_degree) {
  const PdeCoefficients& pde = problem.pde;
  if (!(pde.eps > 0) || !std::isfinite(pde.eps)) throw std::invalid_argument("fem: the diffusion coefficient eps must be positive and finite");
  if (!std::isfinite(pde.b.x) || !std::isfinite(pde.b.y)) throw std::invalid_argument("fem: the convection velocity is not finite");
  if (static_cast<int>(constraints.fixed.size()) != dofs.num_dofs || static_cast<int>(boundary_load.size()) != dofs.num_dofs)
    throw std::invalid_argument("fem: constraint or boundary-load vector has the wrong size");
  LinearSystem sys;
  sys.symmetric_positive = !convective(pde);
  sys.free_index.assign(dofs.num_dofs, -1);
  int nfree = 0;
  for (int d = 0; d < dofs.num_dofs; ++d)
    if (!constraints.fixed[d]) sys.free_index[d] = nfree++;
  if (nfree == 0) throw std::invalid_argument("fem: every degree of freedom is fixed by the Dirichlet data");
  sys.rhs = Eigen::VectorXd::Zero(nfree);
  for (int d = 0; d < dofs.num_dofs; ++d)
    if (sys.free_index[d] >= 0) sys.rhs[sys.free_index[d]] += boundary_load[d];

  const int n = dofs.local_size;
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(mesh.triangles.size() * n * n);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const TriangleGeometry g = triangle_geometry(mesh, t);
    const ElementMatrix k = element_matrix(dofs.degree, g, pde);
    const ElementVector f = element_load(dofs.degree, g, pde, problem.source.get(), source_quadrature_degree);
    const auto& cell = dofs.cell_dofs[t];
    for (int i = 0; i < n; ++i) {
      const int row = sys.free_index[cell[i]];
      if (row < 0) continue;
      double r = f[i];
      for (int j = 0; j < n; ++j) {
        const int col = sys.free_index[cell[j]];
        if (col >= 0)
          triplets.emplace_back(row, col, k[i][j]);
        else
          r -= k[i][j] * constraints.values[cell[j]];  // lifting of the Dirichlet data
      }
      sys.rhs[row] += r;
    }
  }
  sys.matrix.resize(nfree, nfree);
  sys.matrix.setFromTriplets(triplets.begin(), triplets.end());
  sys.matrix.makeCompressed();
  return sys;
}

}  // namespace anisometric::fem
