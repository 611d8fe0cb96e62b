// The norm names; see norm.hpp.
#include "anisometric/norm.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <fmt/format.h>

namespace anisometric {

Norm parse_norm(const std::string& name, double* p_if_fixed) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n == "l2" || n == "h1") {
    if (p_if_fixed) *p_if_fixed = 2;
    return n == "l2" ? Norm::Lp : Norm::W1p;
  }
  if (n == "lp") return Norm::Lp;
  if (n == "w1p") return Norm::W1p;
  throw std::invalid_argument(fmt::format("unknown norm '{}' (expected L2, Lp, H1 or W1p)", name));
}

std::string norm_name(Norm norm, double p) {
  if (p == 2) return norm == Norm::Lp ? "L2" : "H1";
  return norm == Norm::Lp ? "Lp" : "W1p";
}

}  // namespace anisometric
