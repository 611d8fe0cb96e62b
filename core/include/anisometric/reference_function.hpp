#pragma once
// The thesis' reference function (W^{1,p} chapter, section "Numerical results"):
// f_delta(x, y) = tanh((2x - sin 5y) / delta) + x^3 + x y^2 on [-1, 1]^2, delta = 0.1, a smoothed
// jump of height 2 across the curve 2x = sin 5y on a layer of width delta. Exact derivatives
// up to order 3 (automatic differentiation, jet.hpp).
// Inputs: none. Throws nothing.
#include <cmath>
#include <memory>

#include "anisometric/jet.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

inline std::shared_ptr<const SmoothFunction> thesis_reference_function() {
  static const std::shared_ptr<const SmoothFunction> f = make_analytic([](auto x, auto y) {
    using std::sin, std::tanh;
    return tanh((2.0 * x - sin(5.0 * y)) / 0.1) + x * x * x + x * y * y;
  });
  return f;
}

}  // namespace anisometric
