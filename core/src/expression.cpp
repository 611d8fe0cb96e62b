// Parsed expressions: GiNaC parser + compilation to a flat Jet<N> instruction list.
// See expression.hpp for the method.
#include "anisometric/expression.hpp"

#include <ginac/ginac.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "anisometric/jet.hpp"
#include "constant_powers.hpp"
#include "expression_token.hpp"

namespace anisometric {

ExpressionError::ExpressionError(const std::string& problem, std::size_t position)
    : std::invalid_argument("position " + std::to_string(position) + ": " + problem), position_(position) {}

namespace {

// ---- the compiled program -------------------------------------------------------------
enum class Op : std::uint8_t {
  Const, X, Y, Add, Sub, Mul, Div, Neg, AddC, MulC, PowI, PowD, PowJ,
  Exp, Log, Sqrt, Sin, Cos, Tan, Sinh, Cosh, Tanh, Asin, Acos, Atan, Asinh, Acosh, Atanh, Abs, Atan2
};

struct Instr {
  Op op;
  int a = -1, b = -1;  // operand registers
  int n = 0;           // integer exponent
  double k = 0;        // constant
};

const std::map<std::string, Op>& unary_functions() {
  static const std::map<std::string, Op> table = {
      {"exp", Op::Exp},   {"log", Op::Log},     {"sin", Op::Sin},     {"cos", Op::Cos},     {"tan", Op::Tan},
      {"sinh", Op::Sinh}, {"cosh", Op::Cosh},   {"tanh", Op::Tanh},   {"asin", Op::Asin},   {"acos", Op::Acos},
      {"atan", Op::Atan}, {"asinh", Op::Asinh}, {"acosh", Op::Acosh}, {"atanh", Op::Atanh}, {"abs", Op::Abs}};
  return table;
}

// Names accepted by the lexical check (GiNaC's reader knows them; ln is added below).
const std::set<std::string>& function_names() {
  static const std::set<std::string> names = {"exp",  "log",  "ln",   "sqrt", "pow",   "sin",   "cos",
                                              "tan",  "sinh", "cosh", "tanh", "asin",  "acos",  "atan",
                                              "atan2", "asinh", "acosh", "atanh", "abs"};
  return names;
}

class ExpressionFunction final : public SmoothFunction {
 public:
  ExpressionFunction(std::string text, std::vector<Instr> program) : text_(std::move(text)), program_(std::move(program)) {}

  Taylor3 taylor(double x, double y, int order) const override {
    Taylor3 t;
    switch (order <= 0 ? 0 : order) {
      case 0: t = to_taylor3(run<0>(x, y)); break;
      case 1: t = to_taylor3(run<1>(x, y)); break;
      case 2: t = to_taylor3(run<2>(x, y)); break;
      default: t = to_taylor3(run<3>(x, y)); break;
    }
    bool ok = std::isfinite(t.f);
    for (double v : t.d1) ok = ok && std::isfinite(v);
    for (double v : t.d2) ok = ok && std::isfinite(v);
    for (double v : t.d3) ok = ok && std::isfinite(v);
    if (!ok) {
      std::ostringstream os;
      os.precision(17);
      os << "expression \"" << text_ << "\" or its derivatives up to order " << order << " are not finite at (x, y) = ("
         << x << ", " << y << ")";
      throw std::domain_error(os.str());
    }
    return t;
  }

