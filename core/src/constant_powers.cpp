// Bounds on the powers GiNaC evaluates exactly while it parses. See constant_powers.hpp.
#include "constant_powers.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "anisometric/expression.hpp"

namespace anisometric::detail {

namespace {

constexpr double kMaxLog = 709.78;            // log(DBL_MAX): |e log|b|| beyond it over- or underflows
constexpr double kMaxExactBits = 1048576.0;   // 2^20 bits (~315,000 digits): milliseconds for CLN
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// A subexpression: constant (no x, y) or not, its value in double when constant, and a bound
// on the bits of the exact numbers GiNaC keeps in it (0 for decimals: GiNaC makes them floats).
struct Value {
  bool constant = false;
  double v = kNaN;
  double bits = 0;
};

struct Malformed {};  // GiNaC will report it (with its position); powers after it are never built

double literal_bits(const std::string& number) {
  if (number.find_first_of(".eE") != std::string::npos) return 0;
  return static_cast<double>(number.size()) * 3.33 + 1;
}

double function_value(const std::string& name, double a, double b) {
  static const std::map<std::string, double (*)(double)> unary = {
      {"exp", [](double t) { return std::exp(t); }},     {"log", [](double t) { return std::log(t); }},
      {"ln", [](double t) { return std::log(t); }},      {"sqrt", [](double t) { return std::sqrt(t); }},
      {"sin", [](double t) { return std::sin(t); }},     {"cos", [](double t) { return std::cos(t); }},
      {"tan", [](double t) { return std::tan(t); }},     {"sinh", [](double t) { return std::sinh(t); }},
      {"cosh", [](double t) { return std::cosh(t); }},   {"tanh", [](double t) { return std::tanh(t); }},
      {"asin", [](double t) { return std::asin(t); }},   {"acos", [](double t) { return std::acos(t); }},
      {"atan", [](double t) { return std::atan(t); }},   {"asinh", [](double t) { return std::asinh(t); }},
      {"acosh", [](double t) { return std::acosh(t); }}, {"atanh", [](double t) { return std::atanh(t); }},
      {"abs", [](double t) { return std::fabs(t); }}};
  if (name == "atan2") return std::atan2(a, b);
  if (auto it = unary.find(name); it != unary.end()) return it->second(a);
  return kNaN;
}

Value combine(const Value& a, const Value& b, double v) {
  return {a.constant && b.constant, v, a.bits + b.bits + 1};
}

// Recursive descent over GiNaC's grammar: sum of terms, term of powers, power = signs,
// primary, at most one '^' (a chain a^b^c is refused by GiNaC before it evaluates).
class PowerChecker {
 public:
  PowerChecker(const std::vector<ExpressionToken>& t, SignGrouping g) : t_(t), grouping_(g) {}

  void run() {
    try {
      (void)sum();
    } catch (const Malformed&) {
    }
  }

 private:
  bool at(const char* s) const { return k_ < t_.size() && t_[k_].text == s; }
  bool at_sign() const { return at("+") || at("-"); }
  void expect(const char* s) {
    if (!at(s)) throw Malformed{};
    ++k_;
  }

  Value sum() {
    Value acc = term();
    while (at_sign()) {
      const bool minus = t_[k_++].text == "-";
      const Value r = operand_after_binary(&PowerChecker::term);
      acc = combine(acc, r, minus ? acc.v - r.v : acc.v + r.v);
    }
    return acc;
  }

  Value term() {
    Value acc = power();
    while (at("*") || at("/")) {
      const bool divide = t_[k_++].text == "/";
      const Value r = operand_after_binary(&PowerChecker::power);
      acc = combine(acc, r, divide ? acc.v / r.v : acc.v * r.v);
    }
    return acc;
  }

  // GiNaC's own reader applies a sign after a binary operator to the rest of the group.
  Value operand_after_binary(Value (PowerChecker::*next)()) {
    if (grouping_ == SignGrouping::RestOfGroup && at_sign()) return signed_rest();
    return (this->*next)();
  }

  Value signed_rest() {
    bool minus = false;
    while (at_sign()) minus ^= t_[k_++].text == "-";
    Value r = sum();
    if (minus) r.v = -r.v;
    return r;
  }

  Value power() {
    bool minus = false;
    while (at_sign()) minus ^= t_[k_++].text == "-";
    const std::size_t begin = k_;
    Value r = primary();
    if (at("^")) {
      const std::size_t caret = k_++;
      Value p;
      if (at_sign()) p = grouping_ == SignGrouping::RestOfGroup ? signed_rest() : power();
      else p = primary();
      if (at("^")) return chain();
      r = bounded_power(r, p, begin, caret);
    }
    if (minus) r.v = -r.v;
    return r;
  }

  Value chain() {  // a^b^c: GiNaC parses the operands (their own powers count), then refuses
    while (at("^")) {
      ++k_;
      if (at_sign()) (void)power();
      else (void)primary();
    }
    return {};
  }

  Value primary() {
    if (k_ >= t_.size()) throw Malformed{};
    const std::string& s = t_[k_].text;
    if (s == "(") {
      ++k_;
      const Value r = sum();
      expect(")");
      return r;
    }
    if (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '.') {
      ++k_;
      return {true, std::strtod(s.c_str(), nullptr), literal_bits(s)};
    }
    if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) throw Malformed{};
    ++k_;
    if (s == "x" || s == "y") return {false, kNaN, 0};
    if (s == "pi") return {true, std::numbers::pi, 2};
    if (s == "e" && !at("(")) return {true, std::numbers::e, 2};
    return call(s);
  }

  Value call(const std::string& name) {
    const std::size_t begin = k_ - 1;
    expect("(");
    Value a = sum(), b{true, 0, 0};
    const bool two = at(",");
    if (two) {
      const std::size_t comma = k_++;
      b = sum();
      if (name == "pow") {
        expect(")");
        return bounded_power(a, b, begin, comma);
      }
    }
    expect(")");
    Value r = combine(a, b, function_value(name, a.v, b.v));
    r.bits = a.bits + (two ? b.bits : 0) + 1;
    return r;
  }

  // b^p: refused when both are constant and the value leaves double precision, or when
  // GiNaC's exact power (bits(b) times the integer part of p) would be too large.
  Value bounded_power(const Value& b, const Value& p, std::size_t begin, std::size_t op) {
    const double magnitude = p.constant ? std::max(1.0, std::ceil(std::fabs(p.v))) : 1.0;
    Value r{b.constant && p.constant, std::pow(b.v, p.v), b.bits * magnitude + p.bits + 1};
    if (b.constant && p.constant && std::isfinite(b.v) && std::isfinite(p.v) && b.v != 0 &&
        std::fabs(p.v * std::log(std::fabs(b.v))) > kMaxLog)
      throw ExpressionError("the constant power \"" + text(begin) + "\" is out of the range of double precision",
                            t_[op].pos);
    if (!(r.bits <= kMaxExactBits))
      throw ExpressionError("the power \"" + text(begin) +
                                "\" has too large an exponent (its exact value would exceed 2^20 bits)",
                            t_[op].pos);
    return r;
  }

  std::string text(std::size_t begin) const {
    std::string s;
    for (std::size_t i = begin; i < k_ && s.size() <= 40; ++i) s += t_[i].text;
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
  }

  const std::vector<ExpressionToken>& t_;
  SignGrouping grouping_;
  std::size_t k_ = 0;
};

}  // namespace

void check_constant_powers(const std::vector<ExpressionToken>& tokens, SignGrouping grouping) {
  PowerChecker(tokens, grouping).run();
}

}  // namespace anisometric::detail
