// The P1/P2/P3 Lagrange shape functions and dof maps of the solver (fem/lagrange.hpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "anisometric/fem/lagrange.hpp"
#include "anisometric/fem/structured_meshes.hpp"

using namespace anisometric;

TEST_CASE("P1/P2/P3 shape functions: nodal basis, partition of unity, gradients and Laplacians") {
  TriangleMesh m;
  m.vertices = {{0.1, 0.2}, {1.3, 0.4}, {0.5, 1.1}};
  m.triangles = {{0, 1, 2}};
  const auto g = fem::triangle_geometry(m, 0);
  for (int degree = 1; degree <= 3; ++degree) {
    const int n = (degree + 1) * (degree + 2) / 2;
    for (int a = 0; a < n; ++a) {
      const auto s = fem::shape_functions(degree, g, lagrange_node(degree, a));
      for (int i = 0; i < n; ++i) CHECK(s.value[i] == doctest::Approx(a == i ? 1.0 : 0.0));
    }
    // at a generic point: sum phi = 1, sum grad phi = 0, gradient = finite difference of the value
    const std::array<double, 3> l = {0.2, 0.3, 0.5};
    const auto s = fem::shape_functions(degree, g, l);
    double sum = 0, gx = 0, gy = 0, lap = 0;
    for (int i = 0; i < n; ++i) sum += s.value[i], gx += s.grad[i].x, gy += s.grad[i].y, lap += s.laplacian[i];
    CHECK(sum == doctest::Approx(1.0));
    CHECK(std::fabs(gx) < 1e-12);
    CHECK(std::fabs(gy) < 1e-12);
    CHECK(std::fabs(lap) < 1e-12);
    // moving by (h, 0) changes lambda by h * grad lambda
    const double h = 1e-6;
    for (int dir = 0; dir < 2; ++dir) {
      std::array<double, 3> lp{}, lm{};
      for (int k = 0; k < 3; ++k) {
        const double dl = dir == 0 ? g.grad_lambda[k].x : g.grad_lambda[k].y;
        lp[k] = l[k] + h * dl;
        lm[k] = l[k] - h * dl;
      }
      const auto sp = fem::shape_functions(degree, g, lp), sm = fem::shape_functions(degree, g, lm);
      for (int i = 0; i < n; ++i) {
        const double fd = (sp.value[i] - sm.value[i]) / (2 * h);
        CHECK(fd == doctest::Approx(dir == 0 ? s.grad[i].x : s.grad[i].y).epsilon(1e-7));
        // Laplacian: the gradient is at most quadratic, so central differences are exact
        if (dir == 0) {
          const double dxx = (sp.grad[i].x - sm.grad[i].x) / (2 * h);
          std::array<double, 3> lq{}, lr{};
          for (int k = 0; k < 3; ++k) lq[k] = l[k] + h * g.grad_lambda[k].y, lr[k] = l[k] - h * g.grad_lambda[k].y;
          const double dyy = (fem::shape_functions(degree, g, lq).grad[i].y - fem::shape_functions(degree, g, lr).grad[i].y) / (2 * h);
          CHECK(dxx + dyy == doctest::Approx(s.laplacian[i]).epsilon(1e-6).scale(1.0));
        }
      }
    }
  }
}

TEST_CASE("P2 dof map: vertices then edges in build_edges order") {
  const TriangleMesh m = structured_rectangle(0, 1, 0, 1, 3, 2);
  const EdgeTable e = build_edges(m);
  const auto d = fem::build_dof_map(m, e, 2);
  CHECK(d.num_dofs == static_cast<int>(m.num_vertices() + e.edges.size()));
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int dof = d.cell_dofs[t][3 + k];
      const Vec2 p = m.vertices[m.triangles[t][(k + 1) % 3]], q = m.vertices[m.triangles[t][(k + 2) % 3]];
      CHECK(d.node_positions[dof].x == doctest::Approx(0.5 * (p.x + q.x)));
      CHECK(d.node_positions[dof].y == doctest::Approx(0.5 * (p.y + q.y)));
    }
  CHECK_THROWS_AS(fem::build_dof_map(m, e, 4), std::invalid_argument);
}

TEST_CASE("P3 dof map: every local node sits where the basis puts it, shared edge nodes agree") {
  const TriangleMesh m = fem::perturb_interior(structured_rectangle(0, 1, 0, 1, 4, 3), 0.2, 5);
  const EdgeTable e = build_edges(m);
  const auto d = fem::build_dof_map(m, e, 3);
  CHECK(d.local_size == 10);
  CHECK(d.num_dofs == static_cast<int>(m.num_vertices() + 2 * e.edges.size() + m.num_triangles()));
  std::vector<int> uses(d.num_dofs, 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto g = fem::triangle_geometry(m, t);
    for (int k = 0; k < 10; ++k) {
      const auto l = lagrange_node(3, k);
      const int dof = d.cell_dofs[t][k];
      ++uses[dof];
      CHECK(d.node_positions[dof].x == doctest::Approx(l[0] * g.vertices[0].x + l[1] * g.vertices[1].x + l[2] * g.vertices[2].x));
      CHECK(d.node_positions[dof].y == doctest::Approx(l[0] * g.vertices[0].y + l[1] * g.vertices[1].y + l[2] * g.vertices[2].y));
    }
  }
  for (int dof = 0; dof < d.num_dofs; ++dof) CHECK(uses[dof] >= 1);
}