 private:
  template <int N>
  Jet<N> run(double x, double y) const {
    using J = Jet<N>;
    constexpr std::size_t kStack = 96;
    std::array<J, kStack> stack_regs;
    std::vector<J> heap_regs;
    J* r = stack_regs.data();
    if (program_.size() > kStack) {
      heap_regs.resize(program_.size());
      r = heap_regs.data();
    }
    for (std::size_t i = 0; i < program_.size(); ++i) {
      const Instr& in = program_[i];
      switch (in.op) {
        case Op::Const: r[i] = J(in.k); break;
        case Op::X: r[i] = J::variable_x(x); break;
        case Op::Y: r[i] = J::variable_y(y); break;
        case Op::Add: r[i] = r[in.a] + r[in.b]; break;
        case Op::Sub: r[i] = r[in.a] - r[in.b]; break;
        case Op::Mul: r[i] = r[in.a] * r[in.b]; break;
        case Op::Div: r[i] = r[in.a] / r[in.b]; break;
        case Op::Neg: r[i] = -r[in.a]; break;
        case Op::AddC: r[i] = r[in.a] + in.k; break;
        case Op::MulC: r[i] = r[in.a] * in.k; break;
        case Op::PowI: r[i] = pow(r[in.a], in.n); break;
        case Op::PowD: r[i] = pow(r[in.a], in.k); break;
        case Op::PowJ: r[i] = pow(r[in.a], r[in.b]); break;
        case Op::Exp: r[i] = exp(r[in.a]); break;
        case Op::Log: r[i] = log(r[in.a]); break;
        case Op::Sqrt: r[i] = sqrt(r[in.a]); break;
        case Op::Sin: r[i] = sin(r[in.a]); break;
        case Op::Cos: r[i] = cos(r[in.a]); break;
        case Op::Tan: r[i] = tan(r[in.a]); break;
        case Op::Sinh: r[i] = sinh(r[in.a]); break;
        case Op::Cosh: r[i] = cosh(r[in.a]); break;
        case Op::Tanh: r[i] = tanh(r[in.a]); break;
        case Op::Asin: r[i] = asin(r[in.a]); break;
        case Op::Acos: r[i] = acos(r[in.a]); break;
        case Op::Atan: r[i] = atan(r[in.a]); break;
        case Op::Asinh: r[i] = asinh(r[in.a]); break;
        case Op::Acosh: r[i] = acosh(r[in.a]); break;
        case Op::Atanh: r[i] = atanh(r[in.a]); break;
        case Op::Abs: r[i] = abs(r[in.a]); break;
        case Op::Atan2: r[i] = atan2(r[in.a], r[in.b]); break;
      }
    }
    return r[program_.size() - 1];
  }

  std::string text_;
  std::vector<Instr> program_;
};

// ---- lexical check --------------------------------------------------------------------
using Token = detail::ExpressionToken;

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Bounds on what reaches GiNaC: its parser, its evaluator and the compiler below recurse once
// per nesting level, so a deep text (8000 nested parentheses, sin(sin(...)) 7000 deep)
// overflowed the stack. Real formulas stay far below both.
constexpr std::size_t kMaxExpressionLength = 10000;  // characters
constexpr std::size_t kMaxNesting = 100;             // parentheses open at once

// The size limits: nesting depth and length.
void check_limits(const std::string& s) {
  std::size_t depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] == '(' && ++depth > kMaxNesting)
      throw ExpressionError("parentheses nested too deep (at most " + std::to_string(kMaxNesting) + " levels)", i);
    else if (s[i] == ')' && depth > 0)
      --depth;
  if (s.size() > kMaxExpressionLength)
    throw ExpressionError("the expression is too long (" + std::to_string(s.size()) + " characters; at most " +
                              std::to_string(kMaxExpressionLength) + ")",
                          kMaxExpressionLength);
}

bool is_variable_or_constant(const std::string& name) { return name == "x" || name == "y" || name == "pi" || name == "e"; }

