// Bounds on the powers GiNaC evaluates exactly while it parses. See constant_powers.hpp.
#include "constant_powers.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "anisometric/expression.hpp"

namespace anisometric::detail {

namespace {

constexpr double kMaxLog = 709.78;            // log(DBL_MAX): |e log|b|| beyond it over- or underflows
constexpr double kMaxExactBits = 1048576.0;
constexpr int kMaxTower = 4;                  // levels of powers inside an exponent   // 2^20 bits (~315,000 digits): milliseconds for CLN
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// The values of a subexpression at three points (x, y): GiNaC cancels terms while it reads, so
// an exponent written with x can be an exact constant by the time the power is built
// ("23^(8-x*8+8*x)" is 23^8). A subexpression whose three values agree is treated as the
// constant it will become. The points avoid the special values of the supported functions.
constexpr std::size_t kSamples = 3;
using Samples = std::array<double, kSamples>;
constexpr Samples kSampleX = {0.3137, -0.5419, 0.8903}, kSampleY = {-0.7071, 0.2718, 0.6180};

Samples all(double v) { return {v, v, v}; }
template <class F>
Samples each(const Samples& a, const Samples& b, F f) {
  Samples r;
  for (std::size_t i = 0; i < kSamples; ++i) r[i] = f(a[i], b[i]);
  return r;
}
Samples negated(const Samples& a) { return each(a, a, [](double t, double) { return -t; }); }

// A subexpression: constant (no x, y) or not, its values at the sample points, bounds
// low <= |value| <= mag that hold whichever way its signs are grouped (GiNaC's reader and the
// usual convention differ: "--2+3" is -1 for GiNaC), and a bound on the bits of the exact
// numbers GiNaC keeps in it (0 for decimals: GiNaC makes them floats).
struct Value {
  bool constant = false;
  Samples v = all(kNaN);
  double bits = 0;
  double mag = kInf, low = 0;
};

struct Malformed {};  // GiNaC will report it (with its position); powers after it are never built

double literal_bits(const std::string& number) {
  if (number.find_first_of(".eE") != std::string::npos) return 0;
  return static_cast<double>(number.size()) * 3.33 + 1;
}

double times(double a, double b) { return a == 0 || b == 0 ? 0 : a * b; }  // 0 * inf = 0 for bounds
double over(double a, double b) { return a == 0 ? 0 : a / b; }             // b = 0: inf

Value constant_value(double v, double bits) { return {true, all(v), bits, std::fabs(v), std::fabs(v)}; }

// Constant as written, or as GiNaC will have made it: three finite values that agree.
bool becomes_constant(const Value& a) {
  if (a.constant) return true;
  for (double t : a.v)
    if (!std::isfinite(t) || std::fabs(t - a.v[0]) > 1e-9 * std::max(1.0, std::fabs(a.v[0]))) return false;
  return true;
}

Value sum_of(const Value& a, const Value& b, const Samples& v) {
  return {a.constant && b.constant, v, a.bits + b.bits + 1, a.mag + b.mag,
          std::max({0.0, a.low - b.mag, b.low - a.mag})};
}
Value product_of(const Value& a, const Value& b, const Samples& v) {
  return {a.constant && b.constant, v, a.bits + b.bits + 1, times(a.mag, b.mag), times(a.low, b.low)};
}
Value quotient_of(const Value& a, const Value& b, const Samples& v) {
  return {a.constant && b.constant, v, a.bits + b.bits + 1, over(a.mag, b.low), over(a.low, b.mag)};
}

// |f(a)| bounds of the functions, from those of a (conservative; inf where unbounded).
std::pair<double, double> function_bounds(const std::string& name, const Value& a) {
  constexpr double pi = std::numbers::pi;
  if (name == "exp") return {std::exp(a.mag), std::exp(-a.mag)};
  if (name == "sqrt") return {std::sqrt(a.mag), std::sqrt(a.low)};
  if (name == "abs") return {a.mag, a.low};
  if (name == "sin" || name == "cos" || name == "tanh") return {1, 0};
  if (name == "atan") return {pi / 2, 0};
  if (name == "atan2" || name == "asin" || name == "acos") return {pi, 0};
  if (name == "sinh" || name == "cosh") return {std::cosh(a.mag), 0};
  if (name == "asinh" || name == "acosh") return {std::asinh(a.mag), 0};
  if (name == "log" || name == "ln") return {std::max(std::fabs(std::log(a.low)), std::fabs(std::log(a.mag))), 0};
  return {kInf, 0};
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

  Value sum() { return sum_tail(term()); }

  Value sum_tail(Value acc) {
    while (at_sign()) {
      const bool minus = t_[k_++].text == "-";
      const Value r = operand_after_binary(&PowerChecker::term);
      acc = sum_of(acc, r, each(acc.v, r.v, [minus](double a, double b) { return minus ? a - b : a + b; }));
    }
    return acc;
  }

  Value term() {
    Value acc = power();
    while (at("*") || at("/")) {
      const bool divide = t_[k_++].text == "/";
      const Value r = operand_after_binary(&PowerChecker::power);
      acc = divide ? quotient_of(acc, r, each(acc.v, r.v, std::divides<double>()))
                   : product_of(acc, r, each(acc.v, r.v, std::multiplies<double>()));
    }
    return acc;
  }

  // GiNaC's own reader applies a sign after a binary operator to the rest of the group.
  Value operand_after_binary(Value (PowerChecker::*next)()) {
    if (grouping_ == SignGrouping::RestOfGroup && at_sign()) return signed_rest();
    return (this->*next)();
  }

  // GiNaC's unary sign: s_1 ... s_k T R (T a term, R the rest of the sum) reads
  // s_1 (0 s_2 (... (0 s_k T R))), i.e. s_1...s_(k-1) (s_k T + R).
  Value signed_rest() {
    bool outer = false, last = false;
    while (at_sign()) {
      outer ^= last;
      last = t_[k_++].text == "-";
    }
    Value first = term();
    if (last) first.v = negated(first.v);
    Value r = sum_tail(first);
    if (outer) r.v = negated(r.v);
    return r;
  }

  Value power() {
    bool minus = false;
    while (at_sign()) minus ^= t_[k_++].text == "-";
    const std::size_t begin = k_;
    Value r = primary();
    if (at("^")) {
      const std::size_t caret = k_++;
      // a tower of exponents: CLN folds it in long floats whose integer parts it may try to
      // allocate in full (a fuzzer-found 20-level tower asked for 2^59 bytes)
      if (++tower_ > kMaxTower)
        throw ExpressionError("powers nested too deep in an exponent (at most " + std::to_string(kMaxTower) +
                                  " levels)",
                              t_[caret].pos);
      Value p;
      if (at_sign()) p = grouping_ == SignGrouping::RestOfGroup ? signed_rest() : power();
      else p = primary();
      --tower_;
      if (at("^")) return chain();
      r = bounded_power(r, p, begin, caret);
    }
    if (minus) r.v = negated(r.v);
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
      return constant_value(std::strtod(s.c_str(), nullptr), literal_bits(s));
    }
    if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) throw Malformed{};
    ++k_;
    if (s == "x" || s == "y") {
      Value v;
      v.v = s == "x" ? kSampleX : kSampleY;
      return v;
    }
    if (s == "pi") return constant_value(std::numbers::pi, 2);
    if (s == "e" && !at("(")) return constant_value(std::numbers::e, 2);
    return call(s);
  }

