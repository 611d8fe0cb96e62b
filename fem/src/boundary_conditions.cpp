#include "anisometric/fem/boundary_conditions.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "anisometric/quadrature.hpp"

namespace anisometric::fem {

std::vector<BoundaryEdge> boundary_edges(const TriangleMesh& mesh, const EdgeTable& edges, const BoundaryConditions& bc) {
  if (edges.triangle_edges.size() != mesh.triangles.size() || edges.on_boundary.size() != edges.edges.size())
    throw std::invalid_argument("fem: edge table does not belong to the mesh");
  std::vector<BoundaryEdge> out;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int e = edges.triangle_edges[t][k];
      if (!edges.on_boundary[e]) continue;
      const auto& tri = mesh.triangles[t];
      const Vec2 a = mesh.vertices[tri[(k + 1) % 3]], b = mesh.vertices[tri[(k + 2) % 3]], c = mesh.vertices[tri[k]];
      BoundaryEdge be;
      be.edge = e;
      be.triangle = static_cast<int>(t);
      be.local = k;
      be.length = std::hypot(b.x - a.x, b.y - a.y);
      if (!(be.length > 0)) throw std::invalid_argument("fem: boundary edge " + std::to_string(e) + " has zero length");
      be.normal = {(b.y - a.y) / be.length, -(b.x - a.x) / be.length};
      if (be.normal.x * (c.x - a.x) + be.normal.y * (c.y - a.y) > 0) be.normal = {-be.normal.x, -be.normal.y};
      be.neumann = bc.is_neumann && bc.is_neumann(Vec2{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
      out.push_back(be);
    }
  return out;
}

DirichletConstraints dirichlet_constraints(const TriangleMesh& mesh, const DofMap& dofs,
                                           const std::vector<BoundaryEdge>& boundary, const BoundaryConditions& bc) {
  DirichletConstraints c;
  c.fixed.assign(dofs.num_dofs, 0);
  c.values.assign(dofs.num_dofs, 0.0);
  auto fix = [&](int dof) {
    if (c.fixed[dof]) return;
    const Vec2 p = dofs.node_positions[dof];
    const double v = bc.dirichlet->value(p.x, p.y);
    if (!std::isfinite(v))
      throw std::invalid_argument("fem: Dirichlet data is not finite at (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")");
    c.fixed[dof] = 1;
    c.values[dof] = v;
    ++c.num_fixed;
  };
  for (const BoundaryEdge& be : boundary) {
    if (be.neumann) continue;
    if (!bc.dirichlet) throw std::invalid_argument("fem: a boundary edge is Dirichlet but no Dirichlet data was given");
    const auto& tri = mesh.triangles[be.triangle];
    fix(tri[(be.local + 1) % 3]);
    fix(tri[(be.local + 2) % 3]);
    if (dofs.degree == 2) fix(dofs.num_vertices + be.edge);
    if (dofs.degree == 3) fix(dofs.num_vertices + 2 * be.edge), fix(dofs.num_vertices + 2 * be.edge + 1);
  }
  if (c.num_fixed == 0) throw std::invalid_argument("fem: no Dirichlet boundary (the pure Neumann problem is not supported)");
  return c;
}

void add_neumann_load(const TriangleMesh& mesh, const DofMap& dofs, const std::vector<BoundaryEdge>& boundary,
                      const BoundaryConditions& bc, double eps, int quadrature_degree, std::vector<double>& load) {
  if (static_cast<int>(load.size()) != dofs.num_dofs) throw std::invalid_argument("fem: Neumann load vector has the wrong size");
  const LineRule& rule = line_rule(quadrature_degree);
  for (const BoundaryEdge& be : boundary) {
    if (!be.neumann) continue;
    if (!bc.neumann) throw std::invalid_argument("fem: a boundary edge is Neumann but no Neumann data was given");
    const TriangleGeometry g = triangle_geometry(mesh, be.triangle);
    const int i = (be.local + 1) % 3, j = (be.local + 2) % 3;
    const Vec2 a = g.vertices[i], b = g.vertices[j];
    const auto& cell = dofs.cell_dofs[be.triangle];
    for (std::size_t q = 0; q < rule.points.size(); ++q) {
      const double s = rule.points[q];
      std::array<double, 3> l{};
      l[i] = 1 - s;
      l[j] = s;
      const double x = a.x + s * (b.x - a.x), y = a.y + s * (b.y - a.y);
      const Taylor3 d = bc.neumann->taylor(x, y, 1);
      const double flux = eps * (d.d1[0] * be.normal.x + d.d1[1] * be.normal.y);
      if (!std::isfinite(flux))
        throw std::invalid_argument("fem: Neumann flux is not finite at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      const ShapeValues sv = shape_functions(dofs.degree, g, l);
      const double w = rule.weights[q] * be.length * flux;
      for (int k = 0; k < dofs.local_size; ++k) load[cell[k]] += w * sv.value[k];
    }
  }
}

}  // namespace anisometric::fem
