// Mesh quality against a metric (thesis: Proposition propSTan, section "Quality of a
// triangulation generated from a metric").
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "anisometric/expression.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/quality.hpp"

using namespace anisometric;

namespace {

const double kPi = std::acos(-1.0);
const double kRhoEq = 4 / std::sqrt(3.0);

Vec2 apply(const Sym2& s, Vec2 z) { return {s.a * z.x + s.b * z.y, s.b * z.x + s.c * z.y}; }
Vec2 apply(const Mat2& m, Vec2 z) { return m.apply(z); }

// Triangle with vertices 0, (1, 0) and the point at angle theta, length L from the origin.
std::array<Vec2, 3> with_angle(double theta, double L = 1) { return {Vec2{0, 0}, Vec2{1, 0}, Vec2{L * std::cos(theta), L * std::sin(theta)}}; }

}  // namespace

TEST_CASE("sliverness: S = max(1, tan(theta/2)) for the largest angle") {
  const double s3 = std::sqrt(3.0);
  CHECK(sliverness({0, 0}, {1, 0}, {0.5, s3 / 2}) == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(sliverness({0, 0}, {1, 0}, {0, 1}) == doctest::Approx(1.0).epsilon(1e-14));  // tan 45 = 1
  // acute, not equilateral: still 1
  CHECK(sliverness({0, 0}, {1, 0}, {0.3, 0.8}) == 1.0);
  // isoceles with apex 120 deg: tan 60 = sqrt 3
  const auto t = with_angle(2 * kPi / 3);
  CHECK(sliverness(t[0], t[1], t[2]) == doctest::Approx(s3).epsilon(1e-13));
  // non-isoceles obtuse triangles, independent of orientation / vertex order / similarity
  for (double deg : {100.0, 135.0, 150.0, 170.0, 179.0}) {
    const double th = deg * kPi / 180;
    const auto u = with_angle(th, 0.37);
    const double expect = std::tan(th / 2);
    CHECK(sliverness(u[0], u[1], u[2]) == doctest::Approx(expect).epsilon(1e-12));
    CHECK(sliverness(u[2], u[1], u[0]) == doctest::Approx(expect).epsilon(1e-12));
    const Mat2 sim{2.0, -1.0, 1.0, 2.0};  // rotation-dilation
    CHECK(sliverness(apply(sim, u[1]), apply(sim, u[2]), apply(sim, u[0])) == doctest::Approx(expect).epsilon(1e-12));
  }
  // the largest angle is at the second vertex here: (0,0), (1,0), (2, 0.1) -> angle at (1,0)
  const Vec2 a{0, 0}, b{1, 0}, c{2, 0.1};
  const double ang = kPi - std::atan2(0.1, 1.0);
  CHECK(sliverness(a, b, c) == doctest::Approx(std::tan(ang / 2)).epsilon(1e-12));
  CHECK_THROWS_AS(sliverness({0, 0}, {1, 1}, {2, 2}), std::invalid_argument);
  CHECK_THROWS_AS(sliverness({0, 0}, {1, 0}, {NAN, 1}), std::invalid_argument);
}

TEST_CASE("rho = diam^2 / |T|") {
  const double s3 = std::sqrt(3.0);
  CHECK(rho({0, 0}, {1, 0}, {0.5, s3 / 2}) == doctest::Approx(kRhoEq).epsilon(1e-14));
  CHECK(rho({0, 0}, {1, 0}, {0, 1}) == doctest::Approx(4.0).epsilon(1e-14));       // 2 / (1/2)
  CHECK(rho({0, 0}, {3, 0}, {0, 4}) == doctest::Approx(25.0 / 6).epsilon(1e-14));  // 25 / 6
  CHECK(rho({5, 5}, {5, 9}, {8, 5}) == doctest::Approx(25.0 / 6).epsilon(1e-14));
  CHECK_THROWS_AS(rho({0, 0}, {1, 0}, {2, 0}), std::invalid_argument);
}

TEST_CASE("rho_in_metric(T, h) = rho(sqrt(h) T), minimal for triangles equilateral in h") {
  const Vec2 p{0.1, -0.3}, q{1.7, 0.2}, r{-0.4, 0.9};
  for (const Sym2 h : {Sym2{4, 1, 2}, Sym2{100, -3, 0.25}, Sym2{1, 0, 1}, Sym2{1e4, 0, 1e-2}}) {
    const Sym2 A = sqrt_psd(h);
    CHECK(rho_in_metric(p, q, r, h) == doctest::Approx(rho(apply(A, p), apply(A, q), apply(A, r))).epsilon(1e-12));
    // T = A^{-1} R T_eq is equilateral for h, for any rotation R: rho_h(T) = 4/sqrt3 and
    // every other triangle has a larger rho_h.
    const double s3 = std::sqrt(3.0);
    const Vec2 eq[3] = {{0, 0}, {1, 0}, {0.5, s3 / 2}};
    const double det = A.det();
    const Sym2 Ainv{A.c / det, -A.b / det, A.a / det};
    for (double angle : {0.0, 0.4, 2.0}) {
      const Mat2 R = Mat2::rotation(angle);
      Vec2 t[3];
      for (int k = 0; k < 3; ++k) t[k] = apply(Ainv, R.apply(eq[k]));
      CHECK(rho_in_metric(t[0], t[1], t[2], h) == doctest::Approx(kRhoEq).epsilon(1e-10));
      CHECK(metric_length(t[0], t[1], h) == doctest::Approx(1.0).epsilon(1e-10));
      CHECK(metric_length(t[1], t[2], h) == doctest::Approx(1.0).epsilon(1e-10));
    }
    CHECK(rho_in_metric(p, q, r, h) > kRhoEq);
  }
  CHECK_THROWS_AS(rho_in_metric(p, q, r, Sym2{1, 2, 1}), std::invalid_argument);  // indefinite
  CHECK_THROWS_AS(rho_in_metric(p, q, r, Sym2{NAN, 0, 1}), std::invalid_argument);
}

TEST_CASE("metric_length") {
  // (1,2)^T [[4,1],[1,2]] (1,2) = 4 + 4 + 8 = 16
  CHECK(metric_length({1, 1}, {2, 3}, Sym2{4, 1, 2}) == doctest::Approx(4.0).epsilon(1e-15));
  CHECK(metric_length({0, 0}, {3, 4}, Sym2::identity()) == doctest::Approx(5.0).epsilon(1e-15));
  CHECK(metric_length({0, 0}, {1, -1}, Sym2{1, 1, 1}) == 0.0);  // semi-definite, kernel direction
  CHECK_THROWS_AS(metric_length({0, 0}, {1, 0}, Sym2{-1, 0, 1}), std::invalid_argument);
}

TEST_CASE("triangle_quality uses h_T = mean of the vertex metrics") {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0}, {2, 0}, {0, 1}};
  mesh.triangles = {{0, 1, 2}};
  const std::vector<Sym2> m = {{1, 0, 1}, {4, 1, 2}, {1, 2, 7}};  // mean {2, 1, 10/3}
  const Sym2 hT{2, 1, 10.0 / 3};
  const TriangleQuality q = triangle_quality(mesh, m);
  REQUIRE(q.rho.size() == 1);
  CHECK(q.log_size[0] == doctest::Approx(std::log(1.0 * std::sqrt(hT.det()))).epsilon(1e-14));
  CHECK(q.rho[0] == doctest::Approx(rho_in_metric({0, 0}, {2, 0}, {0, 1}, hT)).epsilon(1e-14));
  CHECK(q.sliverness[0] == doctest::Approx(1.0));
  // S, rho, sigma of a single triangle
  const MeshQuality s = summarize(q);
  CHECK(s.sigma == 1.0);
  CHECK(s.rho == q.rho[0]);
}

