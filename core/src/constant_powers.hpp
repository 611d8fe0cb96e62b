// Bounds on the powers GiNaC evaluates exactly while it parses (internal to the expression
// parser). GiNaC computes b^n exactly when the base carries an exact number and n is an
// integer (or the integer part of a rational): 9^(-9^26), 1/2^222222222 or (2*x)^99999999
// took minutes and gigabytes before any of our checks ran. This pass reads the tokens with
// GiNaC's grammar, evaluates the constant subexpressions in double and bounds, for every
// power, the size of the exact numbers GiNaC would build.
// Inputs: the tokens of a text that passed the lexical check, and how a sign after a binary
// operator groups (the rewritten text: the next factor; the text as typed: the rest of the
// group, as GiNaC's own reader does). Throws ExpressionError at the '^' of a power whose
// constant value is beyond double precision, or whose exact value would exceed 2^20 bits.
#pragma once

#include <vector>

#include "expression_token.hpp"

namespace anisometric::detail {

enum class SignGrouping { NextFactor, RestOfGroup };

void check_constant_powers(const std::vector<ExpressionToken>& tokens, SignGrouping grouping);

}  // namespace anisometric::detail
