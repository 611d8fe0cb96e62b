#pragma once
// Functions typed by a user as text (command line, configuration files).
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
// Usual conventions: -x^2 = -(x^2), x/y/2 = (x/y)/2, and a sign after an operator applies
// to the next factor only (2*-x + 1 = -2x + 1, x^-2*y = y/x^2; GiNaC's own parser would
// extend it to the rest of the expression, so such factors are parenthesised first).
// a^b^c is rejected as ambiguous. Limits: 10000 characters, 100 nested parentheses
// (ExpressionError beyond).
//
// Measured (bench_recovery): derivatives of orders 0..3 agree with long-double closed forms
// to 3e-16 (relative to the largest value of that order on [-1,1]^2) for exp(x) sin(y),
// and to 6e-15 for the steep reference tanh((2x - sin 5y)/0.1) + x^3 + x y^2, whose
// third derivatives reach 2e7 (the residual is the conditioning of tanh's argument,
// not the method). Speed, one thread: 2.1e6 order-3 evaluations/s of the reference
// (3.5e6 at order 2, 1.3e7 values), 0.9x the same formula compiled as C++ (jet.hpp).
// Inputs: the text of an expression in x, y. Throws ExpressionError (a std::invalid_argument with
// the position) for malformed text; evaluation throws std::domain_error outside the function's
// domain (log of a negative number, ...).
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

// Parse `text` in the variables x, y (thread-safe; the GiNaC stage is serialised by a
// mutex). The returned function's taylor() throws
// std::domain_error (naming the point) where the expression is not finite, e.g. log(x)
// at x <= 0, so no NaN leaves it.
std::unique_ptr<SmoothFunction> parse_expression(const std::string& text);

}  // namespace anisometric