TEST_CASE("mesh_quality: adapted lattice has rho = 4/sqrt3, sigma = 1") {
  // Equilateral lattice mapped by A^{-1}, A = sqrt(h), h constant: every triangle is
  // equilateral of the same size in the metric.
  const Sym2 h{50, 7, 2};
  const Sym2 A = sqrt_psd(h);
  const double det = A.det();
  const Sym2 Ainv{A.c / det, -A.b / det, A.a / det};
  TriangleMesh mesh;
  const int n = 6;
  const double s3 = std::sqrt(3.0);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.vertices.push_back(apply(Ainv, Vec2{i + 0.5 * j, 0.5 * s3 * j}));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      mesh.triangles.push_back({v, v + 1, v + n + 1});
      mesh.triangles.push_back({v + 1, v + n + 2, v + n + 1});
    }
  mesh.orient();
  const std::vector<Sym2> m(mesh.num_vertices(), h);
  const MeshQuality q = mesh_quality(mesh, m);
  CHECK(q.rho == doctest::Approx(kRhoEq).epsilon(1e-10));
  CHECK(q.sigma == doctest::Approx(1.0).epsilon(1e-10));
  CHECK(q.S >= 1.0);
  // In the Euclidean metric the same mesh is stretched: rho is larger.
  const MeshQuality e = mesh_quality(mesh, std::vector<Sym2>(mesh.num_vertices(), Sym2::identity()));
  CHECK(e.rho > 2 * kRhoEq);
  CHECK(e.sigma == doctest::Approx(1.0).epsilon(1e-10));
  // edge lengths: all 1 in the metric
  const EdgeTable edges = build_edges(mesh);
  for (double l : metric_edge_lengths(mesh, edges, m)) CHECK(l == doctest::Approx(1.0).epsilon(1e-10));
}

