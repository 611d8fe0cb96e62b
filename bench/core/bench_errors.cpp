// Timing and quadrature accuracy of the interpolation-error measures.
//   bench_errors              timings of interpolation_errors() (4 errors, p = 2, s = 4) at
//                             ~2k / 20k / 200k triangles, for a sharp-layer function and a
//                             cheap polynomial (the latter measures the library's own cost)
//   bench_errors --accuracy   relative change of the four errors with the subdivision s
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "anisometric/interpolation_error.hpp"

using namespace anisometric;

namespace {

// f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2, the reference function of the error tables.
class Layer final : public SmoothFunction {
 public:
  Taylor3 taylor(double x, double y, int order) const override {
    const double th = std::tanh((2 * x - std::sin(5 * y)) / 0.1);
    Taylor3 t;
    t.f = th + x * x * x + x * y * y;
    if (order >= 1) {
      const double s2 = 1 - th * th;
      t.d1 = {20 * s2 + 3 * x * x + y * y, -50 * std::cos(5 * y) * s2 + 2 * x * y};
    }
    return t;
  }
};

class Cubic final : public SmoothFunction {
 public:
  Taylor3 taylor(double x, double y, int order) const override {
    Taylor3 t;
    t.f = x * x * x + x * y * y;
    if (order >= 1) t.d1 = {3 * x * x + y * y, 2 * x * y};
    return t;
  }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const Layer layer;
  if (argc > 1 && std::strcmp(argv[1], "--accuracy") == 0) {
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
    }
    return 0;
  }
  const Cubic cubic;
  std::printf("interpolation_errors (L2/H1 x P1/P2, p = 2, s = 4, degree 6: 192 points per triangle)\n");
  std::printf("%10s %12s %12s %16s\n", "triangles", "layer [s]", "cubic [s]", "layer ns/point");
  for (int n : {32, 100, 316}) {
    const TriangleMesh mesh = structured_rectangle(-1, 1, -1, 1, n, n);
    double tl = 1e300, tc = 1e300;
    const int reps = n < 300 ? 5 : 2;
    for (int r = 0; r < reps; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      const InterpolationErrors e = interpolation_errors(mesh, layer);
      tl = std::fmin(tl, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      const InterpolationErrors c = interpolation_errors(mesh, cubic);
      tc = std::fmin(tc, seconds_since(t0));
      if (!(e.L2_P1 > 0) || !(c.L2_P1 > 0)) return 1;  // keep the results alive
    }
    std::printf("%10zu %12.4f %12.4f %16.1f\n", mesh.num_triangles(), tl, tc,
                1e9 * tl / (192.0 * mesh.num_triangles()));
  }
  return 0;
}
