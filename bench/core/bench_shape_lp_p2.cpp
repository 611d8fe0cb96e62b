// Throughput of the L^p P2 shape matrices (shape_lp_p2.cpp) on one core.
// Usage: bench_shape_lp_p2 [n]   (default n = 2000000 evaluations per case)
// Times are thread CPU time (CLOCK_THREAD_CPUTIME_ID), so a loaded machine does not inflate them.
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "anisometric/detail/cubic_shape.hpp"
#include "anisometric/shape_matrix.hpp"

using namespace anisometric;

static double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 2000000;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3), L(-4, 1);
  std::vector<Cubic> pis(n);
  std::vector<double> alphas(n);
  for (int i = 0; i < n; ++i) {
    pis[i] = {U(rng), U(rng), U(rng), U(rng)};
    alphas[i] = largest_inscribed_disc(pis[i]) * std::pow(10.0, L(rng));  // alpha / mu in [1e-4, 10]
  }
  auto run = [&](const char* name, auto&& f) {
    double sink = 0;
    const double t0 = cpu_now();
    for (int i = 0; i < n; ++i) sink += f(i);
    const double dt = cpu_now() - t0;
    std::printf("%-44s %8.3f M evals/s  (%.1f ns/eval)  [checksum %.6g]\n", name, n / dt * 1e-6, dt / n * 1e9, sink);
  };
  run("shape_lp_p2(pi) unconstrained", [&](int i) { return shape_lp_p2(pis[i]).trace(); });
  run("shape_lp_p2(pi, alpha), alpha/mu in [1e-4,10]", [&](int i) { return shape_lp_p2(pis[i], alphas[i]).trace(); });
  // regime census and per-regime throughput
  int count[5] = {0, 0, 0, 0, 0};
  std::vector<int> reg(n);
  for (int i = 0; i < n; ++i) ++count[reg[i] = detail::shape_lp_p2_detail(pis[i], alphas[i]).regime];
  std::printf("regimes: 1: %d  2: %d  3: %d  4: %d\n", count[1], count[2], count[3], count[4]);
  for (int r = 2; r <= 4; ++r) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (reg[i] == r) idx.push_back(i);
    if (idx.empty()) continue;
    double sink = 0;
    const int m = int(idx.size());
    const double t0 = cpu_now();
    for (int k = 0; k < n; ++k) sink += shape_lp_p2(pis[idx[k % m]], alphas[idx[k % m]]).trace();
    const double dt = cpu_now() - t0;
    std::printf("  regime %d only                              %8.3f M evals/s  (%.1f ns/eval)  [checksum %.6g]\n", r, n / dt * 1e-6, dt / n * 1e9, sink);
  }
  // regime 3 split by sign of disc (disc > 0 solves three quartics)
  for (int sgn : {1, -1}) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (reg[i] == 3 && pis[i].disc() * sgn > 0) idx.push_back(i);
    if (idx.empty()) continue;
    double sink = 0;
    const int m = int(idx.size());
    const double t0 = cpu_now();
    for (int k = 0; k < n; ++k) sink += shape_lp_p2(pis[idx[k % m]], alphas[idx[k % m]]).trace();
    const double dt = cpu_now() - t0;
    std::printf("  regime 3, disc %s 0                          %8.3f M evals/s  (%.1f ns/eval)\n", sgn > 0 ? ">" : "<", n / dt * 1e-6, dt / n * 1e9);
    (void)sink;
  }
  return 0;
}