// The arity of a call whose '(' is at j (GiNaC's reader would take "f()" for any arity and crash).
void check_arity(const std::string& s, const std::string& name, std::size_t j, std::size_t start) {
  const std::size_t n = s.size();
  int depth = 0, args = 1;
  bool empty = true;
  for (std::size_t k = j; k < n; ++k) {
    const char ch = s[k];
    if (ch == '(') {
      if (depth++ > 0) empty = false;
    } else if (ch == ')') {
      if (--depth == 0) break;
      empty = false;
    } else if (ch == ',' && depth == 1) {
      ++args;
    } else if (!std::isspace(static_cast<unsigned char>(ch))) {
      empty = false;
    }
  }
  const int arity = (name == "pow" || name == "atan2") ? 2 : 1;
  if (depth == 0 && (empty || args != arity))
    throw ExpressionError("function \"" + name + "\" takes " + std::to_string(arity) + (arity == 1 ? " argument" : " arguments") +
                              ", got " + std::to_string(empty ? 0 : args),
                          start);
}

// An identifier at i: a known function followed by '(' with its arity, or x, y, pi, e.
std::size_t scan_identifier(const std::string& s, std::size_t i, std::vector<Token>& tokens) {
  const std::size_t n = s.size(), start = i;
  while (i < n && ident_char(s[i])) ++i;
  std::string name = s.substr(start, i - start);
  std::size_t j = i;
  while (j < n && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
  if (j < n && s[j] == '(') {
    if (!function_names().count(name)) {
      if (is_variable_or_constant(name))
        throw ExpressionError("\"" + name + "\" is not a function (missing '*' before '('?)", start);
      throw ExpressionError("unknown function \"" + name + "\"", start);
    }
    check_arity(s, name, j, start);
  } else if (!is_variable_or_constant(name)) {
    if (function_names().count(name))
      throw ExpressionError("function \"" + name + "\" needs its argument in parentheses", start);
    throw ExpressionError("unknown identifier \"" + name + "\" (the variables are x and y, the constants pi and e)", start);
  }
  tokens.push_back({std::move(name), start});
  return i;
}

// A number at i: digits, an optional fraction and exponent, within the range of double.
std::size_t scan_number(const std::string& s, std::size_t i, std::vector<Token>& tokens) {
  const std::size_t n = s.size(), start = i;
  while (i < n && digit(s[i])) ++i;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && digit(s[i])) ++i;
  }
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < n && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < n && digit(s[j])) {
      i = j;
      while (i < n && digit(s[i])) ++i;
    }
  }
  if (i < n && (s[i] == '.' || digit(s[i])))
    throw ExpressionError("malformed number \"" + s.substr(start, i + 1 - start) + "\"", start);
  // GiNaC reads numbers exactly: 1E666666666 would be an integer of 666 million digits
  // (found by fuzzing: a hang); beyond double's range a number is refused
  const std::string number = s.substr(start, i - start);
  const std::size_t e_at = number.find_first_of("eE");
  if (number.size() > 400 || (e_at != std::string::npos && std::fabs(std::atof(number.c_str() + e_at + 1)) > 400) ||
      !std::isfinite(std::strtod(number.c_str(), nullptr)))
    throw ExpressionError("number \"" + number.substr(0, 40) + "\" is out of the range of double precision", start);
  if (i < n && ident_start(s[i]))
    throw ExpressionError("missing operator between \"" + s.substr(start, i - start) + "\" and \"" + s[i] + "...\" (write a '*')",
                          i);
  tokens.push_back({number, start});
  return i;
}

// Splits the text into tokens and rejects what GiNaC would report without a position.
std::vector<Token> lexical_check(const std::string& s) {
  check_limits(s);
  std::vector<Token> tokens;
  std::vector<std::size_t> open;
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (ident_start(c)) {
      i = scan_identifier(s, i, tokens);
    } else if (digit(c) || (c == '.' && i + 1 < n && digit(s[i + 1]))) {
      i = scan_number(s, i, tokens);
    } else if (c == '(' || c == ')' || c == '+' || c == '-' || c == '*' || c == '/' || c == '^' || c == ',') {
      if (c == '*' && i + 1 < n && s[i + 1] == '*') throw ExpressionError("\"**\" is not an operator: write ^ for powers", i);
      if (c == '(') open.push_back(i);
      if (c == ')') {
        if (open.empty()) throw ExpressionError("unmatched ')'", i);
        open.pop_back();
      }
      tokens.push_back({std::string(1, c), i});
      ++i;
    } else {
      if (static_cast<unsigned char>(c) >= 0x80)
        throw ExpressionError("unexpected non-ASCII character (only ASCII is accepted)", i);
      throw ExpressionError(std::string("unexpected character '") + c + "'", i);
    }
  }
  if (!open.empty()) throw ExpressionError("unmatched '('", open.back());
  if (tokens.empty()) throw ExpressionError("empty expression", 0);
  return tokens;
}

