// Error-driven swaps and moves: the triangle count is kept, the mesh stays valid, the own
// error never increases.
#include <doctest/doctest.h>

#include "anisometric/adapt/edge_optimizer.hpp"
#include "anisometric/adapt/test_case.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/jet.hpp"

using namespace anisometric;

TEST_CASE("edge swaps align a structured mesh with an anisotropic quadratic") {
  // f = (x -+ y)^2: the P1 error is smallest with the diagonals along the valley. The
  // structured mesh has one diagonal direction, so for one of the two functions every
  // interior diagonal must be swapped, and the other must be left alone.
  std::size_t total_swaps = 0;
  for (double s : {1.0, -1.0}) {
    auto f = make_analytic([s](auto x, auto y) { return (x - s * y) * (x - s * y); });
    TriangleMesh m = structured_rectangle(0, 1, 0, 1, 6, 6);
    const double before = interpolation_error(m, build_edges(m), *f, 1, ErrorNorm::Lp, 2).total;
    const EdgeSwapReport r = optimize_edges(m, *f, EdgeSwapOptions{});
    const double after = interpolation_error(m, build_edges(m), *f, 1, ErrorNorm::Lp, 2).total;
    MESSAGE("s = " << s << ": L2 error " << before << " -> " << after << ", " << r.swaps << " swaps");
    CHECK(m.num_triangles() == 72);
    CHECK_NOTHROW(m.validate());
    for (std::size_t t = 0; t < m.num_triangles(); ++t) CHECK(m.signed_area(t) > 0);
    CHECK(after <= before * (1 + 1e-12));
    if (r.swaps > 0) {
      CHECK(r.swaps == 36);  // every diagonal of the 6 x 6 squares
      CHECK(after < 0.8 * before);
    }
    total_swaps += r.swaps;
  }
  CHECK(total_swaps > 0);
}

TEST_CASE("swaps and moves lower the H1 error of the reference function") {
  const auto f = reference_function();
  TriangleMesh m = structured_rectangle(-1, 1, -1, 1, 12, 12);
  const double before = interpolation_errors(m, *f).H1_P1;
  EdgeSwapOptions o;
  o.gradient = true;
  const MeshOptimizationReport r = optimize_mesh(m, *f, o);
  const double after = interpolation_errors(m, *f).H1_P1;
  MESSAGE("H1-P1 " << before << " -> " << after << " (" << r.swaps << " swaps, " << r.moves << " moves)");
  CHECK(after < 0.95 * before);
  CHECK(m.num_triangles() == 288);
  CHECK_NOTHROW(m.validate());
  double area = 0;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) area += m.area(t);
  CHECK(area == doctest::Approx(4).epsilon(1e-12));
}
