// Timing and quadrature accuracy of the interpolation-error measures.
//   bench_errors              timings of interpolation_errors() (4 errors, p = 2, s = 4) at
//                             ~2k / 20k / 200k triangles, for the reference function (core
//                             reference_function.hpp, automatic differentiation), a cheap
//                             polynomial (the library's own cost) and the same function from
//                             parse_expression
//   bench_errors --accuracy   relative change of the four errors with the subdivision s
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>

#include "anisometric/expression.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/reference_function.hpp"
#include "anisometric/test_functions.hpp"

using namespace anisometric;

namespace {

double cpu_since(std::clock_t c0) { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }

// The P3 path against P2: interpolant (10 nodes per triangle vs 6) and the two errors L2, H1.
int bench_p3(const SmoothFunction& layer) {
  std::printf("\nP3 vs P2 (same meshes, p = 2, s = 4): CPU seconds, min over repetitions\n");
  std::printf("%10s %10s %10s %12s %12s %14s %14s\n", "triangles", "interp P2", "interp P3", "L2+H1 P2", "L2+H1 P3",
              "P3 ns/pt", "P3 L2 error");
  for (int n : {32, 100, 316}) {
    const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, n, n);
    const EdgeTable edges = build_edges(mesh);
    double ti2 = 1e300, ti3 = 1e300, tf2 = 1e300, tf3 = 1e300, l2 = 0;
    for (int r = 0; r < (n < 300 ? 5 : 3); ++r) {
      std::clock_t c0 = std::clock();
      const FeFunction p2 = interpolate(mesh, edges, layer, 2);
      ti2 = std::fmin(ti2, cpu_since(c0));
      c0 = std::clock();
      const FeFunction p3 = interpolate(mesh, edges, layer, 3);
      ti3 = std::fmin(ti3, cpu_since(c0));
      const ErrorRequest q2[2] = {{&p2, Norm::Lp}, {&p2, Norm::W1p}};
      const ErrorRequest q3[2] = {{&p3, Norm::Lp}, {&p3, Norm::W1p}};
      c0 = std::clock();
      const auto e2 = fe_errors(mesh, edges, q2, layer, 2.0);
      tf2 = std::fmin(tf2, cpu_since(c0));
      c0 = std::clock();
      const auto e3 = fe_errors(mesh, edges, q3, layer, 2.0);
      tf3 = std::fmin(tf3, cpu_since(c0));
      l2 = e3[0].total;
      if (!(e3[0].total < e2[0].total) || !std::isfinite(e3[1].total)) return 1;  // P3 must beat P2 here
    }
    std::printf("%10zu %10.4f %10.4f %12.4f %12.4f %14.1f %14.4e\n", mesh.num_triangles(), ti2, ti3, tf2, tf3,
                1e9 * tf3 / (192.0 * mesh.num_triangles()), l2);
  }
  return 0;
}

// Relative change of the four errors with the subdivision s, and the adaptive rule's accuracy.
int accuracy(const SmoothFunction& layer) {
  for (int n : {32, 8}) {
    const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, n, n);
    std::printf("mesh: %zu triangles; f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2, degree-6 rule\n",
                mesh.num_triangles());
    std::printf("%3s %14s %14s %14s %14s\n", "s", "L2_P1", "H1_P1", "L2_P2", "H1_P2");
    InterpolationErrors prev{};
    for (int s : {1, 2, 4, 8, 16, 32}) {
      const InterpolationErrors e = interpolation_errors(mesh, layer, {s});
      std::printf("%3d %14.8e %14.8e %14.8e %14.8e", s, e.L2_P1, e.H1_P1, e.L2_P2, e.H1_P2);
      if (s > 1)
        std::printf("   rel. change from s/2: %.1e %.1e %.1e %.1e", std::fabs(e.L2_P1 / prev.L2_P1 - 1),
                    std::fabs(e.H1_P1 / prev.H1_P1 - 1), std::fabs(e.L2_P2 / prev.L2_P2 - 1),
                    std::fabs(e.H1_P2 / prev.H1_P2 - 1));
      std::printf("\n");
      prev = e;
    }
    const InterpolationErrors ref = interpolation_errors(mesh, layer, {32});
    for (double tol : {1e-2, 1e-3, 1e-4, 1e-6}) {
      QuadratureOptions q;
      q.adaptive_tolerance = tol;
      const InterpolationErrors e = interpolation_errors(mesh, layer, q);
      std::printf("adaptive tol %.0e: %5.1f points/triangle, rel. error vs s=32: %.1e %.1e %.1e %.1e\n", tol,
                  static_cast<double>(last_error_evaluation_count()) / mesh.num_triangles(),
                  std::fabs(e.L2_P1 / ref.L2_P1 - 1), std::fabs(e.H1_P1 / ref.H1_P1 - 1),
                  std::fabs(e.L2_P2 / ref.L2_P2 - 1), std::fabs(e.H1_P2 / ref.H1_P2 - 1));
    }
    const InterpolationErrors s4 = interpolation_errors(mesh, layer);
    std::printf("fixed s=4:       192.0 points/triangle, rel. error vs s=32: %.1e %.1e %.1e %.1e\n",
                std::fabs(s4.L2_P1 / ref.L2_P1 - 1), std::fabs(s4.H1_P1 / ref.H1_P1 - 1),
                std::fabs(s4.L2_P2 / ref.L2_P2 - 1), std::fabs(s4.H1_P2 / ref.H1_P2 - 1));
  }
  return 0;
}

