// Throughput of the L^p P2 shape matrices (shape_lp_p2.cpp) on one core.
// Usage: bench_shape_lp_p2 [n] [repeats]   (defaults: n = 1000000 evaluations, best of 5 runs)
// Times are thread CPU time (CLOCK_THREAD_CPUTIME_ID), best of the repeats, so that a loaded
// machine inflates them as little as possible.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

#include "anisometric/detail/cubic_shape.hpp"
#include "anisometric/shape_matrix.hpp"
#include "bench_timing.hpp"

using namespace anisometric;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1000000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3), L(-4, 1);
  std::vector<Cubic> pis(n);
  std::vector<double> alphas(n);
  for (int i = 0; i < n; ++i) {
    pis[i] = {U(rng), U(rng), U(rng), U(rng)};
    alphas[i] = largest_inscribed_disc(pis[i]) * std::pow(10.0, L(rng));  // alpha / mu in [1e-4, 10]
  }
  std::vector<int> reg(n);
  int count[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < n; ++i) ++count[reg[i] = detail::shape_lp_p2_detail(pis[i], alphas[i]).regime];
  std::printf("random cubics, coefficients U(-3,3); alpha = mu_pi 10^U(-4,1); regimes 1: %d  2: %d  3: %d  4: %d\n",
              count[1], count[2], count[3], count[4]);
  auto run = [&](const char* name, const std::vector<int>& idx, bool constrained) {
    if (idx.empty()) return;
    const int m = int(idx.size());
    double sink = 0;
    const double best = bench::best_cpu_seconds(repeats, [&] {
      for (int k = 0; k < n; ++k) {
        const int i = idx[k % m];
        sink += constrained ? shape_lp_p2(pis[i], alphas[i]).trace() : shape_lp_p2(pis[i]).trace();
      }
    });
    std::printf("%-46s %7.3f M evals/s  (%6.1f ns/eval)  [checksum %.6g]\n", name, n / best * 1e-6, best / n * 1e9, sink);
  };
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  run("shape_lp_p2(pi), unconstrained", all, false);
  run("shape_lp_p2(pi, alpha), mixed", all, true);
  for (int r = 1; r <= 4; ++r) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (reg[i] == r) idx.push_back(i);
    char name[64];
    std::snprintf(name, sizeof name, "shape_lp_p2(pi, alpha), regime %d only", r);
    run(name, idx, true);
  }
  for (int sgn : {1, -1}) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (reg[i] == 3 && pis[i].disc() * sgn > 0) idx.push_back(i);
    run(sgn > 0 ? "shape_lp_p2(pi, alpha), regime 3, disc > 0" : "shape_lp_p2(pi, alpha), regime 3, disc < 0", idx, true);
  }
  return 0;
}
