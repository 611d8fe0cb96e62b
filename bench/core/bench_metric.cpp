// Throughput of the metric generators on 10^6 random derivative tuples (one core).
// Usage: bench_metric [count]   (build with CMAKE_BUILD_TYPE=Release)
// Times are this thread's CPU time (best of 3), so a loaded machine does not skew them much.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "anisometric/metric_field.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/reference_function.hpp"
#include "anisometric/shape_matrix.hpp"
#include "bench_timing.hpp"

using namespace anisometric;

namespace {

template <class F>
double time_per_call(std::size_t n, F&& f) {
  return n / bench::best_cpu_seconds(3, f) / 1e6;  // million per second, best of 3 runs
}

// The plugin's call on square(s, s) of [-1, 1]^2 (s^2 ~ n): the reference function's exact
// derivatives, the plugin's defaults (target 20000, hmin 1e-6 diam, hmax 1, the diameter
// constraint of 4 edges of the uniform mesh, alpha 1000 for L2-P2).
void plugin_settings(std::size_t n) {
  const int side = static_cast<int>(std::sqrt(static_cast<double>(n)));
  const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, side, side);
  fmt::print("build_metric_field, the plugin's defaults, reference function, {} vertices\n", mesh.num_vertices());
  volatile double sink = 0;
  for (int degree : {1, 2})
    for (Norm norm : {Norm::Lp, Norm::W1p}) {
      const DerivativeField field = sample_derivatives(mesh, *thesis_reference_function(), degree + 1);
      MetricOptions opt;
      opt.spec = {norm, 2, degree, degree == 2 && norm == Norm::Lp ? 1000.0 : 0.0};
      opt.target_triangles = 20000;
      opt.hmin = 1e-6 * std::sqrt(8.0);
      opt.hmax = 1;
      opt.max_diameter = diameter_bound(4, 4, opt.target_triangles);
      const double rate = time_per_call(mesh.num_vertices(), [&] { sink = sink + build_metric_field(mesh, field, opt).scale; });
      fmt::print("{:<36} {:>14.2f}\n", fmt::format("  {}-P{}", norm_name(norm, 2), degree), rate);
    }
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  std::vector<double> d2(3 * n), d3(4 * n);
  for (double& v : d2) v = normal(rng);
  for (double& v : d3) v = normal(rng);
  volatile double sink = 0;

  struct Row {
    std::string name;
    std::function<void()> run;
  };
  std::vector<Row> rows;
  auto add_generator = [&](std::string name, std::function<Sym2(std::size_t)> g) {
    rows.push_back({std::move(name), [&, g] {
                      double s = 0;
                      for (std::size_t i = 0; i < n; ++i) s += g(i).a;
                      sink = sink + s;
                    }});
  };
  auto q = [&](std::size_t i) { return Quadratic::from_derivatives(d2[3 * i], d2[3 * i + 1], d2[3 * i + 2]); };
  auto c = [&](std::size_t i) {
    return Cubic::from_derivatives(d3[4 * i], d3[4 * i + 1], d3[4 * i + 2], d3[4 * i + 3]);
  };
  add_generator("L2-P1 |[pi]|", [&](std::size_t i) { return shape_lp_p1(q(i)); });
  add_generator("L2-P1 floor (family2)", [&](std::size_t i) { return shape_lp_p1(q(i), 0.5); });
  add_generator("H1-P1 4[pi]^2", [&](std::size_t i) { return shape_w1p_p1(q(i)); });
  add_generator("H1-P1 M^(100)", [&](std::size_t i) { return cap_anisotropy(shape_w1p_p1(q(i)), 100); });
  add_generator("L2-P2 h_pi", [&](std::size_t i) { return shape_lp_p2(c(i)); });
  add_generator("L2-P2 h_{pi,alpha} (alpha=0.5)", [&](std::size_t i) { return shape_lp_p2(c(i), 0.5); });
  add_generator("H1-P2 M_3", [&](std::size_t i) { return shape_w1p_p2(c(i)); });
  add_generator("H1-P2 M_3^(100)", [&](std::size_t i) { return cap_anisotropy(shape_w1p_p2(c(i)), 100); });
  for (int degree : {1, 2})
    for (Norm norm : {Norm::Lp, Norm::W1p}) {
      const MetricSpec spec{norm, 2, degree, 100};
      const std::vector<double>& d = degree == 1 ? d2 : d3;
      const std::size_t stride = degree == 1 ? 3 : 4;
      add_generator(fmt::format("shape_matrix {}-P{} alpha=100", norm_name(norm, 2), degree), [&, spec, stride](std::size_t i) {
        return shape_matrix(spec, std::span<const double>(d.data() + stride * i, stride));
      });
    }

  fmt::print("{:<36} {:>14}\n", "generator (10^6 random tuples)", "M vertices/s");
  for (const Row& row : rows) fmt::print("{:<36} {:>14.2f}\n", row.name, time_per_call(n, row.run));

  // Whole metric field with scaling to a target on a mesh of ~n vertices.
  const int side = static_cast<int>(std::sqrt(static_cast<double>(n)));
  const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, side - 1, side - 1);
  for (int degree : {1, 2})
    for (Norm norm : {Norm::Lp, Norm::W1p}) {
      DerivativeField field;
      field.order = degree + 1;
      const std::vector<double>& d = degree == 1 ? d2 : d3;
      field.values.assign(d.begin(), d.begin() + static_cast<long>(mesh.num_vertices() * (degree + 2)));
      MetricOptions opt;
      opt.spec = {norm, 2, degree, 100};
      opt.target_triangles = 20000;
      opt.hmin = 1e-4;
      opt.hmax = 0.5;
      const double rate = time_per_call(mesh.num_vertices(), [&] { sink = sink + build_metric_field(mesh, field, opt).scale; });
      fmt::print("{:<36} {:>14.2f}\n", fmt::format("build_metric_field {}-P{} (scaled)", norm_name(norm, 2), degree), rate);
    }
  plugin_settings(n);
  return 0;
}
