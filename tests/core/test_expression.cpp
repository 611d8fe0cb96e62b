// Parsed expressions: exact derivatives through GiNaC + Jet programs, positioned errors.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "anisometric/expression.hpp"
#include "anisometric/jet.hpp"

using namespace anisometric;

namespace {

void check_same(const Taylor3& a, const Taylor3& b, double tol = 1e-12) {
  auto close = [tol](double u, double v) { return std::fabs(u - v) <= tol * std::fmax(1.0, std::fabs(v)); };
  CHECK(close(a.f, b.f));
  for (int i = 0; i < 2; ++i) CHECK(close(a.d1[i], b.d1[i]));
  for (int i = 0; i < 3; ++i) CHECK(close(a.d2[i], b.d2[i]));
  for (int i = 0; i < 4; ++i) CHECK(close(a.d3[i], b.d3[i]));
}

template <class F>
void check_against(const std::string& text, F f, std::initializer_list<std::pair<double, double>> points) {
  INFO(text);
  const auto parsed = parse_expression(text);
  const AnalyticFunction<F> exact(f);
  for (auto [x, y] : points) check_same(parsed->taylor(x, y, 3), exact.taylor(x, y, 3));
}

std::size_t error_position(const std::string& text, const std::string& must_contain) {
  INFO(text);
  try {
    parse_expression(text);
  } catch (const ExpressionError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find(must_contain) != std::string::npos);
    CHECK(what.find("position " + std::to_string(e.position())) == 0);
    return e.position();
  }
  FAIL("no ExpressionError");
  return 0;
}

}  // namespace

TEST_CASE("expression: derivatives equal the jet evaluation of the same formula") {
  const auto pts = {std::pair{0.1, 0.05}, std::pair{-0.4, 0.7}, std::pair{0.93, -0.81}};
  check_against("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2", [](auto x, auto y) {
    return tanh((2.0 * x - sin(5.0 * y)) / 0.1) + x * x * x + x * y * y;
  }, pts);
  check_against("exp(x)*cos(2*y) - 3*x^2*y/(1+y^2)", [](auto x, auto y) {
    return exp(x) * cos(2.0 * y) - 3.0 * x * x * y / (1.0 + y * y);
  }, pts);
  check_against("sqrt(2 + x^2 + y) + log(3 + x*y) + ln(4+x) - 1/sqrt(5+y)", [](auto x, auto y) {
    return sqrt(2.0 + x * x + y) + log(3.0 + x * y) + log(4.0 + x) - 1.0 / sqrt(5.0 + y);
  }, pts);
  check_against("atan2(y + 2, x - 3) + atan(x*y) + asin(x/2) + acos(y/3) + abs(x - y)", [](auto x, auto y) {
    return atan2(y + 2.0, x - 3.0) + atan(x * y) + asin(x / 2.0) + acos(y / 3.0) + abs(x - y);
  }, pts);
  check_against("sinh(x) * cosh(y) + tan(x/2) + asinh(y) + acosh(2 + x^2) + atanh(y/2)", [](auto x, auto y) {
    return sinh(x) * cosh(y) + tan(x / 2.0) + asinh(y) + acosh(2.0 + x * x) + atanh(y / 2.0);
  }, pts);
  check_against("(2 + x)^(1.5) * pow(3 + y, x) + 2^x + e^y * pi + x^(-3)*0 + (1+x^2)^(-2)", [](auto x, auto y) {
    return pow(2.0 + x, 1.5) * pow(3.0 + y, x) + pow(2.0, x) + exp(y) * M_PI + pow(1.0 + x * x, -2);
  }, pts);
  // shared subexpressions and constants
  check_against("sin(x+y)^2 + cos(x+y)^2 + 0*x", [](auto x, auto) { return 0.0 * x + 1.0; }, pts);
  const auto c = parse_expression("pi * e + 1e-2 + .5");
  CHECK(c->value(0.3, 0.4) == doctest::Approx(M_PI * M_E + 0.51).epsilon(1e-15));
  CHECK(parse_expression("x")->taylor(2, 3, 3).d1[0] == 1.0);
  // operator precedence and unary minus follow the usual conventions
  CHECK(parse_expression("-x^2")->value(3, 0) == -9.0);
  CHECK(parse_expression("x^-2")->value(2, 0) == 0.25);
  CHECK(parse_expression("2*-x + x--y")->value(1, 2) == 1.0);
  // a sign after an operator applies to the next factor only (GiNaC alone would read
  // "2*-x + 1" as 2*(-x + 1) and "x^-y*2" as x^(-y*2))
  CHECK(parse_expression("2*-x + 1")->value(1, 2) == -1.0);
  CHECK(parse_expression("x^-y*2")->value(3, 2) == doctest::Approx(2.0 / 9));
  CHECK(parse_expression("1 - -x + 1")->value(1, 2) == 3.0);
  CHECK(parse_expression("x*-y^2 + 1")->value(1, 2) == -3.0);
  CHECK(parse_expression("x/-y*2")->value(1, 2) == -1.0);
  CHECK(parse_expression("exp(-x^2/0.5)*-sin(-y)")->value(1, 2) == doctest::Approx(std::exp(-2.0) * std::sin(2.0)));
  // a long expression (more instructions than the evaluator's stack buffer)
  std::string longer = "0";
  for (int k = 1; k <= 60; ++k) longer += " + sin(" + std::to_string(k) + "*x + y)";
  auto many = [](auto x, auto y) {
    decltype(x) r(0.0);
    for (int k = 1; k <= 60; ++k) r = r + sin(static_cast<double>(k) * x + y);
    return r;
  };
  check_same(parse_expression(longer)->taylor(0.3, 0.2, 3), AnalyticFunction<decltype(many)>(many).taylor(0.3, 0.2, 3));
}