// GiNaC's parser reads a sign that follows a binary operator as applying to the whole rest
// of the (parenthesised) expression: "2*-x + 1" becomes 2*(-x + 1) and "x^-2*y" becomes
// x^(-2*y). To keep the usual convention (the sign applies to the next factor, including
// its powers: x*-y^2 = x*(-(y^2))) such operands are wrapped in parentheses before GiNaC
// sees the text. This is a token-level rewrite, not a parser: the grammar stays GiNaC's.
bool is_operand_end(const std::vector<Token>& t, std::size_t k) {
  const std::string& x = t[k].text;
  if (x == ")") return true;
  if (digit(x[0]) || x[0] == '.') return true;
  if (ident_start(x[0])) return !(k + 1 < t.size() && t[k + 1].text == "(");
  return false;
}

std::size_t matching_paren(const std::vector<Token>& t, std::size_t open) {
  int depth = 0;
  for (std::size_t k = open; k < t.size(); ++k) {
    if (t[k].text == "(") ++depth;
    if (t[k].text == ")" && --depth == 0) return k;
  }
  return t.size() - 1;
}

// End (exclusive) of the signed factor starting at token i: signs, an atom, ^ factor.
std::size_t factor_end(const std::vector<Token>& t, std::size_t i) {
  while (i < t.size() && (t[i].text == "+" || t[i].text == "-")) ++i;
  if (i >= t.size()) return i;
  if (t[i].text == "(") {
    i = matching_paren(t, i) + 1;
  } else if (ident_start(t[i].text[0]) && i + 1 < t.size() && t[i + 1].text == "(") {
    i = matching_paren(t, i + 1) + 1;
  } else if (digit(t[i].text[0]) || t[i].text[0] == '.' || ident_start(t[i].text[0])) {
    ++i;
  } else {
    return i;  // malformed: GiNaC will report it
  }
  if (i < t.size() && t[i].text == "^") return factor_end(t, i + 1);
  return i;
}

// A sign that opens the text or a group ('(' or ',') is grouped with its factor too: GiNaC
// reads "--2+3" as -(-2+3) = -1.
std::string with_signed_factors_grouped(const std::vector<Token>& t, std::size_t begin, std::size_t end,
                                        bool at_text_start = false) {
  std::string out;
  const auto is_sign = [&t](std::size_t k) { return t[k].text == "+" || t[k].text == "-"; };
  std::size_t first = begin;
  if (at_text_start && begin < end && is_sign(begin)) {
    first = std::min(factor_end(t, begin), end);
    out += "( " + with_signed_factors_grouped(t, begin, first) + ") ";
  }
  for (std::size_t k = first; k < end; ++k) {
    out += t[k].text;
    out += ' ';
    const std::string& x = t[k].text;
    const bool opens = x == "(" || x == ",";
    const bool binary = x == "*" || x == "/" || x == "^" || ((x == "+" || x == "-") && k > begin && is_operand_end(t, k - 1));
    if ((binary || opens) && k + 1 < end && is_sign(k + 1)) {
      const std::size_t e = std::min(factor_end(t, k + 1), end);
      out += "( " + with_signed_factors_grouped(t, k + 1, e) + ") ";
      k = e - 1;
    }
  }
  return out;
}

