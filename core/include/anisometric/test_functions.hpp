#pragma once
// Smooth functions with closed-form derivatives for the tests and the benchmarks: a cubic
// polynomial with given coefficients (reproduced exactly by P3, its error scales exactly on
// homothetic meshes) and the non-polynomial sin(2x + 1) exp(y).
// Inputs: the ten coefficients of the cubic. Throws nothing.
#include <array>
#include <cmath>

#include "anisometric/smooth_function.hpp"

namespace anisometric::testing {

// sum_{i+j<=3} c_ij x^i y^j, coefficients in the order 1, x, y, x^2, xy, y^2, x^3, x^2 y, x y^2,
// y^3; derivatives up to order 3 exact.
class CubicPolynomial final : public SmoothFunction {
 public:
  explicit CubicPolynomial(const std::array<double, 10>& c) : c_(c) {}
  Taylor3 taylor(double x, double y, int order) const override {
    const auto& c = c_;
    Taylor3 t;
    t.f = c[0] + c[1] * x + c[2] * y + c[3] * x * x + c[4] * x * y + c[5] * y * y + c[6] * x * x * x + c[7] * x * x * y +
          c[8] * x * y * y + c[9] * y * y * y;
    if (order >= 1)
      t.d1 = {c[1] + 2 * c[3] * x + c[4] * y + 3 * c[6] * x * x + 2 * c[7] * x * y + c[8] * y * y,
              c[2] + c[4] * x + 2 * c[5] * y + c[7] * x * x + 2 * c[8] * x * y + 3 * c[9] * y * y};
    if (order >= 2)
      t.d2 = {2 * c[3] + 6 * c[6] * x + 2 * c[7] * y, c[4] + 2 * c[7] * x + 2 * c[8] * y,
              2 * c[5] + 2 * c[8] * x + 6 * c[9] * y};
    if (order >= 3) t.d3 = {6 * c[6], 2 * c[7], 2 * c[8], 6 * c[9]};
    return t;
  }

 private:
  std::array<double, 10> c_;
};

// u = sin(2x + 1) exp(y): smooth, not polynomial (values and gradients).
class SinExp final : public SmoothFunction {
 public:
  Taylor3 taylor(double x, double y, int order) const override {
    const double s = std::sin(2 * x + 1), e = std::exp(y);
    Taylor3 t;
    t.f = s * e;
    if (order >= 1) t.d1 = {2 * std::cos(2 * x + 1) * e, s * e};
    return t;
  }
};

}  // namespace anisometric::testing
