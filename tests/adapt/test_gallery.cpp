// The gallery of analytic test functions (adapt/src/gallery.cpp): listed by the registry and
// by `adapt --case list`, finite with finite derivatives up to order 3 on their domains, the
// expression of each description is the function itself, and `anisometric measure` refuses a
// mesh of another domain.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/io/mesh_io.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/expression.hpp"
#include "cli_runner.hpp"

namespace {

using namespace anisometric;

const char* const kGalleryNames[] = {"line-thick", "line-thin",      "arc-thick", "arc-thin-x2y",   "radial-xy2",
                                     "line-x3",    "layer-quadratic", "ridge",     "bump",           "boundary-layer",
                                     "corner-lshape", "oscillation",  "multiscale-lshape"};

bool finite(const Taylor3& t) {
  bool ok = std::isfinite(t.f);
  for (double v : t.d1) ok = ok && std::isfinite(v);
  for (double v : t.d2) ok = ok && std::isfinite(v);
  for (double v : t.d3) ok = ok && std::isfinite(v);
  return ok;
}

std::string expression_of(const TestCase& c) {
  const std::size_t f = c.description.find("; f = "), on = c.description.rfind(" on ");
  REQUIRE(f != std::string::npos);
  REQUIRE(on != std::string::npos);
  return c.description.substr(f + 6, on - f - 6);
}

}  // namespace

TEST_CASE("gallery: every function is registered, on at least two domains besides the square") {
  std::set<std::string> domains;
  for (const std::string name : kGalleryNames) {
    CAPTURE(name);
    const TestCase* c = test_cases().find(name);
    REQUIRE(c != nullptr);
    CHECK(c->exact != nullptr);
    CHECK_FALSE(c->solve);
    domains.insert(c->domain().describe());
  }
  CHECK(std::size(kGalleryNames) >= 12);
  CHECK(domains.size() >= 3);  // the square, [0,1]^2 and the L-shape
}

TEST_CASE("gallery: finite values and derivatives (order 3) at every vertex and barycentre of a domain mesh") {
  for (const std::string name : kGalleryNames) {
    CAPTURE(name);
    const TestCase& c = *test_cases().find(name);
    const TriangleMesh mesh = initial_background(c.domain(), 4000);
    for (const Vec2& v : mesh.vertices) REQUIRE(finite(c.exact->taylor(v.x, v.y, 3)));
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const Vec2 b = mesh.barycentre(t);
      REQUIRE(finite(c.exact->taylor(b.x, b.y, 3)));
    }
  }
}

TEST_CASE("gallery: the expression in each description is the function (what bench/gallery.py gives FreeFem)") {
  for (const std::string name : kGalleryNames) {
    CAPTURE(name);
    const TestCase& c = *test_cases().find(name);
    const auto parsed = parse_expression(expression_of(c));
    for (double x : {-0.9, -0.31, 0.0, 0.47}) {
      for (double y : {-0.77, -0.2, 0.0, 0.05}) {
        const Taylor3 a = c.exact->taylor(x, y, 3), b = parsed->taylor(x, y, 3);
        CHECK(a.f == doctest::Approx(b.f).epsilon(1e-12));  // the same text (GiNaC may reorder sums)
        CHECK(a.d3[2] == doctest::Approx(b.d3[2]).epsilon(1e-9).scale(1));
      }
    }
  }
}

TEST_CASE("gallery: the corner singularity vanishes on both edges of the re-entrant corner and grows like r^(2/3)") {
  const TestCase& c = *test_cases().find("corner-lshape");
  CHECK(std::fabs(c.exact->value(1e-6, 0.5)) < 1e-5);  // the edge x = 0 (shifted by 1e-6)
  CHECK(std::fabs(c.exact->value(0.5, 1e-6)) < 1e-5);
  const double r1 = c.exact->value(-0.01, -0.01), r2 = c.exact->value(-0.08, -0.08);  // the bisector
  CHECK(r2 / r1 == doctest::Approx(std::pow(8.0, 2.0 / 3)).epsilon(1e-3));
}

#ifdef ANISOMETRIC_EXE
TEST_CASE("gallery: adapt --case list shows the gallery; measure refuses a mesh of another domain") {
  using namespace anisometric::test;
  const auto tmp = process_tmp("gallery");
  const Run list = run_anisometric("adapt --case list", tmp);
  REQUIRE(list.status == 0);
  for (const char* name : kGalleryNames) CHECK(list.out.find(std::string("  ") + name + " ") != std::string::npos);
  const std::string mesh = (tmp / "square.msh").string();
  write_msh(mesh, initial_background(Domain::parse("square"), 200));
  const Run ok = run_anisometric("measure --mesh " + mesh + " --case line-thick", tmp);
  CHECK(ok.status == 0);
  CHECK(ok.out.find("\"L2_P1\"") != std::string::npos);
  const Run bad = run_anisometric("measure --mesh " + mesh + " --case corner-lshape", tmp);
  CHECK(bad.status == 2);
  CHECK(bad.err.find("area") != std::string::npos);
}

