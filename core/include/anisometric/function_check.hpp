#pragma once
// Checks that a function known in closed form is finite, with finite derivatives, and bounded
// on a planar region before a mesh is adapted to it (a pole such as 1/(x - 0.3) otherwise gives
// a run that "succeeds" with a meaningless error of 1e4).
//
// Method, in two phases:
//  1. Grid: the value and the derivatives up to `order` at the points of a 129 x 129 grid of
//     the region's bounding box that lie in the region; a non-finite one (or a
//     std::domain_error from the function) is reported at its point.
//  2. Growth under refinement: a pole need not lie on the grid, so from each of the (at most
//     64, spread out) grid points where |f| is locally largest, the sampling is refined 40
//     times by halving around the point of largest |f| (5 x 5 points at each level, spacing
//     down to 2^-41 of the grid's). A bounded function stops growing once its steepest scale
//     is resolved; a pole of order q grows like 2^(q k) at level k. The function is reported
//     singular when |f| grew by at least 2^(k/2) (a pole of order >= 1/2, e.g. 1/(x-a),
//     tan, log|x-a| excluded) over the k = 40 levels, or became non-finite.
// Singular derivatives with a bounded value (|x - a|^(1/2), r^(2/3) at a corner) are accepted
// unless a sample falls on the singular point: adaptation is meant for them.
//   f: the function; order: the derivative order the run needs (0..3);
//   region: bounding box and membership (closed region, boundary included).
// Throws SingularFunction (a std::domain_error) with a one-line reason naming the point.
#include <functional>
#include <stdexcept>
#include <string>

#include "anisometric/smooth_function.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

struct SampledRegion {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // bounding box, x0 < x1, y0 < y1
  std::function<bool(Vec2)> contains;     // empty: the whole box
};

class SingularFunction : public std::domain_error {
 public:
  SingularFunction(const std::string& reason, Vec2 where) : std::domain_error(reason), where_(where) {}
  Vec2 where() const { return where_; }

 private:
  Vec2 where_;
};

void check_function_on_region(const SmoothFunction& f, int order, const SampledRegion& region);

}  // namespace anisometric
