#pragma once
// The m-th derivatives of a function at every vertex of a mesh, whatever their origin
// (exact, parsed expression, recovery from discrete data). Metric code only sees this.
// Inputs: the derivative order and the values per vertex. Throws nothing (the consumers check the
// sizes).
#include <span>
#include <stdexcept>
#include <vector>

namespace anisometric {

struct DerivativeField {
  int order = 2;                 // m: 2 (Hessian, for P1), 3 (for P2) or 4 (fourth derivatives, for P3)
  std::vector<double> values;    // (order + 1) per vertex: d^m f / dx^(m-i) dy^i, i = 0..m

  std::size_t size() const { return values.size() / static_cast<std::size_t>(order + 1); }
  std::span<const double> at(std::size_t v) const {
    return {values.data() + v * static_cast<std::size_t>(order + 1), static_cast<std::size_t>(order + 1)};
  }
  std::span<double> at(std::size_t v) {
    return {values.data() + v * static_cast<std::size_t>(order + 1), static_cast<std::size_t>(order + 1)};
  }
};

}  // namespace anisometric
