// Evidence for the gmsh < 4.9 bug the fix works around (SMetric3::eig() returns transposed eigenvectors): libgmsh's
// own intersection(SMetric3, SMetric3), reached past our interposed definition with
// dlsym(RTLD_NEXT), does not return a rotated metric intersected with a tiny isotropic one.
#include <doctest/doctest.h>
#include <dlfcn.h>
#include <gmsh.h>

#include <cmath>
#include <numbers>

#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/sym2.hpp"

namespace {
// Same layout and copy semantics as gmsh's SMetric3 (lower-triangular 00 10 11 20 21 22).
struct Metric6 {
  double v[6];
  Metric6(const Metric6& m) {
    for (int i = 0; i < 6; ++i) v[i] = m.v[i];
  }
  Metric6(double a, double b, double c, double d, double e, double f) : v{a, b, c, d, e, f} {}
};
using IntersectionFn = Metric6 (*)(const Metric6&, const Metric6&);
}  // namespace

// gmsh >= 4.9: nothing to work around, the test is reported as skipped
TEST_CASE("libgmsh's own SMetric3 intersection scrambles rotated metrics (gmsh < 4.9)" *
          doctest::skip(!anisometric::gmsh_fix::compiled_in())) {
  REQUIRE(anisometric::gmsh_fix::active());
  void* next = dlsym(RTLD_NEXT, "_Z12intersectionRK8SMetric3S1_");
  REQUIRE(next != nullptr);
  const auto gmsh_intersection = reinterpret_cast<IntersectionFn>(next);
  const double th = std::numbers::pi / 6;
  const anisometric::Sym2 m = anisometric::from_eigen(1e4, 25, std::cos(th), std::sin(th));
  const Metric6 tiny(1e-6, 0, 1e-6, 0, 0, 1e-6), rotated(m.a, m.b, m.c, 0, 0, 1);
  const Metric6 r = gmsh_intersection(tiny, rotated);
  const double err = std::fabs(r.v[0] - m.a) + std::fabs(r.v[1] - m.b) + std::fabs(r.v[2] - m.c);
  MESSAGE("libgmsh " << GMSH_API_VERSION << ": intersection gives (" << r.v[0] << ", " << r.v[1] << ", " << r.v[2]
                     << ") for (" << m.a << ", " << m.b << ", " << m.c << ")");
  CHECK(err > 1e-3 * (m.a + m.c));  // the bug: far from the rotated metric
  // ours returns it exactly
  const auto ours = anisometric::gmsh_fix::intersect({1e-6, 0, 1e-6, 0, 0, 1e-6}, {m.a, m.b, m.c, 0, 0, 1});
  CHECK(std::fabs(ours[0] - m.a) + std::fabs(ours[1] - m.b) + std::fabs(ours[2] - m.c) < 1e-8 * (m.a + m.c));
}
