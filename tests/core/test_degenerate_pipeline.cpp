// The whole core pipeline on data whose m-th derivatives vanish or degenerate: polynomials of
// every degree <= 3 given as P1 or P2 nodal data, recovered, turned into every metric. The
// result must be SPD and bounded by hmax, and exactly hmax where d^m f = 0 (e.g. the third
// derivatives of a quadratic, which a P2 interpolant reproduces).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>

#include "anisometric/metric_field.hpp"
#include "anisometric/recovery.hpp"

using namespace anisometric;

namespace {

struct Poly {
  const char* name;
  int degree;
  std::function<double(double, double)> f;
};

TriangleMesh perturbed_square() {
  TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, 14, 14);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (Vec2& z : mesh.vertices)
    if (std::fabs(z.x) < 1 && std::fabs(z.y) < 1) z.x += u(rng), z.y += u(rng);
  return mesh;
}

}  // namespace

TEST_CASE("constants, linear, quadratic and cubic data give SPD metrics bounded by hmax") {
  const TriangleMesh mesh = perturbed_square();
  const EdgeTable edges = build_edges(mesh);
  const std::vector<Poly> polys = {
      {"constant", 0, [](double, double) { return 3.0; }},
      {"linear", 1, [](double x, double y) { return 2 * x - y / 2 + 1; }},
      {"x^2 + y/2", 2, [](double x, double y) { return x * x + y / 2; }},
      {"x^2 - 3xy", 2, [](double x, double y) { return x * x - 3 * x * y; }},
      {"x^3", 3, [](double x, double) { return x * x * x; }},
      {"x^2 y", 3, [](double x, double y) { return x * x * y; }},
      {"x^3 - 3xy^2 + 1e6", 3, [](double x, double y) { return x * x * x - 3 * x * y * y + 1e6; }},
  };
  const double hmin = 1e-4, hmax = 0.4;
  for (const Poly& poly : polys) {
    std::vector<double> vv, ev;
    for (const Vec2& z : mesh.vertices) vv.push_back(poly.f(z.x, z.y));
    for (const auto& e : edges.edges) {
      const Vec2 p = mesh.vertices[e[0]], q = mesh.vertices[e[1]];
      ev.push_back(poly.f((p.x + q.x) / 2, (p.y + q.y) / 2));
    }
    for (int degree : {1, 2}) {
      const int order = degree + 1;
      for (bool p2_data : {false, true}) {
        const DerivativeField d = p2_data ? recover_derivatives_p2(mesh, edges, vv, ev, order)
                                          : recover_derivatives_p1(mesh, vv, order);
        for (Norm norm : {Norm::Lp, Norm::W1p})
          for (double alpha : {0.0, 100.0}) {
            MetricOptions opt;
            opt.spec = {norm, 2, degree, alpha};
            opt.target_triangles = 2000;
            opt.hmin = hmin;
            opt.hmax = hmax;
            const MetricFieldResult r = build_metric_field(mesh, d, opt);
            CAPTURE(poly.name);
            CAPTURE(degree);
            CAPTURE(p2_data);
            for (const Sym2& h : r.metric) {
              REQUIRE(h.finite());
              const Eigen2 e = eigen(h);
              CHECK(e.l2 >= (1 - 1e-9) / (hmax * hmax));
              CHECK(e.l1 <= (1 + 1e-9) / (hmin * hmin));
              if (poly.degree < order) {  // d^m f = 0: the coarsest metric allowed
                CHECK(e.l1 == doctest::Approx(1 / (hmax * hmax)));
                CHECK(e.l2 == doctest::Approx(1 / (hmax * hmax)));
              }
            }
          }
      }
    }
  }
}
