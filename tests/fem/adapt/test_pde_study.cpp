#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "anisometric/adapt/loop/pde_cases.hpp"
#include "anisometric/adapt/loop/pde_cases_study.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/fem/structured_meshes.hpp"

using namespace anisometric;

TEST_CASE("fit_slope recovers a power law and ignores non-positive points") {
  std::vector<double> n = {1000, 2000, 4000, 8000, 16000}, e;
  for (double x : n) e.push_back(3.0 * std::pow(x, -0.75));
  n.push_back(500), e.push_back(0.0);
  const Slope s = fit_slope(n, e);
  CHECK(s.points == 5);
  CHECK(s.slope == doctest::Approx(-0.75).epsilon(1e-12));
  CHECK(std::exp(s.intercept) == doctest::Approx(3.0).epsilon(1e-10));
  CHECK(fit_slope({1000}, {1.0}).points == 1);
}

TEST_CASE("the PDE cases are registered as adapt --case entries with a solver") {
  for (const char* name : {"interior_layer", "boundary_layer", "l_shape"}) {
    const TestCase* c = test_cases().find(name);
    REQUIRE(c != nullptr);
    CHECK(c->solve);
    CHECK(c->exact);
    const Domain d = c->domain();
    CHECK(d.area() == doctest::Approx(name == std::string("boundary_layer") ? 1.0 : (name == std::string("l_shape") ? 3.0 : 4.0)));
  }
}

TEST_CASE("PdeCaseSolver on a grid covering more than the domain: solves on the part inside") {
  PdeCaseSolver solver(fem::l_shape_case());
  const TriangleMesh box = structured_rectangle(-1, 1, -1, 1, 16, 16);  // covers the removed quadrant too
  const TriangleMesh inside = fem::structured_l_shape(8);
  for (int degree = 1; degree <= 3; ++degree) {
    CAPTURE(degree);
    const FeFunction on_box = solver.solve(box, degree);
    CHECK_FALSE(solver.last()->whole_mesh);
    CHECK(on_box.vertex_values.size() == box.num_vertices());
    const FeFunction on_l = solver.solve(inside, degree);
    CHECK(solver.last()->whole_mesh);
    // the same vertices (both grids have spacing 1/8) carry the same values
    for (std::size_t v = 0; v < inside.num_vertices(); ++v) {
      const Vec2 p = inside.vertices[v];
      const int i = static_cast<int>(std::lround((p.x + 1) * 8)), j = static_cast<int>(std::lround((p.y + 1) * 8));
      CHECK(on_box.vertex_values[j * 17 + i] == doctest::Approx(on_l.vertex_values[v]).epsilon(1e-9));
    }
    for (double x : on_box.edge_values) CHECK(std::isfinite(x));
    for (double x : on_box.cell_values) CHECK(std::isfinite(x));
    // the lifted function is a valid degree-k function on the box (sizes checked by fe_error)
    CHECK(solver.errors(box, on_box).h1 > 0);
    const SolutionErrors e = solver.errors(inside, on_l);
    CHECK(e.h1 > 0);
    CHECK(e.h1 < 0.3);
  }
}

TEST_CASE("a small study: adapted meshes beat uniform ones, outputs written") {
  StudyOptions o;
  o.case_name = "interior_layer";
  o.norm = Norm::W1p;
  o.degree = 1;
  o.alpha = 10;
  o.targets = {800, 1600};
  o.iterations = 1;
  o.tolerance = 0.1;
  const StudyResult r = run_study(o);
  REQUIRE(r.rows.size() == 4);
  for (std::size_t i = 0; i < r.rows.size(); i += 2) {
    CHECK(r.rows[i].mesh == "adapted");
    CHECK(r.rows[i + 1].mesh == "uniform");
    CHECK(std::fabs(static_cast<double>(r.rows[i].triangles) / r.rows[i].target - 1) < 0.25);
    CHECK(r.rows[i].h1 * 2 < r.rows[i + 1].h1);  // layer: adaptation pays already at 800 triangles
    CHECK(r.rows[i].l2 * 4 < r.rows[i + 1].l2);
  }
  CHECK(r.optimal_h1 == -0.5);
  CHECK(r.adapted_h1.points == 2);
  const auto dir = std::filesystem::temp_directory_path() / "anisometric_test_study";
  std::filesystem::create_directories(dir);
  write_study_csv(dir / "study.csv", r);
  write_study_png(dir / "study.png", r);
  std::ifstream csv(dir / "study.csv");
  std::string header, line;
  std::getline(csv, header);
  CHECK(header.rfind("case,metric_norm,degree", 0) == 0);
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  CHECK(lines == 4);
  CHECK(std::filesystem::file_size(dir / "study.png") > 10000);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a small P3 study (convection-diffusion boundary layer): adapted meshes beat uniform ones") {
  StudyOptions o;
  o.case_name = "boundary_layer";
  o.norm = Norm::W1p;
  o.degree = 3;
  o.targets = {800, 1600};
  o.iterations = 2;
  o.tolerance = 0.1;
  const StudyResult r = run_study(o);
  REQUIRE(r.rows.size() == 4);
  for (std::size_t i = 0; i < r.rows.size(); i += 2) {
    CHECK(std::isfinite(r.rows[i].h1));
    CHECK(r.rows[i].h1 < r.rows[i + 1].h1);
  }
  CHECK(r.optimal_h1 == -1.5);
  CHECK(r.optimal_l2 == -2.0);
}