TEST_CASE("summarize: S = sqrt(mean S^2), sigma = exp(mean |e - mean e|)") {
  TriangleQuality q;
  q.sliverness = {1.0, std::sqrt(3.0)};
  q.rho = {4.0, 6.0};
  q.log_size = {std::log(1.0), std::log(4.0)};  // areas a and 4a in the metric
  const MeshQuality s = summarize(q);
  CHECK(s.S == doctest::Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(s.rho == doctest::Approx(5.0));
  CHECK(s.sigma == doctest::Approx(2.0).epsilon(1e-15));  // |e - mean| = ln 2 for both

  // a mesh: two triangles of areas 1/2 and 2 with the identity metric -> sigma = 2
  TriangleMesh mesh;
  mesh.vertices = {{0, 0}, {1, 0}, {0, 1}, {-2, 0}, {0, -2}};
  mesh.triangles = {{0, 1, 2}, {0, 3, 4}};
  mesh.orient();
  const MeshQuality mq = mesh_quality(mesh, std::vector<Sym2>(5, Sym2::identity()));
  CHECK(mq.sigma == doctest::Approx(2.0).epsilon(1e-14));
  CHECK(mq.rho == doctest::Approx(4.0).epsilon(1e-14));
  CHECK(mq.S == doctest::Approx(1.0).epsilon(1e-14));
  CHECK_THROWS_AS(summarize(TriangleQuality{}), std::invalid_argument);
}

namespace {

// A layer of thickness 0.01 across x = 0.5 and a metric that asks for edges s(x) across it
// (0.002 at the layer, growing by 0.3 |x - 0.5| away from it, at most 0.05) and 0.05 along it.
double layer_spacing(double x) { return std::min(0.05, 0.002 + 0.3 * std::max(0.0, std::fabs(x - 0.5) - 0.02)); }

// The tensor grid of [0,1]^2 with y-spacing 0.05 and x-spacing s(x) (graded) or 0.05
// (uniform: the layer's metric is missed, a "hole"), rectangles cut into two right triangles.
TriangleMesh layer_grid(bool graded) {
  std::vector<double> xs = {0};
  while (xs.back() < 1 - 1e-9) {
    const double dx = graded ? layer_spacing(xs.back() + 0.5 * layer_spacing(xs.back())) : 0.05;
    xs.push_back(std::min(1.0, xs.back() + dx));
  }
  if (1 - xs[xs.size() - 2] < 0.5 * layer_spacing(1)) xs.erase(xs.end() - 2);  // no sliver column at x = 1
  const int nx = static_cast<int>(xs.size()) - 1, ny = 20;
  TriangleMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (double x : xs) mesh.vertices.push_back({x, j / 20.0});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      mesh.triangles.push_back({v, v + 1, v + nx + 2});
      mesh.triangles.push_back({v, v + nx + 2, v + nx + 1});
    }
  mesh.orient();
  return mesh;
}

}  // namespace

