// The prepared recovery (RecoveryOperator): the same derivatives as the direct recovery for
// P1, P2 and P3 data and every order, exact on polynomials through the stored fits, reusable
// for new data on the same mesh, and refusing data of the wrong size.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "anisometric/recovery.hpp"
#include "recovery_meshes.hpp"

using namespace anisometric;

namespace {

// A smooth non-polynomial field and, with `poly`, a polynomial of total degree 4.
double field(Vec2 z, bool poly) {
  if (poly) return 0.3 + z.x * z.x * z.x * z.y - 2 * z.x * z.y * z.y * z.y + 0.5 * z.y * z.y - z.x;
  return std::sin(3 * z.x - z.y) * std::exp(0.5 * z.y) + z.x * z.x * z.y;
}

struct Data {
  std::vector<double> vertex, mid, thirds, centres;
};

Data nodal(const TriangleMesh& mesh, const EdgeTable& edges, bool poly) {
  Data d;
  for (const Vec2& p : mesh.vertices) d.vertex.push_back(field(p, poly));
  for (const auto& e : edges.edges) {
    const Vec2 a = mesh.vertices[e[0]], b = mesh.vertices[e[1]];
    d.mid.push_back(field({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}, poly));
    d.thirds.push_back(field({(2 * a.x + b.x) / 3, (2 * a.y + b.y) / 3}, poly));
    d.thirds.push_back(field({(a.x + 2 * b.x) / 3, (a.y + 2 * b.y) / 3}, poly));
  }
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) d.centres.push_back(field(mesh.barycentre(t), poly));
  return d;
}

// max |a - b| / max |b|
double relative_difference(const DerivativeField& a, const DerivativeField& b) {
  REQUIRE(a.order == b.order);
  REQUIRE(a.values.size() == b.values.size());
  double scale = 0, diff = 0;
  for (std::size_t i = 0; i < b.values.size(); ++i) {
    scale = std::fmax(scale, std::fabs(b.values[i]));
    diff = std::fmax(diff, std::fabs(a.values[i] - b.values[i]));
  }
  return diff / scale;
}

}  // namespace

TEST_CASE("recovery operator: the direct recovery's derivatives for P1, P2, P3 data and orders 2..4") {
  // a coarse mesh (large boundary share, corners) and a finer one
  for (int n : {6, 14}) {
    const TriangleMesh mesh = testing::perturbed_rectangle(-1, 1.5, -0.5, 1, n, n + 1, 0.28, 11u + n);
    const EdgeTable edges = build_edges(mesh);
    for (bool poly : {false, true}) {
      const Data d = nodal(mesh, edges, poly);
      for (int order = 2; order <= 4; ++order) {
        CAPTURE(n);
        CAPTURE(poly);
        CAPTURE(order);
        // the same fits, rounded differently: fourth derivatives amplify rounding by h^-4
        const double tol = order == 4 ? 1e-8 : 1e-10;
        RecoveryReport direct_report, op_report;
        const DerivativeField p1 = recover_derivatives_p1(mesh, d.vertex, order, {}, &direct_report);
        const RecoveryOperator op1 = RecoveryOperator::p1(mesh, order);
        CHECK(relative_difference(op1.apply(d.vertex, {}, {}, &op_report), p1) < tol);
        CHECK(op_report.rings == direct_report.rings);
        CHECK(op_report.degenerate == direct_report.degenerate);
        const DerivativeField p2 = recover_derivatives_p2(mesh, edges, d.vertex, d.mid, order);
        CHECK(relative_difference(RecoveryOperator::p2(mesh, edges, order).apply(d.vertex, d.mid), p2) < tol);
        const DerivativeField p3 = recover_derivatives_p3(mesh, edges, d.vertex, d.thirds, d.centres, order);
        CHECK(relative_difference(RecoveryOperator::p3(mesh, edges, order).apply(d.vertex, d.thirds, d.centres), p3) < tol);
      }
    }
  }
}

TEST_CASE("recovery operator: one operator serves new data on its mesh, exact on a quartic") {
  const TriangleMesh mesh = testing::perturbed_rectangle(0, 1, 0, 2, 10, 12, 0.25, 5u);
  const EdgeTable edges = build_edges(mesh);
  const RecoveryOperator op = RecoveryOperator::p2(mesh, edges, 3);
  CHECK(op.data_degree() == 2);
  CHECK(op.order() == 3);
  CHECK(op.memory_bytes() > 0);
  const Data smooth = nodal(mesh, edges, false), quartic = nodal(mesh, edges, true);
  const DerivativeField first = op.apply(smooth.vertex, smooth.mid);
  const DerivativeField q = op.apply(quartic.vertex, quartic.mid);
  CHECK(relative_difference(first, recover_derivatives_p2(mesh, edges, smooth.vertex, smooth.mid, 3)) < 1e-10);
  // third derivatives of 0.3 + x^3 y - 2 x y^3 + y^2/2 - x: (6y, 6x, -12y, -12x); the fit
  // degree 4 reproduces the quartic
  double scale = 0, err = 0;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const double x = mesh.vertices[v].x, y = mesh.vertices[v].y;
    const double exact[4] = {6 * y, 6 * x, -12 * y, -12 * x};
    for (int i = 0; i < 4; ++i) {
      scale = std::fmax(scale, std::fabs(exact[i]));
      err = std::fmax(err, std::fabs(q.at(v)[i] - exact[i]));
    }
  }
  CHECK(err / scale < 1e-9);
  // a second apply of the first data gives the same bits
  CHECK(op.apply(smooth.vertex, smooth.mid).values == first.values);
}

TEST_CASE("recovery operator: data of the wrong size or not finite is refused") {
  const TriangleMesh mesh = testing::perturbed_rectangle(0, 1, 0, 1, 5, 5, 0.2, 3u);
  const EdgeTable edges = build_edges(mesh);
  const RecoveryOperator op = RecoveryOperator::p2(mesh, edges, 2);
  const std::vector<double> v(mesh.num_vertices(), 1.0), e(edges.edges.size(), 1.0);
  CHECK_NOTHROW(op.apply(v, e));
  CHECK_THROWS_AS(op.apply(v, {}), std::invalid_argument);
  CHECK_THROWS_AS(op.apply(std::vector<double>(3, 1.0), e), std::invalid_argument);
  std::vector<double> bad = e;
  bad[2] = NAN;
  CHECK_THROWS_AS(op.apply(v, bad), std::invalid_argument);
  CHECK_THROWS_AS(RecoveryOperator::p1(mesh, 5), std::invalid_argument);
}