// Timings of interpolation_errors() and its parts at ~2k / 20k / 200k triangles.
int timings(const SmoothFunction& layer) {
  const testing::CubicPolynomial cubic({0, 0, 0, 0, 0, 0, 1, 0, 1, 0});  // x^3 + x y^2
  std::printf("interpolation_errors (L2/H1 x P1/P2, p = 2, s = 4, degree 6: 192 points per triangle)\n"
              "CPU seconds (std::clock, min over repetitions); 'edges' = build_edges, 'interp' = P2 interpolant,\n"
              "'errors' = fe_errors for the 4 errors, 'total' = interpolation_errors() (all of it)\n");
  const auto parsed = parse_expression("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2");
  std::printf("%10s %9s %9s %9s %9s %14s %12s %13s %15s\n", "triangles", "edges", "interp", "errors", "total",
              "errors ns/pt", "cubic total", "parsed total", "adapt-1e-3 tot");
  for (int n : {32, 100, 316}) {
    const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, n, n);
    double te = 1e300, ti = 1e300, tf = 1e300, tl = 1e300, tc = 1e300, tp = 1e300, ta = 1e300;
    const int reps = n < 300 ? 5 : 3;
    for (int r = 0; r < reps; ++r) {
      std::clock_t c0 = std::clock();
      const EdgeTable edges = build_edges(mesh);
      te = std::fmin(te, cpu_since(c0));
      c0 = std::clock();
      const FeFunction p2 = interpolate(mesh, edges, layer, 2);
      ti = std::fmin(ti, cpu_since(c0));
      const FeFunction p1{1, p2.vertex_values, {}, {}};
      const ErrorRequest req[4] = {{&p1, Norm::Lp}, {&p1, Norm::W1p}, {&p2, Norm::Lp}, {&p2, Norm::W1p}};
      c0 = std::clock();
      const auto errs = fe_errors(mesh, edges, req, layer, 2.0);
      tf = std::fmin(tf, cpu_since(c0));
      c0 = std::clock();
      const InterpolationErrors e = interpolation_errors(mesh, layer);
      tl = std::fmin(tl, cpu_since(c0));
      c0 = std::clock();
      const InterpolationErrors c = interpolation_errors(mesh, cubic);
      tc = std::fmin(tc, cpu_since(c0));
      QuadratureOptions q;
      q.adaptive_tolerance = 1e-3;
      c0 = std::clock();
      const InterpolationErrors ea = interpolation_errors(mesh, layer, q);
      ta = std::fmin(ta, cpu_since(c0));
      if (std::fabs(ea.H1_P1 / e.H1_P1 - 1) > 1e-3) return 1;
      if (r < 2) {
        c0 = std::clock();
        const InterpolationErrors pe = interpolation_errors(mesh, *parsed);
        tp = std::fmin(tp, cpu_since(c0));
        if (std::fabs(pe.H1_P2 / e.H1_P2 - 1) > 1e-10) return 1;
      }
      if (!(e.L2_P1 > 0) || !(c.L2_P1 > 0) || errs[0].total != e.L2_P1) return 1;  // keep the results alive
    }
    std::printf("%10zu %9.4f %9.4f %9.4f %9.4f %14.1f %12.4f %13.4f %15.4f\n", mesh.num_triangles(), te, ti, tf, tl,
                1e9 * tf / (192.0 * mesh.num_triangles()), tc, tp, ta);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const SmoothFunction& layer = *thesis_reference_function();  // f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2
  if (argc > 1 && std::strcmp(argv[1], "--accuracy") == 0) return accuracy(layer);
  if (const int status = timings(layer)) return status;
  return bench_p3(layer);
}
