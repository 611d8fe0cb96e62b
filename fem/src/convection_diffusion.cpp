#include "anisometric/fem/convection_diffusion.hpp"

#include <cmath>

namespace anisometric::fem {

double streamline_length(const TriangleGeometry& g, Vec2 b) {
  const double nb = std::hypot(b.x, b.y);
  double s = 0;
  for (const Vec2& gl : g.grad_lambda) s += std::fabs(b.x * gl.x + b.y * gl.y);
  return 2 * nb / s;  // s > 0 for a nondegenerate triangle and b != 0
}

double upwind_function(double pe) {
  if (pe < 1e-3) return pe / 3 - pe * pe * pe / 45;  // series of coth(x) - 1/x
  if (pe > 20) return 1 - 1 / pe;                    // coth(x) = 1 to double precision
  return 1 / std::tanh(pe) - 1 / pe;
}

double supg_tau(const TriangleGeometry& g, Vec2 b, double eps, int degree) {
  const double nb = std::hypot(b.x, b.y);
  if (nb == 0) return 0;
  const double h = streamline_length(g, b) / degree;
  const double pe = nb * h / (2 * eps);
  return h / (2 * nb) * upwind_function(pe);
}

}  // namespace anisometric::fem
