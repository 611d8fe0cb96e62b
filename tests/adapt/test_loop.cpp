// The adaptation loop: requested triangle counts are met, L-shaped domains, the errors and
// quality measures of every pass.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/interpolation_error.hpp"

using namespace anisometric;

namespace {
AdaptOptions small_options(double target, Norm norm, int degree) {
  AdaptOptions o;
  o.metric.spec.norm = norm;
  o.metric.spec.degree = degree;
  o.metric.target_triangles = target;
  o.metric.hmax = 2;
  o.loop.iterations = 2;
  return o;
}
}  // namespace

TEST_CASE("the final triangle count is within 3% of the target") {
  auto remesher = make_gmsh_bamg_remesher();
  AdaptProblem problem{Domain::rectangle(-1, 1, -1, 1), reference_function(), {}, {}, {}};
  for (double target : {500.0, 1000.0}) {
    AdaptOptions o = small_options(target, Norm::Lp, 1);
    o.optimiser = {.swap_edges = false, .relocate_vertices = false};
    const AdaptResult r = run_adaptation(problem, o, *remesher);
    REQUIRE(!r.passes.empty());
    const PassResult& last = r.passes.back();
    MESSAGE("target " << target << ": " << last.triangles << " triangles after " << r.passes.size() << " passes, "
                      << last.remeshings << " remeshing(s) in the last");
    CHECK(std::fabs(static_cast<double>(last.triangles) / target - 1) <= 0.03);
    CHECK(last.has_errors);
    CHECK(last.errors.L2_P1 > 0);
    CHECK(last.quality.S >= 1);
    CHECK(last.quality.rho >= 4 / std::sqrt(3.0) - 1e-9);
    CHECK(last.quality.sigma >= 1);
    CHECK(last.local_error.size() == last.triangles);
    CHECK(last.metric.size() == last.vertices);
  }
}

TEST_CASE("adaptation on an L-shaped domain, H1 P2 metric with swaps and moves") {
  auto remesher = make_gmsh_bamg_remesher();
  AdaptProblem problem{Domain::l_shape(), reference_function(), {}, {}, {}};
  AdaptOptions o = small_options(600, Norm::W1p, 2);
  const AdaptResult r = run_adaptation(problem, o, *remesher);
  const PassResult& last = r.passes.back();
  double area = 0;
  for (std::size_t t = 0; t < last.mesh.num_triangles(); ++t) {
    area += last.mesh.area(t);
    const Vec2 b = last.mesh.barycentre(t);
    CHECK_FALSE((b.x > 0 && b.y > 0));
  }
  CHECK(area == doctest::Approx(3).epsilon(1e-9));
  CHECK(std::fabs(static_cast<double>(last.triangles) / 600 - 1) <= 0.03);
  CHECK_NOTHROW(last.mesh.validate());
  // an adapted mesh beats the uniform mesh of about the same size in its own norm
  // (the uniform mesh of the L-shape with 600 triangles)
  TriangleMesh uniform = structured_rectangle(-1, 1, -1, 1, 20, 20);
  std::vector<std::array<int, 3>> kept;
  for (std::size_t t = 0; t < uniform.num_triangles(); ++t) {
    const Vec2 b = uniform.barycentre(t);
    if (!(b.x > 0 && b.y > 0)) kept.push_back(uniform.triangles[t]);
  }
  uniform.triangles = kept;
  REQUIRE(uniform.num_triangles() == 600);
  const double uniform_error = interpolation_errors(uniform, *reference_function()).H1_P2;
  MESSAGE("H1-P2: adapted " << last.errors.H1_P2 << ", uniform " << uniform_error);
  CHECK(last.errors.H1_P2 < 0.75 * uniform_error);
}

TEST_CASE("a .geo file domain (a disk through OpenCASCADE)") {
  const std::filesystem::path geo = std::filesystem::temp_directory_path() / "anisometric_test_disk.geo";
  { std::ofstream(geo) << "SetFactory(\"OpenCASCADE\");\nDisk(1) = {0, 0, 0, 1, 0.5};\n"; }
  const Domain d = Domain::geo_file(geo.string());
  CHECK(d.bounds().x0 == doctest::Approx(-1).epsilon(1e-6));
  CHECK(d.bounds().y1 == doctest::Approx(0.5).epsilon(1e-6));
  auto remesher = make_gmsh_bamg_remesher();
  AdaptProblem problem{d, reference_function(), {}, {}, {}};
  AdaptOptions o = small_options(500, Norm::Lp, 1);
  o.optimiser = {.swap_edges = false, .relocate_vertices = false};
  const AdaptResult r = run_adaptation(problem, o, *remesher);
  const PassResult& last = r.passes.back();
  double area = 0;
  for (std::size_t t = 0; t < last.mesh.num_triangles(); ++t) area += last.mesh.area(t);
  // a polygon inscribed in the ellipse, coarse where the function is flat
  CHECK(area <= std::numbers::pi * 0.5);
  CHECK(area > 0.9 * std::numbers::pi * 0.5);
  CHECK(std::fabs(static_cast<double>(last.triangles) / 500 - 1) <= 0.03);
}

