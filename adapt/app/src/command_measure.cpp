// `anisometric measure`: the four interpolation errors of the thesis' table (L2/H1 x P1/P2,
// p = 2) of a known function on a given mesh, as JSON on stdout. One quadrature for every
// mesh, whoever made it (this program, FreeFem's adaptmesh, ...), so that meshes of different
// tools are compared by the same measure: each triangle is split into s^2 similar triangles
// (--quadrature s, default 4) with the degree-6 Dunavant rule on each (interpolation_error.hpp).
#include <CLI/CLI.hpp>
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "anisometric/adapt/app/commands.hpp"
#include "anisometric/adapt/io/mesh_io.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/expression.hpp"
#include "anisometric/interpolation_error.hpp"

namespace anisometric::cli {

namespace {

struct MeasureSettings {
  std::string mesh_file, case_name, function, domain_text;
  int subdivisions = 4;
};

double mesh_area(const TriangleMesh& mesh) {
  double a = 0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) a += mesh.area(t);
  return a;
}

// The function and (for a case) its domain's area, 0 when unknown.
std::shared_ptr<const SmoothFunction> measured_function(const MeasureSettings& s, double* domain_area) {
  *domain_area = 0;
  if (!s.function.empty()) {
    if (!s.domain_text.empty()) *domain_area = Domain::parse(s.domain_text).area();
    return parse_expression(s.function);
  }
  const TestCase* c = test_cases().find(s.case_name);
  if (!c) throw std::invalid_argument(fmt::format("unknown case '{}' (anisometric adapt --case list)", s.case_name));
  if (!c->exact) throw std::invalid_argument(fmt::format("case '{}' has no exact function", s.case_name));
  *domain_area = c->domain().area();
  return c->exact;
}

nlohmann::json measure(const MeasureSettings& s) {
  if (s.function.empty() == s.case_name.empty()) throw std::invalid_argument("give exactly one of --case NAME or --function EXPR");
  if (s.subdivisions < 1) throw std::invalid_argument(fmt::format("--quadrature must be >= 1, got {}", s.subdivisions));
  double domain_area = 0;
  const auto f = measured_function(s, &domain_area);
  MeshData data = read_mesh(s.mesh_file);
  data.mesh.orient();
  data.mesh.validate();
  const double area = mesh_area(data.mesh);
  // a mesh of another domain would make the comparison meaningless
  if (domain_area > 0 && std::abs(area - domain_area) > 1e-6 * domain_area)
    throw std::invalid_argument(fmt::format("the mesh covers an area {} but the domain's is {}", area, domain_area));
  QuadratureOptions q;
  q.subdivisions = s.subdivisions;
  const InterpolationErrors e = interpolation_errors(data.mesh, *f, q);
  return {{"triangles", data.mesh.num_triangles()},
          {"vertices", data.mesh.num_vertices()},
          {"area", area},
          {"quadrature_subdivisions", s.subdivisions},
          {"errors", {{"L2_P1", e.L2_P1}, {"L2_P2", e.L2_P2}, {"H1_P1", e.H1_P1}, {"H1_P2", e.H1_P2}}}};
}

}  // namespace

int run_measure_command(int argc, char** argv) {
  CLI::App app{
      "Print the interpolation errors ||f - I_k f|| in L2 and |f - I_k f| in H1 (k = 1, 2) of a known\n"
      "function on a given mesh, as JSON: {\"triangles\", \"vertices\", \"area\", \"errors\": {L2_P1, ...}}.\n"
      "The same composite quadrature for every mesh (--quadrature s: s^2 sub-triangles, degree-6 rule).\n"
      "Example: anisometric measure --mesh out/final.msh --case reference",
      "anisometric measure"};
  MeasureSettings s;
  app.add_option("--mesh", s.mesh_file, "the mesh (.msh or .vtu)")->required();
  app.add_option("--case,-c", s.case_name, "a named test case with an exact function (anisometric adapt --case list)");
  app.add_option("--function,-f", s.function, "or an expression in x, y");
  app.add_option("--domain,-d", s.domain_text, "with --function: the domain, to check the mesh covers it");
  app.add_option("--quadrature", s.subdivisions, "sub-triangles per side of each triangle")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "anisometric measure: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    std::cout << measure(s).dump(2) << "\n";
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "anisometric measure: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "anisometric measure: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace anisometric::cli
