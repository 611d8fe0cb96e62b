// One token of an expression text (internal to the expression parser): its text and its
// character offset in the text as typed, for positioned error messages. No throws.
#pragma once

#include <cstddef>
#include <string>

namespace anisometric::detail {

struct ExpressionToken {
  std::string text;
  std::size_t pos;
};

}  // namespace anisometric::detail