// GiNaC reports no column (always 0), but its lexer has consumed the offending token (plus
// look-ahead) when it throws: locate that token backwards from the stream position.
std::size_t locate(const std::vector<Token>& tokens, std::size_t consumed, const std::string& got, std::size_t length) {
  if (got.empty() || got == "EOF") return length;
  for (auto it = tokens.rbegin(); it != tokens.rend(); ++it)
    if (it->pos < consumed && it->text == got) return it->pos;
  for (auto it = tokens.rbegin(); it != tokens.rend(); ++it)
    if (it->pos < consumed) return it->pos;
  return 0;
}

std::string clean_ginac_message(const std::string& what, std::string* got) {
  std::string m = what.substr(0, what.find('\n'));
  const std::string colon = "column 0: ";
  if (auto p = m.find(colon); p != std::string::npos) m = m.substr(p + colon.size());
  if (auto p = m.find("got: "); p != std::string::npos) {
    std::string g = m.substr(p + 5);
    if (g.size() >= 2 && g.front() == '"' && g.back() == '"') g = g.substr(1, g.size() - 2);
    *got = g;
  } else if (auto q = m.find("function \""); q != std::string::npos) {
    const std::size_t b = q + 10, end = m.find('"', b);
    if (end != std::string::npos) *got = m.substr(b, end - b);
  }
  return m;
}

// ---- GiNaC tree -> program ------------------------------------------------------------
class Compiler {
 public:
  Compiler(const GiNaC::symbol& x, const GiNaC::symbol& y, const std::vector<Token>& tokens)
      : x_(x), y_(y), tokens_(tokens) {}

  std::vector<Instr> finish(const GiNaC::ex& e) {
    const int r = compile(e);
    if (r != static_cast<int>(program_.size()) - 1) {  // shared result: copy to the end
      Instr in{Op::MulC};
      in.a = r;
      in.k = 1.0;
      program_.push_back(in);
    }
    return std::move(program_);
  }

 private:
  int emit(Instr in) {
    program_.push_back(in);
    return static_cast<int>(program_.size()) - 1;
  }
  int constant(double v) {
    if (!std::isfinite(v)) throw ExpressionError("a constant subexpression is not finite", 0);
    Instr in{Op::Const};
    in.k = v;
    return emit(in);
  }
  int unary(Op op, int a) {
    Instr in{op};
    in.a = a;
    return emit(in);
  }
  int binary(Op op, int a, int b) {
    Instr in{op};
    in.a = a;
    in.b = b;
    return emit(in);
  }
  std::size_t position_of(const std::string& name) const {
    for (const Token& t : tokens_)
      if (t.text == name) return t.pos;
    return 0;
  }

  static bool real_numeric(const GiNaC::ex& e, double* v) {
    if (!GiNaC::is_a<GiNaC::numeric>(e)) return false;
    const GiNaC::numeric& num = GiNaC::ex_to<GiNaC::numeric>(e);
    if (!num.is_real()) return false;
    *v = num.to_double();
    return true;
  }

  int compile(const GiNaC::ex& e) {
    if (auto it = memo_.find(e); it != memo_.end()) return it->second;
    const int r = compile_node(e);
    memo_.emplace(e, r);
    return r;
  }