  Value call(const std::string& name) {
    const std::size_t begin = k_ - 1;
    expect("(");
    Value a = sum(), b = constant_value(0, 0);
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
    const auto [mag, low] = function_bounds(name, a);
    const Samples v = each(a.v, b.v, [&name](double s, double t) { return function_value(name, s, t); });
    return {a.constant && b.constant, v, a.bits + b.bits + 1, mag, low};
  }

  // b^p: refused when both are (or become) constant and the value leaves double precision,
  // or when GiNaC's exact power (bits(b) times the integer part of |p|, bounded whichever way
  // the signs group) would be too large.
  Value bounded_power(const Value& b, const Value& p, std::size_t begin, std::size_t op) {
    const bool constant_base = becomes_constant(b), constant_exponent = becomes_constant(p);
    const double p_mag = p.constant ? p.mag : constant_exponent ? std::fabs(p.v[0]) : kInf;
    const double e = constant_exponent ? std::max(1.0, std::ceil(p_mag)) : 1.0;
    const double bits = (b.bits == 0 ? 0 : b.bits * e) + p.bits + 1;
    const double up = std::max(b.mag, over(1, b.low)), down = std::min(b.low, over(1, b.mag));
    const Samples v = each(b.v, p.v, [](double s, double t) { return std::pow(s, t); });
    Value r{b.constant && p.constant, v, bits, std::pow(up, e), b.mag == 0 ? 0 : std::pow(down, e)};
    const double b0 = b.v[0], p0 = p.v[0];
    if (constant_base && constant_exponent && b0 != 0 && std::fabs(p0 * std::log(std::fabs(b0))) > kMaxLog)
      throw ExpressionError("the constant power \"" + text(begin) + "\" is out of the range of double precision",
                            t_[op].pos);
    if (!(bits <= kMaxExactBits))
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
  int tower_ = 0;  // levels of exponents being parsed
};

}  // namespace

void check_constant_powers(const std::vector<ExpressionToken>& tokens, SignGrouping grouping) {
  PowerChecker(tokens, grouping).run();
}

}  // namespace anisometric::detail
