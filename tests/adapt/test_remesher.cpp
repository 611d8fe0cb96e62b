// The gmsh BAMG backend: rotated constant metrics (the gmsh < 4.9 bug: SMetric3::eig() returns transposed eigenvectors),
// polygon domains, and error reporting.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "anisometric/adapt/remesh/child_heap.hpp"
#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/quality.hpp"

using namespace anisometric;

namespace {
// Mean direction (in [0, pi)) of the longest edges, by averaging the doubled angles.
double mean_long_edge_angle(const TriangleMesh& m, double* concentration) {
  double c = 0, s = 0;
  for (const auto& t : m.triangles) {
    double best = -1, ang = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = m.vertices[static_cast<std::size_t>(t[k])], q = m.vertices[static_cast<std::size_t>(t[(k + 1) % 3])];
      const double len = std::hypot(q.x - p.x, q.y - p.y);
      if (len > best) best = len, ang = std::atan2(q.y - p.y, q.x - p.x);
    }
    c += std::cos(2 * ang), s += std::sin(2 * ang);
  }
  *concentration = std::hypot(c, s) / static_cast<double>(m.num_triangles());
  double a = 0.5 * std::atan2(s, c);
  if (a < 0) a += std::numbers::pi;
  return a;
}
}  // namespace

TEST_CASE("corrected SMetric3 intersection keeps a rotated metric") {
  const double th = std::numbers::pi / 6;
  const Sym2 m = from_eigen(1e4, 25, std::cos(th), std::sin(th));
  const auto r = gmsh_fix::intersect({1e-6, 0, 1e-6, 0, 0, 1e-6}, {m.a, m.b, m.c, 0, 0, 1});
  CHECK(r[0] == doctest::Approx(m.a).epsilon(1e-10));
  CHECK(r[1] == doctest::Approx(m.b).epsilon(1e-10));
  CHECK(r[2] == doctest::Approx(m.c).epsilon(1e-10));
  CHECK(r[5] == doctest::Approx(1).epsilon(1e-10));
  // symmetric, and the result dominates both
  const auto q = gmsh_fix::intersect({m.a, m.b, m.c, 0, 0, 1}, {400, 0, 400, 0, 0, 1});
  const Sym2 qm{q[0], q[1], q[2]};
  for (double a = 0; a < 3.2; a += 0.1) {
    const double x = std::cos(a), y = std::sin(a);
    CHECK(qm.quad(x, y) >= m.quad(x, y) * (1 - 1e-9));
    CHECK(qm.quad(x, y) >= 400 * (1 - 1e-9));
  }
}

TEST_CASE("gmsh BAMG follows a rotated constant metric (fix of gmsh < 4.9)") {
  if (gmsh_fix::compiled_in()) REQUIRE(gmsh_fix::active());
  const double th = std::numbers::pi / 6;  // large eigenvalue along 30 degrees
  const Sym2 m = from_eigen(1e4, 25, std::cos(th), std::sin(th));
  const TriangleMesh bg = structured_rectangle(0, 1, 0, 1, 8, 8);
  std::vector<Sym2> metric(bg.num_vertices(), m);
  const Domain d = Domain::rectangle(0, 1, 0, 1);
  auto remesher = make_gmsh_bamg_remesher();
  const TriangleMesh out = remesher->remesh(d, bg, metric);
  const double predicted = 4 / std::sqrt(3.0) * std::sqrt(m.det());  // 1155
  MESSAGE("triangles: " << out.num_triangles() << " predicted " << predicted);
  CHECK(out.num_triangles() > 0.8 * predicted);
  CHECK(out.num_triangles() < 1.3 * predicted);
  double conc = 0;
  const double angle = mean_long_edge_angle(out, &conc) * 180 / std::numbers::pi;
  MESSAGE("long-edge direction " << angle << " deg, concentration " << conc);
  CHECK(angle == doctest::Approx(120).epsilon(0.03));  // within ~3.6 degrees
  CHECK(conc > 0.8);
  double area = 0;
  for (std::size_t t = 0; t < out.num_triangles(); ++t) {
    CHECK(out.signed_area(t) > 0);
    area += out.area(t);
  }
  CHECK(area == doctest::Approx(1).epsilon(1e-9));
  // most edges have unit length in the metric
  const EdgeTable edges = build_edges(out);
  int good = 0;
  for (const auto& e : edges.edges) {
    const double l = metric_length(out.vertices[static_cast<std::size_t>(e[0])], out.vertices[static_cast<std::size_t>(e[1])], m);
    good += (l > 0.6 && l < 1.6);
  }
  CHECK(good > 0.8 * static_cast<double>(edges.edges.size()));
}

