#include "anisometric/fem/lagrange.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anisometric::fem {

namespace {

Vec2 combination(const std::array<double, 3>& l, Vec2 p, Vec2 q, Vec2 r) {
  return {l[0] * p.x + l[1] * q.x + l[2] * r.x, l[0] * p.y + l[1] * q.y + l[2] * r.y};
}

// P3: local edge nodes 3 + 2k, 4 + 2k and the centroid node 9 of triangle t.
void p3_cell_dofs(const TriangleMesh& mesh, const EdgeTable& edges, std::size_t t, DofMap& d) {
  auto& c = d.cell_dofs[t];
  for (int k = 0; k < 3; ++k) {
    const auto ev = p3_edge_values(mesh, edges, t, k);
    c[3 + 2 * k] = d.num_vertices + static_cast<int>(ev[0]);
    c[4 + 2 * k] = d.num_vertices + static_cast<int>(ev[1]);
  }
  c[9] = d.num_vertices + 2 * static_cast<int>(edges.edges.size()) + static_cast<int>(t);
}

void add_node_positions(const TriangleMesh& mesh, const EdgeTable& edges, DofMap& d) {
  d.node_positions = mesh.vertices;
  const int k = d.degree;
  for (const auto& e : edges.edges)
    for (int i = 1; i < k; ++i) {  // P2 the midpoint; P3 at 1/3 and 2/3 from edges[e][0]
      const Vec2 p = mesh.vertices[e[0]], q = mesh.vertices[e[1]];
      const double s = static_cast<double>(i) / k;
      d.node_positions.push_back({p.x + s * (q.x - p.x), p.y + s * (q.y - p.y)});
    }
  if (k == 3)
    for (const auto& tri : mesh.triangles)
      d.node_positions.push_back(
          combination({1.0 / 3, 1.0 / 3, 1.0 / 3}, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]));
}

}  // namespace

DofMap build_dof_map(const TriangleMesh& mesh, const EdgeTable& edges, int degree) {
  if (degree < 1 || degree > kMaxLagrangeDegree)
    throw std::invalid_argument("fem: degree must be 1, 2 or 3, got " + std::to_string(degree));
  if (edges.triangle_edges.size() != mesh.triangles.size())
    throw std::invalid_argument("fem: edge table does not belong to the mesh");
  DofMap d;
  d.degree = degree;
  d.num_vertices = static_cast<int>(mesh.vertices.size());
  d.local_size = lagrange_local_size(degree);
  const int ne = static_cast<int>(edges.edges.size()), nt = static_cast<int>(mesh.triangles.size());
  d.num_dofs = d.num_vertices + (degree - 1) * ne + (degree == 3 ? nt : 0);
  d.cell_dofs.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    auto& c = d.cell_dofs[t];
    c.fill(-1);
    for (int k = 0; k < 3; ++k) c[k] = mesh.triangles[t][k];
    if (degree == 2)
      for (int k = 0; k < 3; ++k) c[3 + k] = d.num_vertices + edges.triangle_edges[t][k];
    if (degree == 3) p3_cell_dofs(mesh, edges, t, d);
  }
  add_node_positions(mesh, edges, d);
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
  const LagrangeBasisValues b = lagrange_basis(degree, l);
  const auto& gl = g.grad_lambda;
  // grad phi = sum_a dphi/dl_a grad l_a; Lap phi = sum_{a,b} d2phi/dl_a dl_b (grad l_a . grad l_b)
  std::array<double, 6> gram{};  // (00, 01, 02, 11, 12, 22), off-diagonal pairs counted twice
  for (int a = 0, i = 0; a < 3; ++a)
    for (int c = a; c < 3; ++c, ++i) gram[i] = (a == c ? 1 : 2) * (gl[a].x * gl[c].x + gl[a].y * gl[c].y);
  ShapeValues s;
  for (int n = 0; n < b.size; ++n) {
    s.value[n] = b.value[n];
    s.grad[n] = {b.d1[n][0] * gl[0].x + b.d1[n][1] * gl[1].x + b.d1[n][2] * gl[2].x,
                 b.d1[n][0] * gl[0].y + b.d1[n][1] * gl[1].y + b.d1[n][2] * gl[2].y};
    for (int i = 0; i < 6; ++i) s.laplacian[n] += b.d2[n][i] * gram[i];
  }
  return s;
}

FeFunction to_fe_function(const DofMap& dofs, const std::vector<double>& x) {
  if (static_cast<int>(x.size()) != dofs.num_dofs) throw std::invalid_argument("fem: coefficient vector has the wrong size");
  FeFunction u;
  u.degree = dofs.degree;
  const int cells = dofs.degree == 3 ? static_cast<int>(dofs.cell_dofs.size()) : 0;
  u.vertex_values.assign(x.begin(), x.begin() + dofs.num_vertices);
  if (dofs.degree >= 2) u.edge_values.assign(x.begin() + dofs.num_vertices, x.end() - cells);
  if (dofs.degree == 3) u.cell_values.assign(x.end() - cells, x.end());
  return u;
}

std::vector<double> to_coefficients(const DofMap& dofs, const FeFunction& u) {
  if (u.degree != dofs.degree || static_cast<int>(u.vertex_values.size()) != dofs.num_vertices ||
      static_cast<int>(u.vertex_values.size() + u.edge_values.size() + u.cell_values.size()) != dofs.num_dofs)
    throw std::invalid_argument("fem: FeFunction does not match the degree-" + std::to_string(dofs.degree) + " dof map");
  std::vector<double> x(u.vertex_values);
  x.insert(x.end(), u.edge_values.begin(), u.edge_values.end());
  x.insert(x.end(), u.cell_values.begin(), u.cell_values.end());
  return x;
}

}  // namespace anisometric::fem
