// libFuzzer target: the expression parser (expression.hpp) and the evaluation of what it
// accepts, derivatives up to order 3 at a few points. Errors must be exceptions, the values
// finite (the parser's promise: no NaN leaves it).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "anisometric/expression.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::unique_ptr<anisometric::SmoothFunction> f;
  try {
    f = anisometric::parse_expression(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const auto& [x, y] : {std::pair{0.3, -0.7}, std::pair{-1.0, 1.0}, std::pair{0.0, 0.0}}) {
    try {
      const anisometric::Taylor3 t = f->taylor(x, y, 3);
      if (!std::isfinite(t.f)) std::abort();  // a NaN or inf left the parser's function
    } catch (const std::domain_error&) {
    }
  }
  return 0;
}
