// Lagrange shape functions of degree 1..3 in barycentric coordinates (lagrange_basis.hpp).
#include "anisometric/lagrange_basis.hpp"

#include <stdexcept>
#include <string>

namespace anisometric {
namespace {

void check_degree(int degree) {
  if (degree < 1 || degree > kMaxLagrangeDegree)
    throw std::invalid_argument("Lagrange degree must be 1, 2 or 3, got " + std::to_string(degree));
}

// index of the symmetric pair (i, j) in (00, 01, 02, 11, 12, 22)
constexpr int pair_index(int i, int j) {
  if (i > j) return pair_index(j, i);
  return i == 0 ? j : i == 1 ? 2 + j : 5;
}

void add_d2(LagrangeBasisValues& s, int n, int i, int j, double v) { s.d2[n][pair_index(i, j)] += v; }

void basis_p1(const std::array<double, 3>& l, LagrangeBasisValues& s) {
  for (int j = 0; j < 3; ++j) {
    s.value[j] = l[j];
    s.d1[j][j] = 1;
  }
}

void basis_p2(const std::array<double, 3>& l, LagrangeBasisValues& s) {
  for (int j = 0; j < 3; ++j) {
    s.value[j] = l[j] * (2 * l[j] - 1);
    s.d1[j][j] = 4 * l[j] - 1;
    add_d2(s, j, j, j, 4);
    const int a = (j + 1) % 3, b = (j + 2) % 3, n = 3 + j;
    s.value[n] = 4 * l[a] * l[b];
    s.d1[n][a] = 4 * l[b];
    s.d1[n][b] = 4 * l[a];
    add_d2(s, n, a, b, 4);
  }
}

// (9/2) l_a l_b (3 l_a - 1): the P3 edge node at (l_a, l_b) = (2/3, 1/3).
void p3_edge_node(const std::array<double, 3>& l, int a, int b, int n, LagrangeBasisValues& s) {
  s.value[n] = 4.5 * l[a] * l[b] * (3 * l[a] - 1);
  s.d1[n][a] = 4.5 * l[b] * (6 * l[a] - 1);
  s.d1[n][b] = 4.5 * l[a] * (3 * l[a] - 1);
  add_d2(s, n, a, a, 27 * l[b]);
  add_d2(s, n, a, b, 4.5 * (6 * l[a] - 1));
}

void basis_p3(const std::array<double, 3>& l, LagrangeBasisValues& s) {
  for (int j = 0; j < 3; ++j) {
    const double x = l[j];
    s.value[j] = 0.5 * x * (3 * x - 1) * (3 * x - 2);
    s.d1[j][j] = 0.5 * (27 * x * x - 18 * x + 2);
    add_d2(s, j, j, j, 27 * x - 9);
    const int a = (j + 1) % 3, b = (j + 2) % 3;
    p3_edge_node(l, a, b, 3 + 2 * j, s);
    p3_edge_node(l, b, a, 4 + 2 * j, s);
  }
  s.value[9] = 27 * l[0] * l[1] * l[2];
  s.d1[9] = {27 * l[1] * l[2], 27 * l[0] * l[2], 27 * l[0] * l[1]};
  add_d2(s, 9, 0, 1, 27 * l[2]);
  add_d2(s, 9, 0, 2, 27 * l[1]);
  add_d2(s, 9, 1, 2, 27 * l[0]);
}

}  // namespace

int lagrange_local_size(int degree) {
  check_degree(degree);
  return (degree + 1) * (degree + 2) / 2;
}

std::array<double, 3> lagrange_node(int degree, int node) {
  const int n = lagrange_local_size(degree);
  if (node < 0 || node >= n) throw std::invalid_argument("Lagrange node " + std::to_string(node) + " out of range");
  std::array<double, 3> l{};
  if (node < 3) {
    l[node] = 1;
  } else if (degree == 2) {
    const int j = node - 3;
    l[(j + 1) % 3] = l[(j + 2) % 3] = 0.5;
  } else if (node < 9) {
    const int j = (node - 3) / 2, second = (node - 3) % 2;
    l[(j + 1) % 3] = second ? 1.0 / 3 : 2.0 / 3;
    l[(j + 2) % 3] = second ? 2.0 / 3 : 1.0 / 3;
  } else {
    l = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  }
  return l;
}

LagrangeBasisValues lagrange_basis(int degree, const std::array<double, 3>& l) {
  LagrangeBasisValues s;
  s.size = lagrange_local_size(degree);
  if (degree == 1) basis_p1(l, s);
  else if (degree == 2) basis_p2(l, s);
  else basis_p3(l, s);
  return s;
}

std::array<std::size_t, 2> p3_edge_values(const TriangleMesh& mesh, const EdgeTable& edges, std::size_t t, int j) {
  const std::size_t e = static_cast<std::size_t>(edges.triangle_edges[t][j]);
  const int a = mesh.triangles[t][(j + 1) % 3];
  // local node 3 + 2j is next to vertex a; value 2e is next to edges.edges[e][0]
  if (edges.edges[e][0] == a) return {2 * e, 2 * e + 1};
  return {2 * e + 1, 2 * e};
}

}  // namespace anisometric
