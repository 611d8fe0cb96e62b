// Domains: text forms, validation (empty, inverted, self-intersecting), mesh boundaries.
#include <doctest/doctest.h>

#include <stdexcept>

#include "anisometric/adapt/remesh/domain.hpp"

using namespace anisometric;

TEST_CASE("domain text forms") {
  const Domain r = Domain::parse("rect:0,2,-1,3");
  CHECK(r.area() == doctest::Approx(8));
  CHECK(r.bounds().x1 == 2);
  CHECK(Domain::parse("square").area() == doctest::Approx(4));
  const Domain l = Domain::parse("lshape");
  CHECK(l.area() == doctest::Approx(3));
  // clockwise input is re-oriented; a hole is recognised and oriented clockwise
  const Domain h = Domain::parse("polygon:0,0;0,4;4,4;4,0|1,1;3,1;3,3;1,3");
  REQUIRE(h.loops().size() == 2);
  CHECK(h.area() == doctest::Approx(16 - 4));
  CHECK(signed_area(h.loops()[0]) > 0);
  CHECK(signed_area(h.loops()[1]) < 0);
  CHECK(h.parent()[1] == 0);
}

TEST_CASE("closest_point: the point itself inside, the nearest boundary point outside (also in a hole)") {
  auto check = [](const Domain& d, Vec2 p, Vec2 expected) {
    INFO(p.x << ", " << p.y);
    const Vec2 q = d.closest_point(p);
    CHECK(q.x == doctest::Approx(expected.x));
    CHECK(q.y == doctest::Approx(expected.y));
    CHECK(d.contains(q));
  };
  const Domain l = Domain::l_shape();  // [-1,1]^2 minus (0,1]^2
  check(l, {-0.5, 0.5}, {-0.5, 0.5});
  check(l, {0.5, 0.7}, {0, 0.7});  // in the removed quadrant: the nearer of its two edges
  check(l, {0.3, 0.2}, {0.3, 0});
  check(l, {2, -2}, {1, -1});      // beyond a corner
  const Domain h = Domain::parse("polygon:0,0;4,0;4,4;0,4|1,1;3,1;3,3;1,3");
  check(h, {2, 1.4}, {2, 1});      // inside the hole
  check(h, {5, 2}, {4, 2});
}

TEST_CASE("bad domains are refused with a reason") {
  CHECK_THROWS_AS(Domain::parse("rect:1,0,0,1"), std::invalid_argument);   // inverted
  CHECK_THROWS_AS(Domain::parse("rect:0,0,0,1"), std::invalid_argument);   // empty
  CHECK_THROWS_AS(Domain::parse("rect:0,1,0"), std::invalid_argument);     // 3 numbers
  CHECK_THROWS_AS(Domain::parse("rect:0,a,0,1"), std::invalid_argument);
  CHECK_THROWS_AS(Domain::parse("polygon:0,0;1,1;2,2"), std::invalid_argument);          // zero area
  CHECK_THROWS_AS(Domain::parse("polygon:0,0;1,1;1,0;0,1"), std::invalid_argument);      // bow tie
  CHECK_THROWS_AS(Domain::parse("nonexistent_file.geo"), std::invalid_argument);
  CHECK_THROWS_AS(Domain::parse("circle"), std::invalid_argument);
  CHECK_THROWS_AS(Domain::parse(""), std::invalid_argument);
  try {
    Domain::parse("rect:1,0,0,1");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("inverted") != std::string::npos);
  }
}

TEST_CASE("the boundary of a mesh: straight runs merged, holes kept") {
  const TriangleMesh m = structured_rectangle(0, 2, 0, 1, 8, 4);
  const Domain d = Domain::mesh_boundary(m);
  REQUIRE(d.loops().size() == 1);
  CHECK(d.loops()[0].size() == 4);
  CHECK(d.area() == doctest::Approx(2));
  // remove the 4 middle squares' triangles: a hole
  TriangleMesh holed = structured_rectangle(0, 4, 0, 4, 4, 4);
  std::vector<std::array<int, 3>> kept;
  for (std::size_t t = 0; t < holed.num_triangles(); ++t) {
    const Vec2 b = holed.barycentre(t);
    if (!(b.x > 1 && b.x < 3 && b.y > 1 && b.y < 3)) kept.push_back(holed.triangles[t]);
  }
  holed.triangles = kept;
  const Domain dh = Domain::mesh_boundary(holed);
  CHECK(dh.loops().size() == 2);
  CHECK(dh.area() == doctest::Approx(12));
}
