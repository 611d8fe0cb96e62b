// Jets: exact Taylor arithmetic up to order 3.
#include <doctest/doctest.h>

#include <cmath>

#include "anisometric/jet.hpp"

using namespace anisometric;

namespace {

using J = Jet<3>;

// A generic non-trivial jet: a(z0 + d) with all ten coefficients non-zero.
J generic_jet(double v) {
  const J x = J::variable_x(0.3), y = J::variable_y(-0.2);
  return v + 0.3 * (x - 0.3) - 0.7 * (y + 0.2) + 0.4 * (x - 0.3) * (y + 0.2) + 0.25 * (x - 0.3) * (x - 0.3) * (x - 0.3) -
         0.6 * (y + 0.2) * (y + 0.2) + 0.15 * (x - 0.3) * (y + 0.2) * (y + 0.2);
}

void check_equal(const J& a, const J& b, double tol = 1e-13) {
  for (int k = 0; k < J::size; ++k) CHECK(a.c[k] == doctest::Approx(b.c[k]).epsilon(tol).scale(1.0));
}

}  // namespace

TEST_CASE("jet: polynomial derivatives are exact") {
  // f = x^3 y - 2 x y^2 + 5 at (1.5, -0.5)
  const double x0 = 1.5, y0 = -0.5;
  auto f = [](auto x, auto y) { return x * x * x * y - 2.0 * x * y * y + 5.0; };
  const J x = J::variable_x(x0), y = J::variable_y(y0);
  const J r = f(x, y);
  CHECK(r.value() == doctest::Approx(x0 * x0 * x0 * y0 - 2 * x0 * y0 * y0 + 5));
  CHECK(r.derivative(1, 0) == doctest::Approx(3 * x0 * x0 * y0 - 2 * y0 * y0));
  CHECK(r.derivative(0, 1) == doctest::Approx(x0 * x0 * x0 - 4 * x0 * y0));
  CHECK(r.derivative(2, 0) == doctest::Approx(6 * x0 * y0));
  CHECK(r.derivative(1, 1) == doctest::Approx(3 * x0 * x0 - 4 * y0));
  CHECK(r.derivative(0, 2) == doctest::Approx(-4 * x0));
  CHECK(r.derivative(3, 0) == doctest::Approx(6 * y0));
  CHECK(r.derivative(2, 1) == doctest::Approx(6 * x0));
  CHECK(r.derivative(1, 2) == doctest::Approx(-4));
  CHECK(r.derivative(0, 3) == doctest::Approx(0).scale(1));
  check_equal(pow(x, 3) * y, x * x * x * y);
  check_equal(pow(x, -2), 1.0 / (x * x));
  check_equal(pow(x, 2.0), x * x);
}

TEST_CASE("jet: elementary functions satisfy their identities to all orders") {
  const J a = generic_jet(0.4);
  check_equal(sin(a) * sin(a) + cos(a) * cos(a), J(1.0));
  check_equal(exp(log(a)), a);
  check_equal(log(exp(a)), a);
  check_equal(tan(a), sin(a) / cos(a));
  check_equal(tanh(a), sinh(a) / cosh(a));
  check_equal(cosh(a) * cosh(a) - sinh(a) * sinh(a), J(1.0));
  check_equal(atan(tan(a)), a);
  check_equal(asin(sin(a)), a);
  check_equal(acos(cos(a)), a);
  check_equal(atanh(tanh(a)), a);
  check_equal(asinh(sinh(a)), a);
  check_equal(acosh(cosh(a)), a);
  check_equal(sqrt(a) * sqrt(a), a);
  check_equal(cbrt(a) * cbrt(a) * cbrt(a), a);
  check_equal(pow(a, 2.5), a * a * sqrt(a));
  check_equal(pow(a, J(1.5)), a * sqrt(a));
  check_equal(pow(2.0, a), exp(a * std::log(2.0)));
  check_equal(a * (1.0 / a), J(1.0));
  check_equal(abs(-a), a);
  // atan2 in all four quadrants: tan(atan2(y, x)) = y / x and the value is the true angle.
  const J b = generic_jet(-1.3);
  for (const auto& [yy, xx] : {std::pair{a, b}, std::pair{b, a}, std::pair{-a, b}, std::pair{b, -a}}) {
    const J t = atan2(yy, xx);
    CHECK(t.value() == doctest::Approx(std::atan2(yy.value(), xx.value())));
    J t0 = t;
    t0.c[0] = std::atan(yy.value() / xx.value());
    check_equal(tan(t0), yy / xx, 1e-12);
  }
}

TEST_CASE("jet: chain rule for the reference function matches the closed form") {
  // f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2 (the thesis' reference experiment).
  auto f = [](auto x, auto y) {
    using std::sin;
    using std::tanh;
    return tanh((2.0 * x - sin(5.0 * y)) / 0.1) + x * x * x + x * y * y;
  };
  AnalyticFunction fun(f);
  for (const auto& [x0, y0] : {std::pair{0.1, 0.05}, std::pair{-0.4, 0.7}, std::pair{0.9, -0.9}}) {
    const Taylor3 t = fun.taylor(x0, y0, 3);
    const double u = (2 * x0 - std::sin(5 * y0)) / 0.1, T = std::tanh(u);
    const double T1 = 1 - T * T, T2 = -2 * T * T1, T3 = (6 * T * T - 2) * T1;
    const double ux = 20, uy = -50 * std::cos(5 * y0), uyy = 250 * std::sin(5 * y0), uyyy = 1250 * std::cos(5 * y0);
    CHECK(t.f == doctest::Approx(T + x0 * x0 * x0 + x0 * y0 * y0));
    CHECK(t.d1[0] == doctest::Approx(T1 * ux + 3 * x0 * x0 + y0 * y0));
    CHECK(t.d1[1] == doctest::Approx(T1 * uy + 2 * x0 * y0));
    CHECK(t.d2[0] == doctest::Approx(T2 * ux * ux + 6 * x0));
    CHECK(t.d2[1] == doctest::Approx(T2 * ux * uy + 2 * y0));
    CHECK(t.d2[2] == doctest::Approx(T2 * uy * uy + T1 * uyy + 2 * x0));
    CHECK(t.d3[0] == doctest::Approx(T3 * ux * ux * ux + 6));
    CHECK(t.d3[1] == doctest::Approx(T3 * ux * ux * uy));
    CHECK(t.d3[2] == doctest::Approx(T3 * ux * uy * uy + T2 * ux * uyy + 2));
    CHECK(t.d3[3] == doctest::Approx(T3 * uy * uy * uy + 3 * T2 * uy * uyy + T1 * uyyy));
    // lower orders agree with the full jet
    const Taylor3 t2 = fun.taylor(x0, y0, 2);
    CHECK(t2.d2[2] == doctest::Approx(t.d2[2]));
    CHECK(t2.d3[0] == 0.0);
    CHECK(fun.value(x0, y0) == doctest::Approx(t.f));
  }
  auto owned = make_analytic([](auto x, auto y) { return x * y; });
  CHECK(owned->taylor(2, 3, 2).d2[1] == 1.0);
}
