// The run settings: the defaults of each program (as the programs had them before they
// shared this code) and the refusal of every meaningless option value.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "anisometric/settings/run_settings.hpp"

using namespace anisometric;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

RunRequest request(Program p, const std::string& norm, int degree) {
  RunRequest r;
  r.program = p;
  r.norm = norm;
  r.degree = degree;
  r.extent = {2, 1, 2};
  return r;
}

// The message of the refusal, or "" when accepted.
std::string refusal(const RunRequest& r) {
  try {
    (void)resolve_settings(r);
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("adapt defaults: L2-P1 on a 2 x 1 box") {
  const RunSettings s = resolve_settings(request(Program::Adapt, "L2", 1));
  CHECK(s.metric.spec.norm == Norm::Lp);
  CHECK(s.metric.spec.p == 2);
  CHECK(s.metric.spec.alpha == 0);
  CHECK(s.metric.target_triangles == 2000);
  // the default 1e-6 is raised to the smallest edge BAMG realises, 1e-5 of the box's diagonal
  CHECK(s.metric.hmin == doctest::Approx(1e-5 * std::sqrt(5.0)));
  CHECK(s.notes.empty());  // not given by the user: nothing to say
  CHECK(s.metric.hmax == 2);  // the box's larger side
  CHECK(s.regularisation.grading == 1);
  CHECK(s.regularisation.lipschitz == 0);
  CHECK(s.remesh.gradation == 0);  // off for every metric (chosen on the gallery)
  CHECK(s.remesh.smoothing == 0);
  // the diameter constraint: 4 edges of the uniform mesh of 2000 triangles on the 2 x 1 box
  CHECK(s.metric.max_diameter == doctest::Approx(4 * std::sqrt(4 * 2.0 / (std::sqrt(3.0) * 2000))));
  CHECK(!s.metric.patch_supremum);  // the point value of the derivatives
  CHECK(s.optimize);
  CHECK(s.sliverness_weight == 0);  // adapt: the error alone
  CHECK(s.loop.iterations == 3);
  CHECK(s.loop.tolerance == 0.03);
  CHECK(s.loop.retries == 6);
  CHECK(s.loop.background_refinement == 1);
  CHECK(s.loop.quadrature_subdivisions == 4);
}

TEST_CASE("adapt: a --hmin below the smallest edge BAMG realises is raised, with a note; a larger one is kept") {
  RunRequest r = request(Program::Adapt, "H1", 1);
  r.hmin = 1e-7;
  RunSettings s = resolve_settings(r);
  CHECK(s.metric.hmin == doctest::Approx(1e-5 * std::sqrt(5.0)));
  REQUIRE(s.notes.size() == 1);
  CHECK(s.notes[0].find("--hmin 1e-07 raised to 2.24e-05") == 0);
  r.hmin = 1e-3;
  s = resolve_settings(r);
  CHECK(s.metric.hmin == 1e-3);
  CHECK(s.notes.empty());
  r.hmin.reset();
  r.hmax = 1e-5;  // below the floor: no mesh can satisfy both
  CHECK(refusal(r).find("--hmax 1e-05 is below the smallest edge BAMG realises") == 0);
  // the plugin does not remesh: its hmin is its own (1e-6 of the diameter)
  RunRequest pr = request(Program::Plugin, "H1", 1);
  pr.hmin = 1e-9;
  CHECK(resolve_settings(pr).metric.hmin == 1e-9);
}

TEST_CASE("diameter: 0 turns the constraint off, negative or NaN is refused; study keeps the factor per target") {
  RunRequest r = request(Program::Adapt, "L2", 2);
  r.diameter = 0;
  CHECK(resolve_settings(r).metric.max_diameter == 0);
  r.diameter = -1;
  CHECK_THROWS_WITH_AS(resolve_settings(r), doctest::Contains("--diameter must be >= 0"), SettingsError);
  r.diameter = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(resolve_settings(r), SettingsError);
  RunRequest st = request(Program::Study, "H1", 1);
  const RunSettings s = resolve_settings(st);
  CHECK(s.diameter_factor == 4);
  CHECK(s.metric.max_diameter == 0);  // decided per target by the study
}

TEST_CASE("patch: the patch supremum of the shape matrices on request, for adapt and the plugin") {
  for (Program pr : {Program::Adapt, Program::Plugin}) {
    RunRequest r = request(pr, "L2", 1);
    CHECK(!resolve_settings(r).metric.patch_supremum);
    r.patch = true;
    CHECK(resolve_settings(r).metric.patch_supremum);
  }
}

TEST_CASE("any orientation: the W^{1,p} P1 shape for unit triangles of any orientation in adapt and the plugin") {
  for (Program pr : {Program::Adapt, Program::Plugin}) {
    RunRequest r = request(pr, "H1", 1);
    CHECK(resolve_settings(r).metric.spec.any_orientation);
    r.any_orientation = false;
    CHECK(!resolve_settings(r).metric.spec.any_orientation);
  }
  CHECK(!resolve_settings(request(Program::Study, "H1", 1)).metric.spec.any_orientation);  // the thesis' 4 [pi]^2
  RunRequest r = request(Program::Study, "H1", 1);
  r.any_orientation = true;
  CHECK(resolve_settings(r).metric.spec.any_orientation);
}

TEST_CASE("adapt: lipschitz > 0 turns BAMG's gradation and gmsh's smoothing off unless given") {
  RunRequest r = request(Program::Adapt, "H1", 1);
  r.alpha = 100;
  RunSettings s = resolve_settings(r);
  CHECK(s.regularisation.lipschitz == 0.5);
  CHECK(s.regularisation.grading == 0);
  CHECK(s.remesh.gradation == 0);
  CHECK(s.remesh.smoothing == 0);
  CHECK(s.sliverness_weight == 0);  // adapt: the error alone, W^{1,p} too
  RunRequest st = request(Program::Study, "H1", 1);
  CHECK(resolve_settings(st).sliverness_weight == 0.01);  // the study keeps the penalty
  r.gradation = 1.8;
  r.smoothing = 1;
  s = resolve_settings(r);
  CHECK(s.remesh.gradation == 1.8);
  CHECK(s.remesh.smoothing == 1);
  r.alpha = 10;  // alpha = 10: no Lipschitz bound by default
  CHECK(resolve_settings(r).regularisation.lipschitz == 0);
}

TEST_CASE("adapt: large targets switch the optimiser, the background split and the quadrature") {
  RunRequest r = request(Program::Adapt, "L2", 1);
  r.target = 10000;
  RunSettings s = resolve_settings(r);
  CHECK(s.optimize);
  CHECK(s.loop.quadrature_subdivisions == 2);
  r.target = 10001;
  CHECK_FALSE(resolve_settings(r).optimize);
  r.target = 50000;
  CHECK(resolve_settings(r).loop.background_refinement == 0);
  r.optimize = "on";
  CHECK(resolve_settings(r).optimize);
}

TEST_CASE("study and plugin defaults") {
  RunSettings s = resolve_settings(request(Program::Study, "L2", 1));
  CHECK(s.metric.spec.alpha == 10);
  CHECK(s.loop.iterations == 4);
  CHECK(s.loop.tolerance == 0.05);
  CHECK(s.optimize);
  CHECK(s.sliverness_weight == 0.003);  // the study's local models keep the penalty for L^p
  CHECK(s.hmax_factor == 10);
  CHECK(resolve_settings(request(Program::Study, "L2", 2)).metric.spec.alpha == 0);
  CHECK(study_hmax({2, 1, 2}, 800, 10) == doctest::Approx(0.5));  // 10 sqrt(2 / 800)
  CHECK(study_hmax({2, 1, 2}, 800, 0) == 2);

  s = resolve_settings(request(Program::Plugin, "L2", 2));
  CHECK(s.metric.spec.alpha == 1000);
  CHECK(s.metric.target_triangles == 1000);
  CHECK(s.metric.hmax == doctest::Approx(std::sqrt(5.0)));  // the box's diameter
  CHECK(s.metric.hmin == doctest::Approx(1e-6 * std::sqrt(5.0)));
  CHECK(s.regularisation.grading == 0);
  CHECK(s.regularisation.lipschitz == 0);
  CHECK(resolve_settings(request(Program::Plugin, "H1", 2)).metric.spec.alpha == 0);
  CHECK(resolve_settings(request(Program::Plugin, "H1", 3)).metric.spec.alpha == 20);  // P3: both norms
  CHECK(resolve_settings(request(Program::Plugin, "L2", 3)).metric.spec.alpha == 20);
  CHECK(resolve_settings(request(Program::Adapt, "H1", 3)).metric.spec.alpha == 0);  // the plugin's only
  RunRequest r = request(Program::Plugin, "Lp", 1);
  r.p = 1e300;
  CHECK(std::isinf(resolve_settings(r).metric.spec.p));
}

TEST_CASE("every meaningless value is refused with a message naming the option") {
  struct Bad {
    void (*set)(RunRequest&);
    const char* message;
  };
  const Bad cases[] = {
      {[](RunRequest& r) { r.hmax = -1; }, "--hmax must be > 0"},
      {[](RunRequest& r) { r.hmax = 0; }, "--hmax must be > 0"},
      {[](RunRequest& r) { r.hmax = kNan; }, "--hmax must be > 0"},
      {[](RunRequest& r) { r.hmin = kNan; }, "--hmin must be > 0"},
      {[](RunRequest& r) { r.hmin = 3; }, "need 0 < --hmin < --hmax"},
      {[](RunRequest& r) { r.quadrature = 0; }, "--quadrature must be in 1..64"},
      {[](RunRequest& r) { r.retries = -1; }, "--retries must be in 0..100"},
      {[](RunRequest& r) { r.gradation = kNan; }, "--gradation must be >= 0"},
      {[](RunRequest& r) { r.gradation = -1; }, "--gradation must be >= 0"},
      {[](RunRequest& r) { r.smoothing = -1; }, "--smoothing must be in 0..100"},
      {[](RunRequest& r) { r.initial_resolution = -5; }, "--initial-resolution must be in 0..4000"},
      {[](RunRequest& r) { r.background_refinement = 5; }, "--background-refinement must be in -1..4"},
      {[](RunRequest& r) { r.tolerance = 0; }, "--tolerance must be in (0, 1]"},
      {[](RunRequest& r) { r.tolerance = kNan; }, "--tolerance must be in (0, 1]"},
      {[](RunRequest& r) { r.iterations = 0; }, "--iterations must be in 1..100"},
      {[](RunRequest& r) { r.target = 5; }, "--target must be in [10, 5e7]"},
      {[](RunRequest& r) { r.target = kNan; }, "--target must be in [10, 5e7]"},
      {[](RunRequest& r) { r.alpha = 1e308; }, "--alpha must be 0"},
      {[](RunRequest& r) { r.alpha = 0.5; }, "--alpha must be 0"},
      {[](RunRequest& r) { r.alpha = kNan; }, "--alpha must be 0"},
      {[](RunRequest& r) { r.p = kNan; }, "--p must be >= 1"},
      {[](RunRequest& r) { r.grading = -1; }, "--grading must be >= 0"},
      {[](RunRequest& r) { r.lipschitz = INFINITY; }, "--lipschitz must be >= 0"},
      {[](RunRequest& r) { r.sliverness_weight = kNan; }, "--sliverness-weight must be >= 0"},
      {[](RunRequest& r) { r.optimize = "maybe"; }, "--optimize must be auto, on or off"},
      {[](RunRequest& r) { r.norm = "L7"; }, "unknown norm"},
      {[](RunRequest& r) { r.degree = 4; }, "--degree must be 1 (P1), 2 (P2) or 3 (P3)"},
  };
  for (const Bad& b : cases) {
    RunRequest r = request(Program::Adapt, "L2", 2);
    b.set(r);
    const std::string why = refusal(r);
    INFO(std::string(b.message) << " <- " << why);
    CHECK(why.find(b.message) != std::string::npos);
  }
  RunRequest r = request(Program::Plugin, "L2", 1);
  r.hmax = 0;
  CHECK(refusal(r).find("hmax must be > 0") == 0);  // the plugin's spelling: no dashes
  r = request(Program::Adapt, "L2", 1);
  r.p = 3;
  CHECK(refusal(r).find("means p = 2") != std::string::npos);
}

TEST_CASE("target lists: numbers, in range, distinct") {
  CHECK(parse_targets("1000,2000,4000", "--targets") == std::vector<double>{1000, 2000, 4000});
  for (const char* bad : {"200,200", "5", "1e7", "1000,x", "", "1000,,2000", "nan"})
    CHECK_THROWS_AS(parse_targets(bad, "--targets"), SettingsError);
  CHECK(parse_number_list("6,0,-6,0", "--derivatives") == std::vector<double>{6, 0, -6, 0});
  CHECK_THROWS_WITH_AS(parse_number_list("1,inf", "--derivatives"), "--derivatives: 'inf' is not finite", SettingsError);
}

TEST_CASE("help texts carry the defaults they describe") {
  CHECK(option_help(Program::Adapt, "sliverness-weight").find("default 0: the error alone, for every metric") !=
        std::string::npos);
  CHECK(option_help(Program::Study, "sliverness-weight").find("default 0.01") != std::string::npos);
  CHECK(option_help(Program::Study, "sliverness-weight").find("0.003 for --norm H1/W1p --degree 2 and for L2/Lp") !=
        std::string::npos);
  CHECK(option_help(Program::Study, "alpha").find("default 10 for P1") != std::string::npos);
  CHECK(option_help(Program::Adapt, "optimize").find("on up to 10000 triangles") != std::string::npos);
  CHECK(option_help(Program::Adapt, "lipschitz").find("0.5") != std::string::npos);
}
