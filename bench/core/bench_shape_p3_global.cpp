// Global optimality of the P3 L^p shapes (not a test, not a timing): shape_lp_p3_relative against
// the tests' independent brute-force search (an ellipse admissible on 20000 directions) on the
// reference quartics of tests/core/shape_p3_cases.hpp at ratios >= 1e-4, printing every case
// where ours is more than 1e-6 above it. The search (ray scan, then Newton on the contacts from
// the best three ray points) is local; with several basins (four real roots) it can miss.
// Usage: bench_shape_p3_global [stride]   (every stride-th random quartic; the products of four
// real linear factors and the definite forms always; default 4). Minutes of CPU.
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "../../tests/core/ellipse_brute_force.hpp"
#include "../../tests/core/shape_p3_cases.hpp"
#include "anisometric/shape_matrix.hpp"

using namespace anisometric;

int main(int argc, char** argv) {
  const int stride = argc > 1 ? std::max(1, std::atoi(argv[1])) : 4;
  const auto cases = test::shape_p3_cases();
  int checked = 0, above = 0;
  for (std::size_t i = 0; i < 2500; ++i) {  // random, four real roots, definite
    const auto& c = cases[i];
    if (c.ratio < 1e-4 || (i < 1500 && i % stride != 0)) continue;
    ++checked;
    const detail::EvenForm P = detail::as_form(c.pi);
    const double mu = largest_inscribed_disc(c.pi), ours = shape_lp_p3_relative(c.pi, c.ratio).det();
    const double brute = test::Brute(P, 2, c.ratio * mu, 2000).admissible_minimum(P, 2, mu / c.ratio);
    if (ours > brute * (1 + 1e-6)) {
      ++above;
      std::printf("case %zu ratio %g: det %.12g, brute force %.12g (+%.3g)\n", i, c.ratio, ours, brute, ours / brute - 1);
    }
  }
  std::printf("%d problems checked, %d above the brute force\n", checked, above);
  return 0;
}
