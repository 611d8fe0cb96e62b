// Throughput of the P3 shape matrices (shape_p3.cpp) on one core.
// Usage: bench_shape_p3 [n] [repeats] [family]   (defaults: n = 20000 evaluations, best of 3 runs,
// family "all"; "random", "x4", "x3y" or "x2y2" runs only that family, e.g. for callgrind)
// Times are thread CPU time (CLOCK_THREAD_CPUTIME_ID), best of the repeats. The floors are the
// ones the metric pipeline uses: ratio = 1/alpha^2 for alpha = 10, 100 and 1e6 (alpha = 0).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "anisometric/shape_matrix.hpp"
#include "bench_timing.hpp"

using namespace anisometric;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const std::string family = argc > 3 ? argv[3] : "all";
  const char* names[3] = {"x4", "x3y", "x2y2"};
  int only = -1;  // one degenerate family, or -1: the three in turn
  for (int k = 0; k < 3; ++k)
    if (family == names[k]) only = k;
  if (family != "all" && family != "random" && only < 0) {
    std::fprintf(stderr, "bench_shape_p3: family must be all, random, x4, x3y or x2y2, got %s\n", family.c_str());
    return 2;
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3);
  std::vector<Quartic> pis(n);
  for (int i = 0; i < n; ++i) pis[i] = {U(rng), U(rng), U(rng), U(rng), U(rng)};
  // degenerate family: x^4, x^3 y, x^2 y^2 under random rotations
  std::vector<Quartic> degen(n);
  const Quartic base[3] = {{1, 0, 0, 0, 0}, {0, 0.25, 0, 0, 0}, {0, 0, 1.0 / 6, 0, 0}};
  for (int i = 0; i < n; ++i) degen[i] = base[only >= 0 ? only : i % 3].compose(Mat2::rotation(U(rng)));
  auto run = [&](const char* name, const std::vector<Quartic>& in, double ratio, bool w1p) {
    double sink = 0;
    const double best = bench::best_cpu_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) sink += (w1p ? shape_w1p_p3(in[i], ratio) : shape_lp_p3_relative(in[i], ratio)).trace();
    });
    std::printf("%-44s ratio %-6g %8.4f M evals/s  (%8.1f ns/eval)  [checksum %.6g]\n", name, ratio, n / best * 1e-6,
                best / n * 1e9, sink);
  };
  for (double ratio : {1e-2, 1e-4, 1e-12}) {
    if (only < 0) run("shape_lp_p3_relative, random quartics", pis, ratio, false);
    if (family != "random") run(only < 0 ? "shape_lp_p3_relative, rotated x^4, x^3y, x^2y^2" : "shape_lp_p3_relative, rotated family", degen, ratio, false);
    if (only < 0) run("shape_w1p_p3, random quartics", pis, ratio, true);
  }
  return 0;
}