TEST_CASE("expression: malformed input names the position and the problem") {
  CHECK(error_position("x + foo", "unknown identifier \"foo\"") == 4);
  CHECK(error_position("x + bar(y)", "unknown function \"bar\"") == 4);
  CHECK(error_position("x*(y+1", "unmatched '('") == 2);
  CHECK(error_position("(x + 1)) + 2", "unmatched ')'") == 7);
  CHECK(error_position("x +* y", "unexpected token") == 3);
  CHECK(error_position("2x + y", "missing operator") == 1);
  CHECK(error_position("x y", "expected EOF") == 2);
  CHECK(error_position("x + 3.4.5", "malformed number") == 4);
  CHECK(error_position("x + $", "unexpected character '$'") == 4);
  CHECK(error_position("x**2", "write ^") == 1);
  CHECK(error_position("sin x", "needs its argument") == 0);
  CHECK(error_position("y + sin(x, y)", "sin") == 4);
  CHECK(error_position("x + 1 +", "unexpected token") == 7);
  CHECK(error_position("   ", "empty") == 0);
  CHECK(error_position("x + zeta(y)", "zeta") == 4);
  CHECK(error_position("x + sin()", "takes 1 argument, got 0") == 4);
  CHECK(error_position("pow(x) + y", "takes 2 arguments, got 1") == 0);
  CHECK(error_position("2^3^2", "ambiguous") == 3);
  CHECK(error_position("x + \xc3\xa9", "non-ASCII") == 4);
  CHECK(error_position("10^400*x", "out of the range of double precision") == 2);  // at its ^
  CHECK(error_position("10^300*10^300*x", "overflows") == 0);
  CHECK_THROWS_AS(parse_expression("log(0) + x"), ExpressionError);
  CHECK_THROWS_AS(parse_expression("x + I"), ExpressionError);
}

TEST_CASE("expression: non-finite values raise a domain error, not a NaN") {
  const auto f = parse_expression("log(x) + y");
  CHECK(f->taylor(2, 0, 3).d3[0] == doctest::Approx(2.0 / 8));
  CHECK_THROWS_AS(f->taylor(-1, 0, 2), std::domain_error);
  CHECK_THROWS_AS(parse_expression("sqrt(x)")->taylor(0, 1, 1), std::domain_error);
}

TEST_CASE("expression: concurrent evaluation is consistent") {
  const auto f = parse_expression("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2");
  const Taylor3 ref = f->taylor(0.2, 0.3, 3);
  std::vector<int> ok(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      bool good = true;
      for (int i = 0; i < 2000; ++i) {
        const Taylor3 v = f->taylor(0.2, 0.3, 3);
        good = good && v.d3[3] == ref.d3[3] && v.d2[1] == ref.d2[1];
      }
      ok[t] = good;
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) CHECK(ok[t] == 1);
  // parsing concurrently is safe too
  std::vector<double> values(4, 0.0);
  threads.clear();
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&values, t] {
      for (int i = 0; i < 20; ++i) values[t] += parse_expression("sin(x)^2 + cos(x)^2 + " + std::to_string(t) + "*y")->value(0.3, 1.0);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) CHECK(values[t] == doctest::Approx(20.0 * (1 + t)));
}

