// The generated quadrature rules (quadrature.hpp): Gauss-Legendre exactness up to degree
// 2n - 1 and not beyond, the collapsed triangle rules on every monomial.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "anisometric/quadrature.hpp"

using namespace anisometric;

namespace {
double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }
}  // namespace

TEST_CASE("Gauss-Legendre rules integrate x^p exactly up to degree 2n-1") {
  for (int n = 1; n <= 10; ++n) {
    const auto& r = gauss_legendre(n);
    for (int p = 0; p <= 2 * n - 1; ++p) {
      double s = 0;
      for (std::size_t i = 0; i < r.points.size(); ++i) s += r.weights[i] * std::pow(r.points[i], p);
      CHECK(s == doctest::Approx(1.0 / (p + 1)).epsilon(1e-14));
    }
    // and not beyond: x^(2n) is not integrated exactly
    double s = 0;
    for (std::size_t i = 0; i < r.points.size(); ++i) s += r.weights[i] * std::pow(r.points[i], 2 * n);
    CHECK(std::fabs(s - 1.0 / (2 * n + 1)) > 1e-13);
  }
}

TEST_CASE("triangle rules integrate x^a y^b = a! b! / (a+b+2)! on the reference triangle") {
  for (int degree = 0; degree <= 12; ++degree) {
    const auto& r = triangle_rule(degree);
    double wsum = 0;
    for (double w : r.weights) wsum += w;
    CHECK(wsum == doctest::Approx(1.0).epsilon(1e-14));
    for (int a = 0; a <= degree; ++a)
      for (int b = 0; a + b <= degree; ++b) {
        double s = 0;
        for (std::size_t q = 0; q < r.weights.size(); ++q)
          s += 0.5 * r.weights[q] * std::pow(r.barycentric[q][1], a) * std::pow(r.barycentric[q][2], b);
        CHECK(s == doctest::Approx(factorial(a) * factorial(b) / factorial(a + b + 2)).epsilon(1e-13));
      }
    for (const auto& l : r.barycentric) CHECK(std::min({l[0], l[1], l[2]}) >= 0);
  }
}

