// Local refinement around vertices (refine_stars) and the isolated density peaks that call for
// it (isolated_peaks, limit_isolated_peaks): conformity, area, the star halved, the peak rule.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/regularisation.hpp"
#include "anisometric/uniform_refinement.hpp"

using namespace anisometric;

namespace {

double total_area(const TriangleMesh& m) {
  double a = 0;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) a += m.area(t);
  return a;
}

// Every edge is shared by at most two triangles, with opposite orientations (conforming and
// consistently oriented), and the boundary is as long as the unit square's.
void check_conforming(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]}];
  double boundary = 0;
  for (const auto& [e, n] : directed) {
    CHECK(n == 1);
    if (!directed.count({e.second, e.first}))
      boundary += std::hypot(m.vertices[e.first].x - m.vertices[e.second].x, m.vertices[e.first].y - m.vertices[e.second].y);
  }
  CHECK(boundary == doctest::Approx(4));
  for (std::size_t t = 0; t < m.num_triangles(); ++t) CHECK(m.area(t) > 0);
}

}  // namespace

TEST_CASE("refine_stars: conforming, area kept, the star of each centre halved, repeatable") {
  TriangleMesh m = structured_rectangle(0, 1, 0, 1, 4, 4);
  const int corner = 0, inner = 12;  // (0,0) and (0.5,0.5): not neighbours
  REQUIRE(m.vertices[corner].x == 0);
  REQUIRE(m.vertices[inner].x == doctest::Approx(0.5));
  const std::vector<int> centres{corner, inner};
  for (int level = 1; level <= 6; ++level) {
    m = refine_stars(m, centres);
    check_conforming(m);
    CHECK(total_area(m) == doctest::Approx(1).epsilon(1e-12));
  }
  // after 6 levels the nearest neighbour of (0.5, 0.5) is at 0.25 / 2^6 (the grid's edge halved 6 times)
  double nearest = 1;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[static_cast<std::size_t>(k)] == inner) {
        const Vec2 p = m.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>((k + 1) % 3)])];
        nearest = std::fmin(nearest, std::hypot(p.x - 0.5, p.y - 0.5));
      }
  CHECK(nearest == doctest::Approx(0.25 / 64));
  const std::vector<int> neighbours{0, 1};  // (0,0) and (0.25,0) share an edge
  CHECK_THROWS_AS(refine_stars(structured_rectangle(0, 1, 0, 1, 4, 4), neighbours), std::invalid_argument);
}

TEST_CASE("isolated peaks: a vertex above ratio x every neighbour's density, limited to exactly that bound") {
  const TriangleMesh m = structured_rectangle(0, 1, 0, 1, 4, 4);
  const EdgeTable edges = build_edges(m);
  std::vector<Sym2> metric(m.num_vertices(), Sym2{1, 0, 1});
  metric[12] = Sym2{100, 0, 400};   // density 200: a peak for ratio 4
  metric[3] = Sym2{4, 0, 1};        // density 2: below 4 x its neighbours
  std::vector<double> density(m.num_vertices());
  for (std::size_t v = 0; v < density.size(); ++v) density[v] = std::sqrt(metric[v].det());
  CHECK(isolated_peaks(edges, density, 4) == std::vector<int>{12});
  CHECK(isolated_peaks(edges, density, 300).empty());
  CHECK(limit_isolated_peaks(edges, metric, 4) == 1);
  CHECK(std::sqrt(metric[12].det()) == doctest::Approx(4));
  CHECK(metric[12].c / metric[12].a == doctest::Approx(4));  // the shape is kept, only scaled
  CHECK(metric[3].a == 4);
  CHECK_THROWS_AS(isolated_peaks(edges, density, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(isolated_peaks(edges, std::vector<double>(3, 1.0), 4), std::invalid_argument);
}