TEST_CASE("expression: deep or long input is refused with a message, not a stack overflow") {
  auto nested = [](const std::string& open, int depth) {
    std::string s;
    for (int i = 0; i < depth; ++i) s += open;
    s += "x";
    for (int i = 0; i < depth; ++i) s += ")";
    return s;
  };
  // the reproducers: 8000 nested parentheses, sin(sin(...x...)) 7000 deep (SIGSEGV before)
  for (const auto& [text, limit_position] : {std::pair{nested("(", 8000), 100}, std::pair{nested("sin(", 7000), 403}}) {
    try {
      (void)parse_expression(text);
      FAIL("accepted a 7000-deep expression");
    } catch (const ExpressionError& e) {
      CHECK(std::string(e.what()).find("nested too deep") != std::string::npos);
      CHECK(e.position() == static_cast<std::size_t>(limit_position));  // the 101st '('

    }
  }
  // 100 levels are fine and evaluate correctly
  const auto f = parse_expression(nested("sin(", 99));
  double v = 0.3;
  for (int i = 0; i < 99; ++i) v = std::sin(v);
  CHECK(f->taylor(0.3, 0, 0).f == doctest::Approx(v).epsilon(1e-14));
  std::string sum = "x";
  while (sum.size() <= 10000) sum += "+x";
  CHECK_THROWS_WITH_AS(parse_expression(sum), doctest::Contains("too long"), ExpressionError);
}

TEST_CASE("expression: numbers beyond double precision are refused (an exact 1E666666666 hung GiNaC)") {
  // found by the expression fuzzer (fuzz/): "++ +6666666666666666E666666666+666.6++"
  CHECK_THROWS_WITH_AS(parse_expression("++ +6666666666666666E666666666+666.6++"), doctest::Contains("out of the range"),
                       ExpressionError);
  CHECK_THROWS_AS(parse_expression("x + 1e-500"), ExpressionError);
  CHECK_THROWS_AS(parse_expression("1e309 * x"), ExpressionError);
  CHECK(parse_expression("1e300 * x")->taylor(1, 0, 0).f == doctest::Approx(1e300));
}

TEST_CASE("expression: constant powers are bounded before GiNaC evaluates them exactly (9^+-9^26 hung it)") {
  // found by the expression fuzzer: each took > 17 s and 0.6-1.5 GB inside GiNaC's parser
  CHECK(error_position("9^+-9^26 ", "constant power \"9^+-9^26\" is out of the range of double precision") == 1);
  CHECK(error_position("(1+222++ +333333^432326632)++ +66", "\"333333^432326632\" is out of the range") == 16);
  CHECK(error_position("(1+1/2^222222222)(x)", "\"2^222222222\" is out of the range") == 6);
  // nested and signed powers, powers of negative bases, underflow, pow(), the text as typed
  CHECK(error_position("-(-9)^999*x", "out of the range") == 5);
  CHECK(error_position("x + 1/2^1075", "out of the range") == 7);
  CHECK(error_position("pow(2, 5000)*x", "out of the range") == 5);
  CHECK(error_position("2^(2^(2^5))", "out of the range") == 1);
  CHECK(error_position("2^-1*99999999(x)", "out of the range") == 1);  // GiNaC reads 2^-(1*99999999...)
  // within double's range but with an exact value of billions of bits: (2*x)^n = 2^n x^n
  CHECK(error_position("(2*x)^99999999", "too large an exponent") == 5);
  CHECK(error_position("(sqrt(2)*y)^99999999 + x", "too large an exponent") == 11);
  CHECK(error_position("((10^20+1)/10^20)^1000000*x", "too large an exponent") == 17);
  // found by the expression fuzzer: a syntax error (the trailing '-') sends the text as typed to
  // GiNaC to locate it, where "9^+- - 9^+---...-0---22-2..." is 9^(9^20): bounded whatever the
  // signs' grouping
  CHECK(error_position("(2)-(1------2+-22--22-----6-2--9^+- - 9^+----------------------------------0---22-2----+--6-----2)-",
                       "out of the range") == 32);
  // found by the expression fuzzer: GiNaC cancels the x terms of an exponent while it reads, so
  // "23^-x*8+--8-0---x*8" is the exact 23^8 and, with 80000 for 8, 3^(23^80000) (minutes in GMP):
  // an exponent whose values agree at three points is bounded as the constant it becomes
  CHECK(error_position("(20- ---3^ --------23^-exp(x)*00800000000+--080000-00---exp(x)*00800000000+080)-",
                       "out of the range") == 21);
  CHECK(error_position("2^(x - x + 5000)", "out of the range") == 1);
  CHECK(parse_expression("2^(x - x + 10)*y")->value(0, 1) == doctest::Approx(1024.0));
  CHECK(parse_expression("2^(1000*x)")->value(0.5, 0) == doctest::Approx(std::ldexp(1.0, 500)));  // not constant
  // a chain is refused by GiNaC before it evaluates anything: its own message stays
  CHECK(error_position("2^999999999^2", "chained power") == 11);
  // what stays accepted, with its value
  CHECK(parse_expression("2^1000*x")->value(1, 0) == doctest::Approx(std::ldexp(1.0, 1000)));
  CHECK(parse_expression("9^+-2*x")->value(81, 0) == doctest::Approx(1.0));
  CHECK(parse_expression("2^-3*x")->value(1, 0) == doctest::Approx(0.125));
  CHECK(parse_expression("(1+x)^100000")->value(0, 0) == doctest::Approx(1.0));
  CHECK(parse_expression("x^99999999")->value(1, 0) == doctest::Approx(1.0));
  CHECK(parse_expression("1.0000001^1000000000*x")->value(1, 0) ==
        doctest::Approx(std::exp(1e9 * std::log1p(1e-7))).epsilon(1e-9));
}

