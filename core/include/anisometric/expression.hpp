#pragma once
// Functions typed by a user as text (command line, configuration files), issue 3 item 2.
//
// Method: the text is parsed by GiNaC (libginac, a PRIVATE dependency of the core) after a
// lexical check that names the position of unknown identifiers, bad characters, malformed
// numbers and unbalanced parentheses. The GiNaC tree is then compiled once, with common
// subexpressions shared, into a flat instruction list evaluated over Jet<N> (jet.hpp):
// derivatives up to order 3 are exact to rounding (automatic Taylor arithmetic, no
// symbolic expression swell, no step size). Evaluation is const and allocation-free, so
// it may be called concurrently from several threads.
//
// Syntax: numbers, x, y, pi, e, + - * / ^ (power), parentheses and the functions
// exp log ln sqrt pow(a,b) sin cos tan sinh cosh tanh asin acos atan atan2(y,x) asinh
// acosh atanh abs. Example: "tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2".
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

#include "anisometric/smooth_function.hpp"

namespace anisometric {

// A malformed expression: what() reads "position P: <problem>" (P 0-based, in characters
// of the input text) and position() returns P.
class ExpressionError : public std::invalid_argument {
 public:
  ExpressionError(const std::string& problem, std::size_t position);
  std::size_t position() const { return position_; }

 private:
  std::size_t position_;
};

// Parse `text` in the variables x, y. The returned function's taylor() throws
// std::domain_error (naming the point) where the expression is not finite, e.g. log(x)
// at x <= 0, so no NaN leaves it.
std::unique_ptr<SmoothFunction> parse_expression(const std::string& text);

}  // namespace anisometric
