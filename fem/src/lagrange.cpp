#include "anisometric/fem/lagrange.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anisometric::fem {

DofMap build_dof_map(const TriangleMesh& mesh, const EdgeTable& edges, int degree) {
  if (degree != 1 && degree != 2) throw std::invalid_argument("fem: degree must be 1 or 2, got " + std::to_string(degree));
  if (edges.triangle_edges.size() != mesh.triangles.size())
    throw std::invalid_argument("fem: edge table does not belong to the mesh");
  DofMap d;
  d.degree = degree;
  d.num_vertices = static_cast<int>(mesh.vertices.size());
  d.local_size = degree == 1 ? 3 : 6;
  d.num_dofs = d.num_vertices + (degree == 2 ? static_cast<int>(edges.edges.size()) : 0);
  d.cell_dofs.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    auto& c = d.cell_dofs[t];
    c.fill(-1);
    for (int k = 0; k < 3; ++k) c[k] = mesh.triangles[t][k];
    if (degree == 2)
      for (int k = 0; k < 3; ++k) c[3 + k] = d.num_vertices + edges.triangle_edges[t][k];
  }
  d.node_positions = mesh.vertices;
  if (degree == 2)
    for (const auto& e : edges.edges) {
      const Vec2 p = mesh.vertices[e[0]], q = mesh.vertices[e[1]];
      d.node_positions.push_back({0.5 * (p.x + q.x), 0.5 * (p.y + q.y)});
    }
  return d;
}

TriangleGeometry triangle_geometry(const TriangleMesh& mesh, std::size_t t) {
  TriangleGeometry g;
  for (int k = 0; k < 3; ++k) g.vertices[k] = mesh.vertices[mesh.triangles[t][k]];
  const Vec2 p = g.vertices[0], q = g.vertices[1], r = g.vertices[2];
  const double twice = (q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y);
  if (!(std::fabs(twice) > 0) || !std::isfinite(twice))
    throw std::invalid_argument("fem: triangle " + std::to_string(t) + " is degenerate");
  g.area = 0.5 * std::fabs(twice);
  // grad lambda_k = rot(edge opposite k) / (2 signed area)
  for (int k = 0; k < 3; ++k) {
    const Vec2 a = g.vertices[(k + 1) % 3], b = g.vertices[(k + 2) % 3];
    g.grad_lambda[k] = {(a.y - b.y) / twice, (b.x - a.x) / twice};
  }
  return g;
}

ShapeValues shape_functions(int degree, const TriangleGeometry& g, const std::array<double, 3>& l) {
  ShapeValues s;
  const auto& gl = g.grad_lambda;
  if (degree == 1) {
    for (int k = 0; k < 3; ++k) {
      s.value[k] = l[k];
      s.grad[k] = gl[k];
    }
    return s;
  }
  for (int k = 0; k < 3; ++k) {
    // vertex: lambda_k (2 lambda_k - 1)
    s.value[k] = l[k] * (2 * l[k] - 1);
    const double c = 4 * l[k] - 1;
    s.grad[k] = {c * gl[k].x, c * gl[k].y};
    s.laplacian[k] = 4 * (gl[k].x * gl[k].x + gl[k].y * gl[k].y);
    // edge opposite k: 4 lambda_i lambda_j
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    s.value[3 + k] = 4 * l[i] * l[j];
    s.grad[3 + k] = {4 * (l[i] * gl[j].x + l[j] * gl[i].x), 4 * (l[i] * gl[j].y + l[j] * gl[i].y)};
    s.laplacian[3 + k] = 8 * (gl[i].x * gl[j].x + gl[i].y * gl[j].y);
  }
  return s;
}

FeFunction to_fe_function(const DofMap& dofs, const std::vector<double>& x) {
  if (static_cast<int>(x.size()) != dofs.num_dofs) throw std::invalid_argument("fem: coefficient vector has the wrong size");
  FeFunction u;
  u.degree = dofs.degree;
  u.vertex_values.assign(x.begin(), x.begin() + dofs.num_vertices);
  if (dofs.degree == 2) u.edge_values.assign(x.begin() + dofs.num_vertices, x.end());
  return u;
}

std::vector<double> to_coefficients(const DofMap& dofs, const FeFunction& u) {
  if (u.degree != dofs.degree || static_cast<int>(u.vertex_values.size()) != dofs.num_vertices ||
      static_cast<int>(u.vertex_values.size() + u.edge_values.size()) != dofs.num_dofs)
    throw std::invalid_argument("fem: FeFunction does not match the degree-" + std::to_string(dofs.degree) + " dof map");
  std::vector<double> x(u.vertex_values);
  x.insert(x.end(), u.edge_values.begin(), u.edge_values.end());
  return x;
}

}  // namespace anisometric::fem
