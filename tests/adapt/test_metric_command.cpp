// `anisometric metric`: the shape matrix of one point as JSON, and clear refusals.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#ifdef ANISOMETRIC_EXE
namespace {

using anisometric::test::Run;
Run metric(const std::string& args) {
  static const auto tmp = anisometric::test::process_tmp("metric");
  return anisometric::test::run_anisometric("metric " + args, tmp);
}

nlohmann::json parse_ok(const Run& r) {
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("metric command: reference polynomials, JSON layout") {
  // x^3 - 3xy^2: f_xxx = 6, f_xyy = -6 -> h = Id
  auto j = parse_ok(metric("--norm L2 --degree 2 --derivatives 6,0,-6,0"));
  CHECK(j["matrix"][0][0].get<double>() == doctest::Approx(1.0));
  CHECK(j["matrix"][0][1].get<double>() == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(j["matrix"][1][0] == j["matrix"][0][1]);
  CHECK(j["matrix"][1][1].get<double>() == doctest::Approx(1.0));
  CHECK(j["det"].get<double>() == doctest::Approx(1.0));
  // x^3 + 3xy^2 -> 2^(1/3) Id
  j = parse_ok(metric("--norm Lp --p 2 --degree 2 --derivatives 6,0,6,0"));
  CHECK(j["eigenvalues"][0].get<double>() == doctest::Approx(std::cbrt(2.0)));
  CHECK(j["eigenvalues"][1].get<double>() == doctest::Approx(std::cbrt(2.0)));
  // H1-P1 of x^2 (f_xx = 2): M_2 = 4 [pi]^2 = diag(4, 0), capped at alpha = 10 -> diag(4, 0.04)
  j = parse_ok(metric("--norm H1 --degree 1 --derivatives 2,0,0 --alpha 10"));
  CHECK(j["eigenvalues"][0].get<double>() == doctest::Approx(4.0));
  CHECK(j["eigenvalues"][1].get<double>() == doctest::Approx(0.04));
  // x^2 y with the thesis' absolute floor: bounded, >= floor Id
  j = parse_ok(metric("--norm L2 --degree 2 --derivatives 0,2,0,0 --floor 0.1"));
  CHECK(j["eigenvalues"][1].get<double>() >= 0.1 * (1 - 1e-12));
  CHECK(std::isfinite(j["eigenvalues"][0].get<double>()));
  // x^2 y without any limit: no bounded optimum exists, the safety net cond <= 1e12 applies
  j = parse_ok(metric("--norm L2 --degree 2 --derivatives 0,2,0,0"));
  const double l1 = j["eigenvalues"][0].get<double>(), l2 = j["eigenvalues"][1].get<double>();
  CHECK(l2 > 0);
  CHECK(l1 / l2 <= 1e12 * (1 + 1e-9));
}

TEST_CASE("metric command: bad arguments give a non-zero exit and a one-line reason") {
  const char* bad[][2] = {
      {"--norm L7 --degree 1 --derivatives 1,0,1", "unknown norm"},
      {"--norm L2 --degree 3 --derivatives 1,0,1", "degree"},
      {"--norm L2 --degree 2 --derivatives 1,0,1", "needs 4 values"},
      {"--norm L2 --degree 1 --derivatives 1,x,1", "not a number"},
      {"--norm L2 --degree 1 --derivatives 1,nan,1", "not finite"},
      {"--norm L2 --p 3 --degree 1 --derivatives 1,0,1", "conflicts"},
      {"--norm H1 --degree 1 --derivatives 1,0,1 --alpha 0.5", "alpha"},
      {"--norm H1 --degree 1 --derivatives 1,0,1 --floor 1", "Lp norms only"},
      {"--degree 1 --derivatives 1,0,1", "--norm"},
      {"--norm L2 --degree 1 --derivatives 1,0,1 --bogus", "bogus"},
  };
  for (const auto& b : bad) {
    const Run r = metric(b[0]);
    INFO(b[0] << "\n" << r.out << r.err);
    CHECK(r.status != 0);
    CHECK(r.out.empty());
    CHECK(r.err.find(b[1]) != std::string::npos);
    CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
  }
}
#endif