namespace {
// Gives, on its first call, the uniform grid of `n` x `n` squares (about 2 n^2 triangles),
// which misses a thin layer's metric (a planted "hole"), then BAMG's meshes.
class HoledFirstRemesher : public Remesher {
 public:
  explicit HoledFirstRemesher(int n) : n_(n) {}
  std::string name() const override { return "holed-first"; }
  TriangleMesh remesh(const Domain& domain, const TriangleMesh& background, std::span<const Sym2> metric) override {
    if (calls_++ == 0) return structured_rectangle(-1, 1, -1, 1, n_, n_);
    return bamg_->remesh(domain, background, metric);
  }
  int calls() const { return calls_; }

 private:
  int n_, calls_ = 0;
  std::unique_ptr<Remesher> bamg_ = make_gmsh_bamg_remesher();
};
}  // namespace

TEST_CASE("a remeshing that misses a thin layer (a hole) is remeshed with a shorter diameter constraint") {
  // tanh((x - 0.4 y - 0.1)/0.02): the metric asks for edges ~0.002 across the layer; the 20 x
  // 20 grid (800 triangles, edges 0.1) leaves the layer's triangles with rho in the hundreds and
  // nearly all of the error, so the pass remeshes and keeps BAMG's mesh (lower error).
  HoledFirstRemesher remesher(20);
  AdaptProblem problem{Domain::rectangle(-1, 1, -1, 1), test_cases().find("line-thin")->exact, {}, {}, {}};
  AdaptOptions o = small_options(800, Norm::Lp, 1);
  o.loop.iterations = 1;
  o.metric.max_diameter = 0.4;
  o.optimiser = {.swap_edges = false, .relocate_vertices = false};
  const AdaptResult r = run_adaptation(problem, o, remesher);
  const PassResult& pass = r.passes.front();
  MESSAGE(pass.remesh_note);
  CHECK(remesher.calls() >= 2);
  CHECK(pass.remeshings >= 2);
  CHECK(pass.remesh_note.find("not realised") != std::string::npos);
  CHECK(pass.remesh_note.find("x0.9") != std::string::npos);
  // the kept mesh is BAMG's, not the grid: its L2-P1 error is far below the grid's
  const EdgeTable grid_edges = build_edges(structured_rectangle(-1, 1, -1, 1, 20, 20));
  const double grid_error = interpolation_error(structured_rectangle(-1, 1, -1, 1, 20, 20), grid_edges, *problem.exact, 1,
                                                Norm::Lp, 2).total;
  MESSAGE("grid " << grid_error << ", kept " << pass.errors.L2_P1);
  CHECK(pass.errors.L2_P1 < 0.2 * grid_error);
}

namespace {
// Fails on its first call as BAMG does ("Meshing error: Bamg"), then gives BAMG's meshes.
class FailingFirstRemesher : public Remesher {
 public:
  std::string name() const override { return "failing-first"; }
  TriangleMesh remesh(const Domain& domain, const TriangleMesh& background, std::span<const Sym2> metric) override {
    if (calls_++ == 0) throw GmshError("gmsh BAMG remeshing: crashed (Aborted)");
    return bamg_->remesh(domain, background, metric);
  }
  int calls() const { return calls_; }

 private:
  int calls_ = 0;
  std::unique_ptr<Remesher> bamg_ = make_gmsh_bamg_remesher();
};
}  // namespace

TEST_CASE("a remesher failure: the run goes on with the metric of --alpha 1000 and says so") {
  FailingFirstRemesher remesher;
  AdaptProblem problem{Domain::rectangle(-1, 1, -1, 1), test_cases().find("line-thick")->exact, {}, {}, {}};
  AdaptOptions o = small_options(500, Norm::Lp, 1);
  o.loop.iterations = 2;
  const AdaptResult r = run_adaptation(problem, o, remesher);
  REQUIRE(r.passes.size() == 2);
  MESSAGE(r.passes.front().remesh_note);
  CHECK(remesher.calls() >= 3);
  CHECK(r.passes.front().remesh_note.find("crashed") != std::string::npos);
  CHECK(r.passes.front().remesh_note.find("--alpha 1000") != std::string::npos);
  CHECK(r.passes.back().triangles > 400);
}
