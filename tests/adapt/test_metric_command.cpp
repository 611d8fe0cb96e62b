// `anisometric metric`: the shape matrix of one point as JSON, and clear refusals.
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../core/ellipse_brute_force.hpp"
#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/shape_matrix.hpp"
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

TEST_CASE("metric command, degree 3: reference quartics against closed forms and a brute force") {
  using anisometric::Quartic;
  auto eig = [](const nlohmann::json& j, int k) { return j["eigenvalues"][k].get<double>(); };
  // x^4 (f_xxxx = 24): Lambda = {|x| <= 1}; no limit -> the safety net floor 1e-12: diag(1, 1e-12)
  auto j = parse_ok(metric("--norm L2 --degree 3 --derivatives 24,0,0,0,0"));
  CHECK(eig(j, 0) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(eig(j, 1) == doctest::Approx(1e-12).epsilon(1e-6));
  // x^2 y^2 (f_xxyy = 4) and (x^2 - y^2)^2: a family of optimal ellipses, the disc is returned
  j = parse_ok(metric("--norm L2 --degree 3 --derivatives 0,0,4,0,0"));
  CHECK(eig(j, 0) == doctest::Approx(0.5).epsilon(1e-6));
  CHECK(eig(j, 1) == doctest::Approx(0.5).epsilon(1e-6));
  j = parse_ok(metric("--norm L2 --degree 3 --derivatives 24,0,-8,0,24"));
  CHECK(j["det"].get<double>() == doctest::Approx(1.0).epsilon(1e-9));
  // x^3 y (f_xxxy = 6): elongated along the triple root; with the floor 1e-12 mu the optimum is
  // diag(mu (1e-12)^(-1/3), 1e-12 mu) (det mu^2 (1e-12)^(2/3), mu^2 = 3 sqrt3 / 16), cond 1e16, and
  // the safety net's cap cond <= 1e12 raises the small eigenvalue: det = mu^2 1e8 1e-12
  j = parse_ok(metric("--norm L2 --degree 3 --derivatives 0,6,0,0,0"));
  CHECK(j["det"].get<double>() == doctest::Approx(3 * std::sqrt(3.0) / 16 * 1e-4).epsilon(1e-5));
  // H1 of x^4: |grad pi|^2 = 16 x^6 -> 16^(1/3) diag(1, 1e-12)
  j = parse_ok(metric("--norm H1 --degree 3 --derivatives 24,0,0,0,0"));
  CHECK(eig(j, 0) == doctest::Approx(std::cbrt(16.0)).epsilon(1e-9));
  // with the absolute floor: every reference quartic against an independent brute-force search
  const char* refs[][2] = {{"24,0,0,0,0", "x^4"},       {"24,0,0,0,24", "x^4 + y^4"}, {"0,0,4,0,0", "x^2 y^2"},
                           {"24,0,-8,0,24", "(x^2 - y^2)^2"}, {"0,6,0,0,0", "x^3 y"}, {"3,-5,2,7,-11", "a random quartic"}};
  for (const auto& ref : refs) {
    CAPTURE(ref[1]);
    const double floor = 0.05;
    j = parse_ok(metric(std::string("--norm L2 --degree 3 --derivatives ") + ref[0] + " --floor 0.05"));
    const double det = j["det"].get<double>();
    CHECK(eig(j, 1) >= floor * (1 - 1e-9));
    std::vector<double> v;
    for (std::stringstream in(ref[0]); in.good();) {
      std::string item;
      std::getline(in, item, ',');
      v.push_back(std::stod(item));
    }
    const Quartic pi = Quartic::from_derivatives(v[0], v[1], v[2], v[3], v[4]);
    const auto P = anisometric::detail::as_form(pi);
    const anisometric::Sym2 h{j["matrix"][0][0].get<double>(), j["matrix"][0][1].get<double>(),
                              j["matrix"][1][1].get<double>()};
    CHECK(anisometric::test::inclusion_margin(h, P, 2) >= 1 - 1e-9);
    const double mu = anisometric::largest_inscribed_disc(pi);
    const anisometric::test::Brute brute(P, 2, floor, 2000);
    CHECK(det <= brute.admissible_minimum(P, 2, mu * mu / floor) * (1 + 1e-6));
  }
}

TEST_CASE("metric command: bad arguments give a non-zero exit and a one-line reason") {
  const char* bad[][2] = {
      {"--norm L7 --degree 1 --derivatives 1,0,1", "unknown norm"},
      {"--norm L2 --degree 4 --derivatives 1,0,1", "degree"},
      {"--norm L2 --degree 2 --derivatives 1,0,1", "needs 4 values"},
      {"--norm L2 --degree 3 --derivatives 1,0,1,0", "needs 5 values"},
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