TEST_CASE("gallery: the straight layer line-thick with the defaults, L2-P1 at 2000, within 3x MetricPk's error") {
  // tanh((x - 0.4 y - 0.1)/0.1): a rank-one Hessian vanishing on the layer's centre line. With
  // triangles allowed 10 uniform edges (0.68) along it, BAMG left holes of near-isotropic
  // triangles in the layer (L2-P1 1.1e-2 to 1.3e-2); FreeFem's MetricPk in its plain loop
  // reaches 6.0e-5 at 2000 (bench/gallery.py). The defaults (diameter 4) give 9.2e-5 after 2-3
  // passes without the optimiser; the bound 3 x 6.0e-5 fails by 60x on a hole.
  const auto tmp = test::process_tmp("gallery-line-thick");
  const test::Run r = test::run_anisometric("adapt --case line-thick --norm L2 --degree 1 --target 2000 --iterations 2 --optimize off "
                                "--accept-count-miss --quiet --out " + (tmp / "out").string(), tmp);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json s = nlohmann::json::parse(test::slurp(tmp / "out" / "summary.json"));
  const auto& last = s["passes"].back();
  const double n = last["triangles"].get<double>(), e = last["errors"]["L2_P1"].get<double>();
  const double at_2000 = e * (n / 2000);  // the optimal rate N^(-m/2), m = 2
  MESSAGE("line-thick L2-P1: " << e << " at " << n << " triangles");
  CHECK(at_2000 < 3 * 6.0e-5);
}
TEST_CASE("gallery: the thin straight layer line-thin, L2-P2 at 2000 in one pass, within 1.5x MetricPk's error") {
  // tanh((x - 0.4 y - 0.1)/0.02): the first remeshing (from the uniform grid) leaves a hole of
  // near-isotropic triangles in the layer (L2-P2 5.4e-4); the pass finds it from rho and the
  // error share, remeshes with a shorter diameter constraint and keeps the better mesh (5.4e-7).
  // FreeFem's MetricPk in its plain loop reaches 7.4e-7 at 2000 (bench/gallery.py).
  const auto tmp = test::process_tmp("gallery-line-thin");
  const test::Run r = test::run_anisometric("adapt --case line-thin --norm L2 --degree 2 --target 2000 --iterations 1 "
                                            "--optimize off --accept-count-miss --out " + (tmp / "out").string(), tmp);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json s = nlohmann::json::parse(test::slurp(tmp / "out" / "summary.json"));
  const auto& last = s["passes"].back();
  const double n = last["triangles"].get<double>(), e = last["errors"]["L2_P2"].get<double>();
  const double at_2000 = e * std::pow(n / 2000, 1.5);  // the optimal rate N^(-m/2), m = 3
  MESSAGE("line-thin L2-P2: " << e << " at " << n << " triangles");
  CHECK(at_2000 < 1.5 * 7.4e-7);
}
TEST_CASE("gallery: the corner singularity in H1 with the defaults, P1 and P2 at 2000, completes within 1.25x / 0.6x the best peer") {
  // r^(2/3) cos(2 omega/3) at the L-shape's re-entrant corner: a background vertex 1.4e-6 from
  // the singularity took the point value |d^2 f| ~ r^(-4/3), its star carried 1719 of the 2000
  // predicted triangles of pass 1 and on pass 2 it asked BAMG for edges 19x shorter than its
  // neighbours': BAMG aborted (H1-P1 and H1-P2). The background is now refined around such
  // peaks. Best peer at 2000 (FreeFem's adaptmesh loop, bench/gallery.py): H1-P1 2.48e-2,
  // H1-P2 2.18e-3; ours measured 2.40e-2 and 8.1e-4.
  const auto tmp = test::process_tmp("gallery-corner");
  const std::pair<int, double> cells[] = {{1, 1.25 * 2.48e-2}, {2, 0.6 * 2.18e-3}};
  for (const auto& [degree, bound] : cells) {
    const std::string out = (tmp / ("out" + std::to_string(degree))).string();
    const test::Run r = test::run_anisometric("adapt --case corner-lshape --norm H1 --degree " + std::to_string(degree) +
                                              " --target 2000 --quiet --out " + out, tmp);
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const nlohmann::json s = nlohmann::json::parse(test::slurp(std::filesystem::path(out) / "summary.json"));
    const auto& last = s["passes"].back();
    const double n = last["triangles"].get<double>();
    const double e = last["errors"][degree == 1 ? "H1_P1" : "H1_P2"].get<double>();
    MESSAGE("corner-lshape H1-P" << degree << ": " << e << " at " << n << " triangles");
    CHECK(std::fabs(n / 2000 - 1) <= 0.03);
    CHECK(e * std::pow(n / 2000, 0.5 * degree) < bound);  // the optimal rate N^(-(m-1)/2)
  }
}
#endif
