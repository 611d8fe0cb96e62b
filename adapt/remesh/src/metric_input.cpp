// The checks every remesher makes on its input (remesher.hpp: check_metric_input).
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/remesh/remesher.hpp"

namespace anisometric {

void check_metric_input(const TriangleMesh& background, std::span<const Sym2> metric) {
  if (metric.size() != background.num_vertices())
    throw std::invalid_argument(fmt::format("remesh: {} metric values for {} background vertices", metric.size(),
                                            background.num_vertices()));
  if (background.triangles.empty()) throw std::invalid_argument("remesh: empty background mesh");
  for (std::size_t i = 0; i < metric.size(); ++i) {
    const Sym2& m = metric[i];
    if (!m.finite() || !(m.a > 0) || !(m.det() > 0))
      throw std::invalid_argument(fmt::format("remesh: metric at vertex {} is not SPD ({}, {}, {})", i, m.a, m.b, m.c));
  }
}

}  // namespace anisometric
