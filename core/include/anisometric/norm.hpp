#pragma once
// The norm an error is measured in and a metric is optimal for: L^p or the W^{1,p} semi-norm
// |grad(u - u_h)|_{L^p} (L2 = Lp with p = 2, H1 = W1p with p = 2). One enum for the metric
// (metric_field.hpp), the errors (interpolation_error.hpp) and the optimiser.
// Input: a name ("L2", "Lp", "H1", "W1p", case-insensitive). Throws std::invalid_argument on
// any other name.
#include <string>

namespace anisometric {

enum class Norm { Lp, W1p };

// Parse "L2", "Lp", "H1", "W1p" (case-insensitive); L2/H1 also set *p_if_fixed = 2.
Norm parse_norm(const std::string& name, double* p_if_fixed = nullptr);
// "L2" / "H1" for p = 2, else "Lp" / "W1p".
std::string norm_name(Norm norm, double p);

}  // namespace anisometric
