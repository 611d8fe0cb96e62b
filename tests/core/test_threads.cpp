// Results do not depend on the number of threads: recovery (P1, P2, P3 data) and the whole
// metric field (shapes, scaling to the target) are bitwise identical for 1, 2 and 3 threads.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "anisometric/metric_field.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/recovery.hpp"
#include "recovery_meshes.hpp"

using namespace anisometric;

namespace {

double reference(Vec2 p) { return std::tanh((2 * p.x - std::sin(5 * p.y)) / 0.1) + p.x * p.x * p.x + p.x * p.y * p.y; }

struct Run {
  std::vector<double> p1, p2, p3;
  std::vector<Sym2> metric;
  double scale = 0;
};

Run run_all(const TriangleMesh& mesh, const EdgeTable& edges) {
  std::vector<double> vertex, mid, thirds, centres;
  for (const Vec2& p : mesh.vertices) vertex.push_back(reference(p));
  for (const auto& e : edges.edges) {
    const Vec2 a = mesh.vertices[e[0]], b = mesh.vertices[e[1]];
    mid.push_back(reference({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}));
    thirds.push_back(reference({(2 * a.x + b.x) / 3, (2 * a.y + b.y) / 3}));
    thirds.push_back(reference({(a.x + 2 * b.x) / 3, (a.y + 2 * b.y) / 3}));
  }
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) centres.push_back(reference(mesh.barycentre(t)));
  Run r;
  r.p1 = recover_derivatives_p1(mesh, vertex, 2).values;
  const DerivativeField d3 = recover_derivatives_p2(mesh, edges, vertex, mid, 3);
  r.p2 = d3.values;
  r.p3 = recover_derivatives_p3(mesh, edges, vertex, thirds, centres, 4).values;
  MetricOptions opt;
  opt.spec.degree = 2;
  opt.target_triangles = 5000;
  opt.hmin = 1e-6;
  opt.hmax = 1;
  const MetricFieldResult field = build_metric_field(mesh, d3, opt);
  r.metric = field.metric;
  r.scale = field.scale;
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
  return true;
}

}  // namespace

TEST_CASE("threads: recovery and metric field are bitwise identical for 1, 2 and 3 threads") {
  // > 4096 vertices so that several chunks exist
  const TriangleMesh mesh = testing::perturbed_rectangle(-1, 1, -1, 1, 90, 80, 0.25, 7u);
  const EdgeTable edges = build_edges(mesh);
  set_thread_count(1);
  const Run one = run_all(mesh, edges);
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    set_thread_count(threads);
    const Run many = run_all(mesh, edges);
    CHECK(same_bits(one.p1, many.p1));
    CHECK(same_bits(one.p2, many.p2));
    CHECK(same_bits(one.p3, many.p3));
    CHECK(std::memcmp(&one.scale, &many.scale, sizeof(double)) == 0);
    REQUIRE(one.metric.size() == many.metric.size());
    bool same = true;
    for (std::size_t v = 0; v < one.metric.size(); ++v)
      same = same && std::memcmp(&one.metric[v], &many.metric[v], sizeof(Sym2)) == 0;
    CHECK(same);
  }
  set_thread_count(0);
  CHECK(thread_count() >= 1);
  CHECK_THROWS_AS(set_thread_count(-1), std::invalid_argument);
}
