// The check that a function is finite and bounded on the domain before a run: poles that no
// grid node hits, values undefined on part of the domain, and legitimately steep or peaked
// functions that must pass.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "anisometric/expression.hpp"
#include "anisometric/function_check.hpp"

using namespace anisometric;

namespace {
const SampledRegion kSquare{-1, 1, -1, 1, {}};

// The SingularFunction thrown for `text` on `region` at derivative order `order`.
SingularFunction failure(const std::string& text, int order = 0, const SampledRegion& region = kSquare) {
  const auto f = parse_expression(text);
  try {
    check_function_on_region(*f, order, region);
  } catch (const SingularFunction& e) {
    return e;
  }
  FAIL("no SingularFunction for " << text);
  return SingularFunction("", {});
}

bool accepted(const std::string& text, int order, const SampledRegion& region = kSquare) {
  const auto f = parse_expression(text);
  try {
    check_function_on_region(*f, order, region);
  } catch (const SingularFunction& e) {
    MESSAGE(text << ": " << std::string(e.what()));
    return false;
  }
  return true;
}
}  // namespace

TEST_CASE("a pole between the grid nodes is found by refinement and named") {
  // 0.3 is no node of the 129-point grid of [-1, 1] (spacing 1/64)
  const SingularFunction e = failure("1/(x-0.3)");
  CHECK(e.where().x == doctest::Approx(0.3).epsilon(1e-9));
  CHECK(std::string(e.what()).find("unbounded near (x, y) = (0.3,") != std::string::npos);
  const SingularFunction point = failure("1/((x-0.3)^2 + (y-0.2)^2)", 2);
  CHECK(point.where().x == doctest::Approx(0.3).epsilon(1e-9));
  CHECK(point.where().y == doctest::Approx(0.2).epsilon(1e-9));
  // tan(5x): poles at +-pi/10 = +-0.314...
  const SingularFunction t = failure("tan(5*x)");
  CHECK(std::abs(t.where().x) == doctest::Approx(std::numbers::pi / 10).epsilon(1e-9));
  // a pole that a node lies 1e-12 from: |f| 1e12 on the grid, still growing under refinement
  CHECK(failure("1/(x-0.5-1e-12)").where().x == doctest::Approx(0.5).epsilon(1e-9));
}

TEST_CASE("values or derivatives that are not finite at a sample are reported at that point") {
  const SingularFunction hit = failure("1/(x-0.5)");  // 0.5 is a node: 1/0
  CHECK(hit.where().x == 0.5);
  CHECK(std::string(hit.what()).find("not finite at (x, y) = (0.5,") != std::string::npos);
  CHECK(failure("log(x)").where().x <= 0);
  CHECK(failure("sqrt(x-0.5)").where().x < 0.5);
  // the value is finite at x = -1, the first derivative is not
  const SingularFunction d = failure("sqrt(x+1)", 1);
  CHECK(d.where().x == -1);
  CHECK(std::string(d.what()).find("derivatives of order <= 1") != std::string::npos);
  CHECK(accepted("sqrt(x+1)", 0));
}

TEST_CASE("steep, peaked or fast-growing bounded functions pass") {
  CHECK(accepted("tanh(1e4*x)", 3));
  CHECK(accepted("tanh(1e6*x)", 3));
  CHECK(accepted("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2", 3));
  CHECK(accepted("1/(1e-6 + (x-0.3)^2)", 2));  // a peak of height 1e6 and width 1e-3
  CHECK(accepted("exp(200*x)", 2));            // 1e-87 .. 7e86
  CHECK(accepted("tan(x)", 3));                // poles at +-pi/2, off the square
  CHECK(accepted("0*x", 2));
  // a bounded value with a singular derivative off the grid is for adaptation to resolve
  CHECK(accepted("sqrt(abs(x-0.3))", 2));
}

TEST_CASE("only the region counts: a pole outside it or in a hole is accepted") {
  CHECK(accepted("1/(x-0.3)", 2, {0.5, 1, 0, 1, {}}));
  SampledRegion holed = kSquare;
  holed.contains = [](Vec2 p) { return std::hypot(p.x - 0.3, p.y - 0.2) >= 0.1; };
  CHECK(accepted("1/((x-0.3)^2 + (y-0.2)^2)", 2, holed));
  // on the region's boundary the pole counts
  CHECK(failure("1/(x-0.5)", 0, {0.5, 1, 0, 1, {}}).where().x == 0.5);
}

TEST_CASE("bad regions and orders are refused") {
  const auto f = parse_expression("x");
  CHECK_THROWS_AS(check_function_on_region(*f, 0, {1, 0, 0, 1, {}}), std::invalid_argument);
  CHECK_THROWS_AS(check_function_on_region(*f, 0, {0, NAN, 0, 1, {}}), std::invalid_argument);
  CHECK_THROWS_AS(check_function_on_region(*f, 4, kSquare), std::invalid_argument);
}
