#pragma once
// Quadrature on triangles: symmetric Dunavant rules and the composite rule used by the
// error measures (interpolation_error.hpp).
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

}  // namespace anisometric