TEST_CASE("expression: constants GiNaC cannot fold (CLN underflow, huge long-float integers) are ExpressionErrors") {
  // found by the expression fuzzer: a tower of signed powers 2/23^-(3^-(23^...)); CLN throws
  // "floating point underflow" while GiNaC folds it, which reached std::terminate in the fuzzer
  const std::string tower =
      "-----+2/--------23^ -------------3^ ---------------------------23^ -----------------------------"
      "---23^ -------------3^ ---23^ ------------------------------23^ --------------------------46^ --"
      "---------------23^ -----------------23^ --------------------------------23^ -------------3^ ----"
      "23^ -----------------23^ --------------------------------23^ -------------1^ ---23^ ------------"
      "------------------23^ --------------------------23^ -------2^ ------------------------------x--x"
      "*-------------23^ -------------\ry";
  CHECK_THROWS_WITH_AS(parse_expression(tower), doctest::Contains("nested too deep in an exponent"), ExpressionError);
  // a tower within the limit is still read, and the limit names the caret that exceeds it
  CHECK(parse_expression("2^(1/2^(1/2^(1/2^x)))")->value(0, 0) == doctest::Approx(std::pow(2.0, 1 / std::sqrt(2.0))));
  CHECK(error_position("2^(2^(2^(2^(2^x))))", "nested too deep") == 13);  // the fifth caret
}

TEST_CASE("expression: a sign opening the text or a group applies to the next factor (GiNaC: --2+3 = -1)") {
  CHECK(parse_expression("--2+3+x")->value(0.5, 0) == doctest::Approx(5.5));
  CHECK(parse_expression("(--2+3)*x")->value(0.5, 0) == doctest::Approx(2.5));
  CHECK(parse_expression("-(--2+3)*x")->value(0.5, 0) == doctest::Approx(-2.5));
  CHECK(parse_expression("--x^2+1")->value(0.5, 0) == doctest::Approx(1.25));
  CHECK(parse_expression("- -2*3+x")->value(0.5, 0) == doctest::Approx(6.5));
  CHECK(parse_expression("sin(--x+1)")->value(0.5, 0) == doctest::Approx(std::sin(1.5)));
  CHECK(parse_expression("atan2(--1+x, -y)")->value(0.5, 0.25) == doctest::Approx(std::atan2(1.5, -0.25)));
  CHECK(parse_expression("pow(x, --1+1)")->value(0.5, 0) == doctest::Approx(0.25));
  CHECK(parse_expression("-x^2")->value(0.5, 0) == doctest::Approx(-0.25));
}
