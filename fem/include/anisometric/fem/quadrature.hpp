#pragma once
// Quadrature rules on triangles and segments, generated (not tabulated) so that any degree
// is available and exactness can be tested: Gauss-Legendre on [0,1], and on the triangle the
// collapsed (Duffy) product rule x = s, y = (1 - s) t with the Jacobian (1 - s) absorbed.
#include <array>
#include <vector>

namespace anisometric::fem {

// Gauss-Legendre rule with n points on [0,1]: exact for polynomials of degree 2n - 1.
struct LineRule {
  std::vector<double> points;   // in [0,1]
  std::vector<double> weights;  // sum to 1
};
const LineRule& gauss_legendre(int n);
// The smallest Gauss-Legendre rule exact for degree `degree` on a segment.
const LineRule& line_rule(int degree);

// A rule on a triangle in barycentric coordinates; weights sum to 1, so
// integral_T g ~= |T| * sum_q w_q g(x_q). Exact for polynomials of total degree <= degree.
struct TriangleRule {
  int degree = 0;
  std::vector<std::array<double, 3>> barycentric;
  std::vector<double> weights;
};
// Cached; thread-safe after the first call for a given degree (degree 0..30).
const TriangleRule& triangle_rule(int degree);

}  // namespace anisometric::fem
