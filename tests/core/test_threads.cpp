// Results do not depend on the number of threads: recovery (P1, P2, P3 data), the whole
// metric field (shapes, scaling to the target), the interpolation errors (fixed and adaptive
// quadrature), the quality measures and the regularisation are bitwise identical for 1, 2
// and 3 threads; a failing triangle is the same one on any thread count.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "anisometric/interpolation_error.hpp"
#include "anisometric/jet.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/quality.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/regularisation.hpp"
#include "recovery_meshes.hpp"

using namespace anisometric;

namespace {

double reference(Vec2 p) { return std::tanh((2 * p.x - std::sin(5 * p.y)) / 0.1) + p.x * p.x * p.x + p.x * p.y * p.y; }

struct Run {
  std::vector<double> p1, p2, p3, prepared;  // prepared: RecoveryOperator
  std::vector<Sym2> metric, constrained, regularised;
  double scale = 0;
  std::vector<double> errors;  // totals then per-triangle values, fixed then adaptive rule
  std::vector<double> quality;  // S(T), rho(T), e_T, then the metric edge lengths
};

// The four errors of the thesis' table, fixed and adaptive composite rules, all in one vector.
std::vector<double> error_bits(const TriangleMesh& mesh, const EdgeTable& edges) {
  const auto f = make_analytic([](auto x, auto y) {
    using std::sin, std::tanh;
    return tanh((2.0 * x - sin(5.0 * y)) / 0.1) + x * x * x + x * y * y;
  });
  const FeFunction p2 = interpolate(mesh, edges, *f, 2);
  const FeFunction p1{1, p2.vertex_values, {}, {}};
  const ErrorRequest req[4] = {{&p1, Norm::Lp}, {&p1, Norm::W1p}, {&p2, Norm::Lp}, {&p2, Norm::W1p}};
  std::vector<double> out;
  QuadratureOptions adaptive;
  adaptive.adaptive_tolerance = 1e-2;
  for (const QuadratureOptions& q : {QuadratureOptions{}, adaptive}) {
    for (const ErrorResult& e : fe_errors(mesh, edges, req, *f, 2.0, q)) {
      out.push_back(e.total);
      out.insert(out.end(), e.per_triangle.begin(), e.per_triangle.end());
    }
    out.push_back(static_cast<double>(last_error_evaluation_count()));
  }
  return out;
}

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
  r.prepared = RecoveryOperator::p2(mesh, edges, 3).apply(vertex, mid).values;
  MetricOptions opt;
  opt.spec.degree = 2;
  opt.target_triangles = 5000;
  opt.hmin = 1e-6;
  opt.hmax = 1;
  const MetricFieldResult field = build_metric_field(mesh, d3, opt);
  r.metric = field.metric;
  r.scale = field.scale;
  opt.max_diameter = 10;  // the diameter constraint's rounds (eq. family2), per vertex
  r.constrained = build_metric_field(mesh, d3, opt).metric;
  r.errors = error_bits(mesh, edges);
  const TriangleQuality q = triangle_quality(mesh, r.metric);
  for (const auto* v : {&q.sliverness, &q.rho, &q.log_size}) r.quality.insert(r.quality.end(), v->begin(), v->end());
  const std::vector<double> lengths = metric_edge_lengths(mesh, edges, r.metric);
  r.quality.insert(r.quality.end(), lengths.begin(), lengths.end());
  r.regularised = r.metric;
  RegularisationOptions reg;
  reg.lipschitz = 0.5;
  reg.grading = 2;
  RescaleTarget count;
  count.triangles = 5000;
  regularise_metric(mesh, r.regularised, reg, count);
  return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) return false;
  return true;
}

// Not finite on x > 0.5: the error measures must name the first such triangle.
class Broken final : public SmoothFunction {
 public:
  Taylor3 taylor(double x, double y, int) const override {
    Taylor3 t;
    t.f = x > 0.5 ? NAN : x * y;
    return t;
  }
};

std::string first_failure(const TriangleMesh& mesh, const EdgeTable& edges) {
  const Broken f;
  FeFunction zero{1, std::vector<double>(mesh.num_vertices(), 0.0), {}, {}};
  try {
    fe_error(mesh, edges, zero, f, Norm::Lp, 2.0);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("threads: recovery, metric field, errors, quality and regularisation are bitwise identical for 1, 2 and 3 threads") {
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
    CHECK(same_bits(one.prepared, many.prepared));
    CHECK(std::memcmp(&one.scale, &many.scale, sizeof(double)) == 0);
    CHECK(same_bits(one.metric, many.metric));
    CHECK(same_bits(one.constrained, many.constrained));
    CHECK(same_bits(one.errors, many.errors));
    CHECK(same_bits(one.quality, many.quality));
    CHECK(same_bits(one.regularised, many.regularised));
  }
  CHECK(one.errors.size() == 2 * (4 * (mesh.num_triangles() + 1) + 1));
  CHECK(one.quality.size() == 3 * mesh.num_triangles() + edges.edges.size());
}

TEST_CASE("threads: a parallel error measure reports the same first failing triangle as one thread") {
  const TriangleMesh mesh = testing::perturbed_rectangle(-1, 1, -1, 1, 60, 60, 0.25, 3u);
  const EdgeTable edges = build_edges(mesh);
  set_thread_count(1);
  const std::string one = first_failure(mesh, edges);
  CHECK(one.find("triangle") != std::string::npos);
  set_thread_count(3);
  CHECK(first_failure(mesh, edges) == one);
  set_thread_count(0);
}

TEST_CASE("threads: thread counts") {
  set_thread_count(0);
  CHECK(thread_count() >= 1);
  CHECK_THROWS_AS(set_thread_count(-1), std::invalid_argument);
}