TEST_CASE("gmsh BAMG meshes an L-shaped polygon with an isotropic metric") {
  const Domain d = Domain::l_shape();
  CHECK(d.area() == doctest::Approx(3));
  const TriangleMesh bg = structured_rectangle(-1, 1, -1, 1, 6, 6);
  std::vector<Sym2> metric(bg.num_vertices(), Sym2::identity(400));  // h = 0.05
  const TriangleMesh out = make_gmsh_bamg_remesher()->remesh(d, bg, metric);
  double area = 0;
  for (std::size_t t = 0; t < out.num_triangles(); ++t) {
    area += out.area(t);
    const Vec2 b = out.barycentre(t);
    CHECK_FALSE((b.x > 0 && b.y > 0));
  }
  CHECK(area == doctest::Approx(3).epsilon(1e-9));
  const double predicted = 4 / std::sqrt(3.0) * 3 * 400;
  CHECK(out.num_triangles() > 0.8 * predicted);
  CHECK(out.num_triangles() < 1.25 * predicted);
}

TEST_CASE("remesher refuses bad metrics and reports gmsh errors") {
  const TriangleMesh bg = structured_rectangle(0, 1, 0, 1, 2, 2);
  std::vector<Sym2> metric(bg.num_vertices(), Sym2::identity(100));
  auto r = make_gmsh_bamg_remesher();
  const Domain d = Domain::rectangle(0, 1, 0, 1);
  CHECK_THROWS_AS(r->remesh(d, bg, std::span<const Sym2>(metric).first(3)), std::invalid_argument);
  metric[2] = {1, 2, 1};
  CHECK_THROWS_AS(r->remesh(d, bg, metric), std::invalid_argument);
}

TEST_CASE("ffbamg backend (cross-check): rotated constant metric, L-shape") {
  if (!ffbamg_available()) return;
  const double th = std::numbers::pi / 6;
  const Sym2 m = from_eigen(1e4, 25, std::cos(th), std::sin(th));
  const TriangleMesh bg = structured_rectangle(0, 1, 0, 1, 16, 16);
  std::vector<Sym2> metric(bg.num_vertices(), m);
  auto ff = make_ffbamg_remesher();
  const TriangleMesh out = ff->remesh(Domain::rectangle(0, 1, 0, 1), bg, metric);
  const double predicted = 4 / std::sqrt(3.0) * std::sqrt(m.det());
  MESSAGE("ffbamg: " << out.num_triangles() << " triangles, predicted " << predicted);
  CHECK(out.num_triangles() > 0.7 * predicted);
  CHECK(out.num_triangles() < 1.4 * predicted);
  double conc = 0;
  CHECK(mean_long_edge_angle(out, &conc) * 180 / std::numbers::pi == doctest::Approx(120).epsilon(0.03));
  // non-conforming background (bounding-box grid of an L-shape): gmsh provides one first
  const TriangleMesh grid = structured_rectangle(-1, 1, -1, 1, 8, 8);
  std::vector<Sym2> iso(grid.num_vertices(), Sym2::identity(400));
  const TriangleMesh l = ff->remesh(Domain::l_shape(), grid, iso);
  double area = 0;
  for (std::size_t t = 0; t < l.num_triangles(); ++t) area += l.area(t);
  CHECK(area == doctest::Approx(3).epsilon(1e-9));
}

// skipped where the child's heap is off (AddressSanitizer keeps its own operator new)
TEST_CASE("gmsh BAMG gives the same mesh twice for the same input, whatever the parent's heap holds" *
          doctest::skip(!child_heap_available())) {
  // a curved layer x = 0.3 sin(3y): strong anisotropy across it, isotropic away from it
  const TriangleMesh bg = structured_rectangle(-1, 1, -1, 1, 40, 40);
  std::vector<Sym2> metric;
  for (const Vec2 p : bg.vertices) {
    const double d = p.x - 0.3 * std::sin(3 * p.y), nx = 1, ny = -0.9 * std::cos(3 * p.y), n = std::hypot(nx, ny);
    metric.push_back(from_eigen(25 + 4e4 / (1 + d * d / 0.0025), 25, nx / n, ny / n));
  }
  const Domain domain = Domain::rectangle(-1, 1, -1, 1);
  auto remesher = make_gmsh_bamg_remesher();
  const TriangleMesh first = remesher->remesh(domain, bg, metric);
  // the parent's heap changed between the calls: live blocks of many sizes, freed ones between
  std::vector<std::string> clutter;
  for (int i = 0; i < 4000; ++i) clutter.emplace_back(static_cast<std::size_t>(17 + (i * 37) % 1500), 'x');
  for (std::size_t i = 0; i < clutter.size(); i += 2) std::string().swap(clutter[i]);
  const TriangleMesh second = remesher->remesh(domain, bg, metric);
  MESSAGE("triangles: " << first.num_triangles() << " and " << second.num_triangles());
  CHECK(first.num_triangles() > 500);
  REQUIRE(first.num_vertices() == second.num_vertices());
  REQUIRE(first.num_triangles() == second.num_triangles());
  bool same_vertices = true;
  for (std::size_t i = 0; i < first.num_vertices(); ++i)
    same_vertices = same_vertices && first.vertices[i].x == second.vertices[i].x && first.vertices[i].y == second.vertices[i].y;
  CHECK(same_vertices);
  CHECK(first.triangles == second.triangles);
}