  int compile_node(const GiNaC::ex& e) {
    using namespace GiNaC;
    if (is_a<symbol>(e)) {
      if (e.is_equal(x_)) return unary(Op::X, -1);
      if (e.is_equal(y_)) return unary(Op::Y, -1);
      throw ExpressionError("unknown symbol", 0);
    }
    if (!e.has(x_) && !e.has(y_)) {  // constant subexpression: fold
      double v;
      const ex f = evalf(e);
      if (real_numeric(f, &v)) return constant(v);
      throw ExpressionError("constant subexpression \"" + to_string(e) + "\" is not a real number", 0);
    }
    if (is_a<add>(e)) return compile_sum(e);
    if (is_a<mul>(e)) return compile_product(e);
    if (is_a<power>(e)) return compile_power(e);
    if (is_a<function>(e)) {
      const std::string name = ex_to<function>(e).get_name();
      if (name == "atan2" && e.nops() == 2) return binary(Op::Atan2, compile(e.op(0)), compile(e.op(1)));
      if (auto it = unary_functions().find(name); it != unary_functions().end() && e.nops() == 1)
        return unary(it->second, compile(e.op(0)));
      throw ExpressionError("function \"" + name + "\" is not supported", position_of(name));
    }
    throw ExpressionError("unsupported subexpression \"" + to_string(e) + "\"", 0);
  }

  // The terms, their numeric constants summed into one AddC.
  int compile_sum(const GiNaC::ex& e) {
    int acc = -1;
    double c = 0;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      double v;
      if (real_numeric(e.op(i), &v)) {
        c += v;
        continue;
      }
      const int t = compile(e.op(i));
      acc = acc < 0 ? t : binary(Op::Add, acc, t);
    }
    if (!std::isfinite(c)) throw ExpressionError("a constant in \"" + to_string(e) + "\" overflows a double", 0);
    if (c != 0) {
      Instr in{Op::AddC};
      in.a = acc;
      in.k = c;
      acc = emit(in);
    }
    return acc;
  }

  // The factors, numeric constants multiplied into one MulC, factors b^(-p) in a denominator
  // (one reciprocal instead of several).
  int compile_product(const GiNaC::ex& e) {
    int num = -1, den = -1;
    double c = 1;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      const GiNaC::ex f = e.op(i);
      double v;
      if (real_numeric(f, &v)) {
        c *= v;
        continue;
      }
      if (GiNaC::is_a<GiNaC::power>(f) && real_numeric(f.op(1), &v) && v < 0 && (f.op(0).has(x_) || f.op(0).has(y_))) {
        const int t = compile(GiNaC::pow(f.op(0), -f.op(1)));
        den = den < 0 ? t : binary(Op::Mul, den, t);
        continue;
      }
      const int t = compile(f);
      num = num < 0 ? t : binary(Op::Mul, num, t);
    }
    if (!std::isfinite(c)) throw ExpressionError("a constant in \"" + to_string(e) + "\" overflows a double", 0);
    if (num < 0) num = constant(1.0);
    if (den >= 0) num = binary(Op::Div, num, den);
    if (c != 1) {
      Instr in{Op::MulC};
      in.a = num;
      in.k = c;
      num = emit(in);
    }
    return num;
  }

  // b^p: integer powers, square roots, real powers; c^g = exp(g log c); else the jet power.
  int compile_power(const GiNaC::ex& e) {
    const GiNaC::ex base = e.op(0), expo = e.op(1);
    double p;
    if (real_numeric(expo, &p)) {
      const int b = compile(base);
      if (p == std::nearbyint(p) && std::fabs(p) <= 1024) {
        Instr in{Op::PowI};
        in.a = b;
        in.n = static_cast<int>(p);
        return emit(in);
      }
      if (p == 0.5) return unary(Op::Sqrt, b);
      if (p == -0.5) return binary(Op::Div, constant(1.0), unary(Op::Sqrt, b));
      Instr in{Op::PowD};
      in.a = b;
      in.k = p;
      return emit(in);
    }
    if (!base.has(x_) && !base.has(y_)) {
      double c;
      if (!real_numeric(GiNaC::evalf(base), &c) || !(c > 0))
        throw ExpressionError("power \"" + to_string(e) + "\" has a base that is not a positive constant", 0);
      Instr in{Op::MulC};
      in.a = compile(expo);
      in.k = std::log(c);
      return unary(Op::Exp, emit(in));
    }
    return binary(Op::PowJ, compile(base), compile(expo));
  }

  static std::string to_string(const GiNaC::ex& e) {
    std::ostringstream os;
    os << e;
    std::string t = os.str();
    if (t.size() > 60) t = t.substr(0, 57) + "...";
    return t;
  }

  const GiNaC::symbol& x_;
  const GiNaC::symbol& y_;
  const std::vector<Token>& tokens_;
  std::vector<Instr> program_;
  std::map<GiNaC::ex, int, GiNaC::ex_is_less> memo_;
};

}  // namespace

