// Fourth derivatives (m = 4, for P3 metrics): exact on quartics (fit degree 4) and quintics
// (fit degree 5, the default) from P1, P2 and P3 data, interior and boundary vertices.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "anisometric/recovery.hpp"
#include "recovery_meshes.hpp"

using namespace anisometric;

namespace {

// sum_k c_k (x - x0)^(d-j) (y - y0)^j over d <= deg, j <= d, with its exact partial derivatives.
struct Poly {
  int deg;
  double x0 = 0.3, y0 = -0.2;
  std::vector<double> c;
  Poly(int d, unsigned seed) : deg(d) {
    std::mt19937 rng(seed);
    for (int k = 0; k < (d + 1) * (d + 2) / 2; ++k) c.push_back(static_cast<double>(rng() % 2001) / 1000.0 - 1.0);
  }
  // d^(a+b) / dx^a dy^b at (x, y)
  double derivative(double x, double y, int a, int b) const {
    auto falling = [](int n, int k) {
      double r = 1;
      for (int i = 0; i < k; ++i) r *= n - i;
      return r;
    };
    double r = 0;
    int k = 0;
    for (int d = 0; d <= deg; ++d)
      for (int j = 0; j <= d; ++j, ++k) {
        const int px = d - j, py = j;
        if (px < a || py < b) continue;
        r += c[k] * falling(px, a) * falling(py, b) * std::pow(x - x0, px - a) * std::pow(y - y0, py - b);
      }
    return r;
  }
  double value(Vec2 p) const { return derivative(p.x, p.y, 0, 0); }
};

double max_relative_error(const TriangleMesh& mesh, const DerivativeField& rec, const Poly& f) {
  double err = 0, scale = 0;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    for (int i = 0; i <= 4; ++i) {
      const double exact = f.derivative(mesh.vertices[v].x, mesh.vertices[v].y, 4 - i, i);
      err = std::fmax(err, std::fabs(rec.at(v)[i] - exact));
      scale = std::fmax(scale, std::fabs(exact));
    }
  return err / scale;
}

}  // namespace

TEST_CASE("recovery: 4th derivatives are exact on quartics and quintics from P1, P2 and P3 data") {
  const TriangleMesh mesh = testing::perturbed_rectangle(-1, 2, -0.5, 1, 10, 10, 0.28, 29u);
  const EdgeTable edges = build_edges(mesh);
  for (int extra : {0, 1}) {
    CAPTURE(extra);
    RecoveryOptions opt;
    opt.extra_degree = extra;
    const Poly f(4 + extra, 11u + extra);
    std::vector<double> vertex, mid, thirds, centres;
    for (const Vec2& p : mesh.vertices) vertex.push_back(f.value(p));
    for (const auto& e : edges.edges) {
      const Vec2 a = mesh.vertices[e[0]], b = mesh.vertices[e[1]];
      mid.push_back(f.value({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}));
      thirds.push_back(f.value({(2 * a.x + b.x) / 3, (2 * a.y + b.y) / 3}));
      thirds.push_back(f.value({(a.x + 2 * b.x) / 3, (a.y + 2 * b.y) / 3}));
    }
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) centres.push_back(f.value(mesh.barycentre(t)));
    RecoveryReport rep;
    const DerivativeField p1 = recover_derivatives_p1(mesh, vertex, 4, opt, &rep);
    CHECK(p1.order == 4);
    CHECK(rep.degenerate == 0);
    CHECK(max_relative_error(mesh, p1, f) < 1e-8);
    const DerivativeField p2 = recover_derivatives_p2(mesh, edges, vertex, mid, 4, opt, &rep);
    CHECK(rep.degenerate == 0);
    CHECK(max_relative_error(mesh, p2, f) < 1e-8);
    const DerivativeField p3 = recover_derivatives_p3(mesh, edges, vertex, thirds, centres, 4, opt, &rep);
    CHECK(rep.degenerate == 0);
    CHECK(rep.reduced_degree == 0);
    CHECK(max_relative_error(mesh, p3, f) < 1e-8);
    // P3 data: an interior 1-ring holds 7 vertices, 2 x 12 edge nodes and 6 centres (37 nodes),
    // enough for the degree-5 fit (21 coefficients, 27 nodes needed)
    // at interior vertices, so P3 patches are smaller than P1 ones
    CHECK(rep.rings[1] > 0);
  }
  // bad P3 input: wrong counts
  const std::vector<double> v(mesh.num_vertices(), 1.0);
  CHECK_THROWS_AS(recover_derivatives_p3(mesh, edges, v, std::vector<double>(edges.edges.size(), 1.0),
                                         std::vector<double>(mesh.num_triangles(), 1.0), 4),
                  std::invalid_argument);
  CHECK_THROWS_AS(recover_derivatives_p1(mesh, v, 5), std::invalid_argument);
}
