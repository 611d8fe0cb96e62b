#pragma once
// A function known in closed form, with its derivatives up to order 3 at any point.
// Analytic test functions, parsed expressions and PDE exact solutions implement it; the
// error measures and the derivative sampling only see this interface. taylor() is called
// concurrently unless thread_safe() says otherwise.
#include <array>

namespace anisometric {

// Value and partial derivatives at one point. d2 = (f_xx, f_xy, f_yy),
// d3 = (f_xxx, f_xxy, f_xyy, f_yyy): index i is d^m f / dx^(m-i) dy^i.
struct Taylor3 {
  double f = 0;
  std::array<double, 2> d1{};
  std::array<double, 3> d2{};
  std::array<double, 4> d3{};
};

class SmoothFunction {
 public:
  virtual ~SmoothFunction() = default;
  // Derivatives up to `order` (0..3) are filled; higher ones may be left zero.
  virtual Taylor3 taylor(double x, double y, int order) const = 0;
  double value(double x, double y) const { return taylor(x, y, 0).f; }
  // Whether taylor() may run on several threads at once (the error measures then evaluate
  // triangles in parallel); a function calling back into an interpreter says false.
  virtual bool thread_safe() const { return true; }
};

}  // namespace anisometric