std::unique_ptr<SmoothFunction> parse_expression(const std::string& text) {
  const std::vector<Token> tokens = lexical_check(text);
  detail::check_constant_powers(tokens, detail::SignGrouping::NextFactor);
  // GiNaC's expression objects share global state (reference counts, flyweights): one
  // parse at a time. The compiled program does not touch GiNaC, so evaluation is lock-free.
  static std::mutex ginac_mutex;
  const std::lock_guard<std::mutex> lock(ginac_mutex);
  GiNaC::symbol x("x"), y("y");
  GiNaC::symtab table;
  table["x"] = x;
  table["y"] = y;
  table["pi"] = GiNaC::Pi;
  table["e"] = GiNaC::exp(GiNaC::ex(1));
  GiNaC::prototype_table funcs = GiNaC::get_default_reader();
  // "ln" = GiNaC's own "log" entry (GiNaC 1.8 stores function serials in this table, not
  // callable readers, so the entry is copied rather than written).
  if (auto it = funcs.find(GiNaC::prototype("log", 1)); it != funcs.end()) funcs[GiNaC::prototype("ln", 1)] = it->second;
  GiNaC::ex e;
  bool parsed = false;
  try {
    GiNaC::parser parse(table, true, funcs);
    e = parse(with_signed_factors_grouped(tokens, 0, tokens.size(), true));
    parsed = true;
  } catch (const GiNaC::pole_error& err) {
    throw ExpressionError(std::string("the expression is singular (") + err.what() + ")", 0);
  } catch (const std::exception&) {
    // syntax error: parse the text as typed below, to locate the error in it
  }
  std::istringstream in(text);
  // the text as typed groups signs differently: its powers are bounded too before GiNaC reads it
  if (!parsed) detail::check_constant_powers(tokens, detail::SignGrouping::RestOfGroup);
  if (!parsed) try {
    GiNaC::parser parse(table, true, funcs);
    e = parse(in);
  } catch (const GiNaC::pole_error& err) {
    throw ExpressionError(std::string("the expression is singular (") + err.what() + ")", 0);
  } catch (const std::exception& err) {
    in.clear();
    const std::streamoff consumed = in.tellg();
    std::string got;
    std::string msg = clean_ginac_message(err.what(), &got);
    if (msg.find("power should have exactly 2 operands") != std::string::npos) {
      msg = "chained power a^b^c is ambiguous: write (a^b)^c or a^(b^c)";
      got = "^";
    }
    const std::size_t c = consumed < 0 ? text.size() : static_cast<std::size_t>(consumed);
    throw ExpressionError(msg, locate(tokens, c, got, text.size()));
  }
  if (!parsed) throw ExpressionError("the expression could not be parsed", 0);
  Compiler compiler(x, y, tokens);
  std::vector<Instr> program;
  try {
    program = compiler.finish(e);
  } catch (const GiNaC::pole_error& err) {
    throw ExpressionError(std::string("the expression is singular (") + err.what() + ")", 0);
  } catch (const std::runtime_error& err) {
    // CLN's floating-point exceptions (underflow, overflow) while GiNaC folds a constant, e.g.
    // a tower of signed powers 2/23^-(3^-(23^...)) whose magnitude no double bound decides.
    throw ExpressionError(std::string("a constant subexpression cannot be evaluated (") + err.what() + ")", 0);
  }
  return std::make_unique<ExpressionFunction>(text, std::move(program));
}

}  // namespace anisometric
