// Cost of the metric regularisation : regularise_metric on the first-pass
// background of `anisometric adapt --case reference --norm H1 --degree 1 --alpha 100
// --target N` (the auto grid, 400x400 at 200k), with the default quasi-acute bound
// (lipschitz 0.5), rescaled to N. Prints the median CPU time of the repeats, the work
// counters, the final bound violation and the predicted count. Times are this thread's CPU
// time, so a loaded machine does not skew them much.
//
// Usage: bench_regularisation [--lipschitz L] [--grading G] [--repeats R] [--grid n]
//                             [--save FILE] [--compare FILE] [N]   (default N 200000)
// --save writes the regularised field, --compare reports how far this build's result is
// from a saved one (per vertex |log| of the size ratio, det^(1/4), and of the eigenvalues').
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "anisometric/jet.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/regularisation.hpp"
#include "bench_timing.hpp"

using namespace anisometric;

namespace {

// The metrics against a saved run: per vertex the log-distance d_x (how far in relative
// size/shape) and the size ratio; 1 when the file cannot be read.
int compare_with(const std::vector<Sym2>& h, const std::string& compare) {
  std::vector<Sym2> ref(h.size());
  std::ifstream in(compare, std::ios::binary);
  in.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * sizeof(Sym2)));
  if (!in) {
    std::fprintf(stderr, "cannot read %zu metrics from %s\n", ref.size(), compare.c_str());
    return 1;
  }
  std::vector<double> dx(h.size()), ratio(h.size());
  for (std::size_t v = 0; v < h.size(); ++v) {
    const Eigen2 p = eigen(h[v]), q = eigen(ref[v]);
    dx[v] = std::fabs(0.25 * std::log(h[v].det() / ref[v].det()));
    ratio[v] = std::fmax(std::fabs(std::log(p.l1 / q.l1)), std::fabs(std::log(p.l2 / q.l2))) / 2;
  }
  std::sort(dx.begin(), dx.end());
  std::sort(ratio.begin(), ratio.end());
  auto q = [](const std::vector<double>& x, double f) { return x[std::min(x.size() - 1, static_cast<std::size_t>(f * x.size()))]; };
  std::printf("vs %s: |log size ratio| (det^1/4) median %.2e p99 %.2e max %.2e; "
              "|log eigen-size ratio| median %.2e p99 %.2e max %.2e\n",
              compare.c_str(), q(dx, 0.5), q(dx, 0.99), dx.back(), q(ratio, 0.5), q(ratio, 0.99), ratio.back());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  double target = 200000, lipschitz = 0.5, grading = 0;
  int repeats = 5, grid = 0;
  std::string save, compare;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--lipschitz" && i + 1 < argc) lipschitz = std::atof(argv[++i]);
    else if (a == "--grading" && i + 1 < argc) grading = std::atof(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (a == "--grid" && i + 1 < argc) grid = std::atoi(argv[++i]);
    else if (a == "--save" && i + 1 < argc) save = argv[++i];
    else if (a == "--compare" && i + 1 < argc) compare = argv[++i];
    else target = std::atof(argv[i]);
  }
  // the adaptation loop's first background (initial_background) on [-1,1]^2
  const int n = grid > 0 ? grid : std::clamp(static_cast<int>(std::lround(2.5 * std::sqrt(target))), 60, 400);
  const double e = 1e-9 * 2;
  const TriangleMesh mesh = structured_rectangle(-1 - e, 1 + e, -1 - e, 1 + e, n, n);
  const auto f = make_analytic([](auto x, auto y) {
    using std::sin, std::tanh;
    return tanh((2.0 * x - sin(5.0 * y)) / 0.1) + x * x * x + x * y * y;
  });
  MetricOptions mo;
  mo.spec.norm = Norm::W1p;
  mo.spec.p = 2;
  mo.spec.degree = 1;
  mo.spec.alpha = 100;
  mo.target_triangles = target;
  mo.hmin = 1e-6;
  mo.hmax = 2;
  const MetricFieldResult field = build_metric_field(mesh, sample_derivatives(mesh, *f, 2), mo);

  RegularisationOptions ro;
  ro.grading = grading;
  ro.lipschitz = lipschitz;
  std::vector<double> seconds;
  std::vector<Sym2> h;
  RegularisationReport rep;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    h = field.metric;
    const double t0 = bench::thread_cpu_seconds();
    rep = regularise_metric(mesh, h, ro, {target, mo.hmin, mo.hmax});
    seconds.push_back(bench::thread_cpu_seconds() - t0);
  }
  std::sort(seconds.begin(), seconds.end());
  const EdgeTable edges = build_edges(mesh);
  double sum_log_det = 0;
  for (const Sym2& m : h) sum_log_det += std::log(m.det());
  std::printf("%dx%d grid (%zu vertices), target %.0f, lipschitz %g, grading %g\n", n, n, mesh.num_vertices(), target,
              lipschitz, grading);
  std::printf("regularise: median CPU %.3f s (min %.3f, max %.3f, %d repeats), %d rounds, %d sweeps, %zu updates%s\n",
              seconds[seconds.size() / 2], seconds.front(), seconds.back(), repeats, rep.evaluations, rep.sweeps, rep.updates,
              rep.converged ? "" : " (not converged)");
  std::printf("predicted count %.1f, size violation %.6f, grading violation %.6f, mean log det %.6f\n",
              predicted_triangle_count(mesh, h), lipschitz > 0 ? size_variation_violation(mesh, edges, h, lipschitz) : 0.0,
              grading > 0 ? grading_violation(mesh, edges, h, grading) : 0.0, sum_log_det / h.size());
  if (!save.empty()) {
    std::ofstream out(save, std::ios::binary);
    out.write(reinterpret_cast<const char*>(h.data()), static_cast<std::streamsize>(h.size() * sizeof(Sym2)));
  }
  if (!compare.empty()) return compare_with(h, compare);
  return 0;
}