TEST_CASE("realisation: a mesh that misses a layer's metric is found by its error share") {
  const auto f = parse_expression("tanh((x - 0.5)/0.01)");
  for (const bool graded : {true, false}) {
    const TriangleMesh mesh = layer_grid(graded);
    std::vector<Sym2> h;
    for (const Vec2& v : mesh.vertices) h.push_back({1 / std::pow(layer_spacing(v.x), 2), 0, 1 / 0.0025});
    const TriangleQuality q = triangle_quality(mesh, h);
    const EdgeTable edges = build_edges(mesh);
    std::vector<double> w = interpolation_error(mesh, edges, *f, 1, Norm::Lp, 2).per_triangle;
    for (double& e : w) e *= e;  // error^p, p = 2
    const Realisation r = realisation(q.rho, w, 20);
    CAPTURE(graded);
    if (graded) {  // right triangles of legs about 1 x 1 in the metric: rho about 4
      CHECK(r.worst_rho < 6);
      CHECK(r.unrealised == 0);
      CHECK(r.share == 0);
    } else {  // the two columns at the layer (80 of 400 triangles) are up to 25 times too wide
      CHECK(r.worst_rho > 30);
      CHECK(r.unrealised == 80);
      CHECK(r.share > 0.99);
    }
  }
  // weights, and bad input
  const std::vector<double> rho = {3, 30, 4};
  CHECK(realisation(rho, std::vector<double>(3, 0.0), 20).share == 0);
  CHECK(realisation(rho, std::vector<double>{1, 2, 1}, 20).share == doctest::Approx(0.5));
  CHECK(realisation(rho, std::vector<double>{1, 2, 1}, 20).unrealised == 1);
  CHECK_THROWS_AS(realisation(rho, std::vector<double>{1, 2}, 20), std::invalid_argument);
  CHECK_THROWS_AS(realisation(rho, std::vector<double>{1, -2, 1}, 20), std::invalid_argument);
  CHECK_THROWS_AS(realisation(rho, std::vector<double>{1, NAN, 1}, 20), std::invalid_argument);
  CHECK_THROWS_AS(realisation(rho, std::vector<double>{1, 2, 1}, 0), std::invalid_argument);
}

TEST_CASE("quality: bad input throws") {
  TriangleMesh mesh = structured_rectangle(0, 1, 0, 1, 2, 2);
  std::vector<Sym2> m(mesh.num_vertices(), Sym2::identity());
  CHECK_NOTHROW(mesh_quality(mesh, m));
  CHECK_THROWS_AS(mesh_quality(mesh, std::vector<Sym2>(3, Sym2::identity())), std::invalid_argument);
  m[4] = Sym2{1, 0, -1};
  CHECK_THROWS_AS(triangle_quality(mesh, m), std::invalid_argument);
  m[4] = Sym2{1, 0, NAN};
  CHECK_THROWS_AS(mesh_quality(mesh, m), std::invalid_argument);
  m[4] = Sym2::identity();
  const EdgeTable edges = build_edges(mesh);
  CHECK_THROWS_AS(metric_edge_lengths(mesh, edges, std::vector<Sym2>(2)), std::invalid_argument);
  mesh.vertices[4] = mesh.vertices[0];  // flat triangles
  CHECK_THROWS_AS(mesh_quality(mesh, m), std::invalid_argument);
}
