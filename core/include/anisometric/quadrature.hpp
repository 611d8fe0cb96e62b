#pragma once
// Quadrature on triangles and segments, the one home of the project's rules: the tabulated
// symmetric Dunavant rules and the composite rule of the error measures
// (interpolation_error.hpp), and generated rules of any degree for the finite element
// assembly (Gauss-Legendre on [0,1]; on the triangle the collapsed (Duffy) product rule
// x = s, y = (1 - s) t with the Jacobian (1 - s) absorbed).
// Inputs: an exactness degree (or a number of points, subdivisions). Throws
// std::invalid_argument for a degree or size outside the ranges given below.
#include <array>
#include <span>
#include <vector>

#include "anisometric/sym2.hpp"

namespace anisometric {

// A point of the reference triangle {(0,0), (1,0), (0,1)} in coordinates (xi, eta), with a
// weight normalised so that the weights sum to 1: int_T g ~ |T| sum_q w_q g(x_q).
struct QuadraturePoint {
  double xi = 0, eta = 0, w = 0;
};

// The tabulated symmetric rule of smallest size exact on polynomials of degree `degree`
// (1 <= degree <= 8; tabulated: 1 (1 point), 2 (3), 5 (7, Radon), 6 (12, Dunavant),
// 8 (16, Dunavant); all weights positive, all points interior).
// Throws std::invalid_argument outside 1..8.
std::span<const QuadraturePoint> dunavant_rule(int degree);
// The exactness degree of the rule dunavant_rule(degree) actually returns.
int dunavant_rule_degree(int degree);

// Composite rule: the reference triangle cut into s^2 similar sub-triangles (s segments per
// edge), dunavant_rule(degree) on each. Weights still sum to 1.
std::vector<QuadraturePoint> composite_rule(int subdivisions, int degree);
// The (s+1)(s+2)/2 vertices of that subdivision (weights 0): the triangle's vertices, points
// on its edges and interior nodes. Used with the quadrature points for the max (p = inf).
std::vector<QuadraturePoint> composite_nodes(int subdivisions);

// Gauss-Legendre rule with n points on [0,1] (1 <= n <= 64): exact for polynomials of degree
// 2n - 1.
struct LineRule {
  std::vector<double> points;   // in [0,1]
  std::vector<double> weights;  // sum to 1
};
const LineRule& gauss_legendre(int n);
// The smallest Gauss-Legendre rule exact for degree `degree` >= 0 on a segment.
const LineRule& line_rule(int degree);

// A generated rule on a triangle in barycentric coordinates; weights sum to 1, so
// integral_T g ~= |T| * sum_q w_q g(x_q). Exact for polynomials of total degree <= degree.
struct TriangleRule {
  int degree = 0;
  std::vector<std::array<double, 3>> barycentric;
  std::vector<double> weights;
};
// Cached; thread-safe (degree 0..30).
const TriangleRule& triangle_rule(int degree);

}  // namespace anisometric
