// Point location, the P1 transfer of vertex data and uniform refinement (point_location.hpp,
// uniform_refinement.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "anisometric/perturbed_mesh.hpp"
#include "anisometric/point_location.hpp"
#include "anisometric/uniform_refinement.hpp"

using namespace anisometric;

TEST_CASE("uniform refinement splits each triangle into four") {
  const TriangleMesh m = structured_rectangle(0, 1, 0, 1, 3, 2);
  const TriangleMesh r = refine_uniformly(m, 2);
  CHECK(r.num_triangles() == 16 * m.num_triangles());
  double area = 0;
  for (std::size_t t = 0; t < r.num_triangles(); ++t) {
    CHECK(r.signed_area(t) > 0);
    area += r.area(t);
  }
  CHECK(area == doctest::Approx(1));
}

TEST_CASE("the perturbed test meshes are valid, positively oriented and tile their rectangle") {
  for (int n : {4, 5, 6, 30}) {
    const TriangleMesh m = testing::perturbed_square(n);
    CHECK_NOTHROW(m.validate());
    double area = 0;
    for (std::size_t t = 0; t < m.num_triangles(); ++t) {
      CHECK(m.signed_area(t) > 0);
      area += m.area(t);
    }
    CHECK(area == doctest::Approx(4).epsilon(1e-12));
  }
}

TEST_CASE("point location: every barycentre is found in its own triangle") {
  const TriangleMesh m = structured_rectangle(-1, 1, -1, 1, 7, 5);
  const PointLocator locator(m);
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const auto [found, l] = locator.locate(m.barycentre(t));
    CHECK(found == static_cast<int>(t));
    for (double li : l) CHECK(li == doctest::Approx(1.0 / 3).epsilon(1e-12));
  }
}

TEST_CASE("transfer_vertex_data reproduces affine data exactly, outside points take the closest point") {
  const TriangleMesh from = testing::perturbed_rectangle(0, 1, 0, 1, 6, 6, 0.25, 7);
  const TriangleMesh to = refine_uniformly(structured_rectangle(0, 1, 0, 1, 5, 3), 1);
  std::vector<double> data;  // two components: 1 + 2x - 3y and x + y
  for (Vec2 p : from.vertices) data.insert(data.end(), {1 + 2 * p.x - 3 * p.y, p.x + p.y});
  const std::vector<double> out = transfer_vertex_data(from, data, 2, to);
  REQUIRE(out.size() == 2 * to.num_vertices());
  for (std::size_t v = 0; v < to.num_vertices(); ++v) {
    const Vec2 p = to.vertices[v];
    CHECK(out[2 * v] == doctest::Approx(1 + 2 * p.x - 3 * p.y).epsilon(1e-12));
    CHECK(out[2 * v + 1] == doctest::Approx(p.x + p.y).epsilon(1e-12));
  }
  // a vertex beyond the right side takes a value of the side x = 1 (the clipped coordinates)
  std::vector<double> x;
  for (Vec2 p : from.vertices) x.push_back(p.x);
  TriangleMesh outside;
  outside.vertices = {{1.5, 0.5}, {1.2, 0.1}};
  for (double v : transfer_vertex_data(from, x, 1, outside)) CHECK(v == doctest::Approx(1).epsilon(1e-12));
  CHECK_THROWS_AS(transfer_vertex_data(from, {1.0, 2.0}, 2, to), std::invalid_argument);
  CHECK_THROWS_AS(transfer_vertex_data(from, data, 0, to), std::invalid_argument);
}
