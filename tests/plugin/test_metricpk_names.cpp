// MetricPk's parameter names -> anisoMetric's options (plugin/metricpk_names.hpp).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "metricpk_names.hpp"

using namespace anisometric::plugin;

namespace {

bool any_note_contains(const ResolvedNames& r, const std::string& word) {
  for (const auto& n : r.notes)
    if (n.find(word) != std::string::npos) return true;
  return false;
}

std::string error_of(const PluginNames& n) {
  try {
    resolve_names(n);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("our spelling alone passes through, unset stays unset") {
  PluginNames n;
  n.degree = 2;
  n.norm = "H1";
  const ResolvedNames r = resolve_names(n);
  CHECK(*r.degree == 2);
  CHECK(*r.norm == "H1");
  CHECK(!r.p);
  CHECK(!r.target);
  CHECK(!r.metricpk_spelling);
  CHECK(r.notes.empty());
}

TEST_CASE("kDeg, rDeg, pExp map to degree and norm with MetricPk's meaning") {
  PluginNames n;
  n.kDeg = 1;
  n.rDeg = 0;
  ResolvedNames r = resolve_names(n);
  CHECK(*r.degree == 1);
  CHECK(*r.norm == "L2");
  n.rDeg = 1;
  CHECK(*resolve_names(n).norm == "H1");
  n.pExp = 3;
  r = resolve_names(n);
  CHECK(*r.norm == "W1p");
  CHECK(*r.p == 3);
  n.rDeg = 0;
  CHECK(*resolve_names(n).norm == "Lp");
}

TEST_CASE("a MetricPk call gets MetricPk's defaults: kDeg=2, rDeg=1 (H1), mass=1000") {
  PluginNames n;
  n.MetricType = 1;
  const ResolvedNames r = resolve_names(n);
  CHECK(r.metricpk_spelling);
  CHECK(*r.degree == 2);
  CHECK(*r.norm == "H1");
  CHECK(*r.target == doctest::Approx(4 / std::sqrt(3.0) * 1000));
}

TEST_CASE("mass is int sqrt(det M): target = (4/sqrt 3) mass") {
  // An equilateral triangle of unit edges in the metric has metric area sqrt(3)/4.
  CHECK(target_of_mass(std::sqrt(3.0) / 4) == doctest::Approx(1.0));
  PluginNames n;
  n.mass = 500;
  CHECK(*resolve_names(n).target == doctest::Approx(1154.7005383792516));
}

TEST_CASE("both spellings of one option: an error naming both") {
  PluginNames n;
  n.degree = 2, n.kDeg = 2;
  CHECK(error_of(n).find("degree= or kDeg=") != std::string::npos);
  n = {};
  n.norm = "L2", n.rDeg = 0;
  CHECK(error_of(n).find("norm= or rDeg=") != std::string::npos);
  n = {};
  n.p = 2, n.pExp = 2;
  CHECK(error_of(n).find("p= or pExp=") != std::string::npos);
  n = {};
  n.target = 1000, n.mass = 500;
  CHECK(error_of(n).find("target= or mass=") != std::string::npos);
  n = {};
  n.derivatives = n.Derivatives = true;
  CHECK(error_of(n).find("derivatives= or Derivatives=") != std::string::npos);
}

TEST_CASE("different options in different spellings combine") {
  PluginNames n;
  n.degree = 1, n.mass = 100, n.norm = "Lp", n.pExp = 4;
  const ResolvedNames r = resolve_names(n);
  CHECK(*r.degree == 1);
  CHECK(*r.norm == "Lp");
  CHECK(*r.p == 4);
  CHECK(*r.target == doctest::Approx(target_of_mass(100)));
}

TEST_CASE("options without an equivalent are accepted with a note") {
  PluginNames n;
  n.MetricType = 2, n.TriangulationType = 1, n.iterJacobiDeriv = 3, n.rmax = 1;
  const ResolvedNames r = resolve_names(n);
  CHECK(r.notes.size() == 4);
  CHECK(any_note_contains(r, "MetricType=2 ignored"));
  CHECK(any_note_contains(r, "TriangulationType=1 ignored"));
  CHECK(any_note_contains(r, "iterJacobiDeriv"));
  n = {};
  n.rmax = 0.1;
  CHECK(any_note_contains(resolve_names(n), "rmax ignored"));
}

TEST_CASE("kDeg=4 maps to the nearest degree, 3, with a note") {
  PluginNames n;
  n.kDeg = 4;
  const ResolvedNames r = resolve_names(n);
  CHECK(*r.degree == 3);
  CHECK(any_note_contains(r, "kDeg=4"));
}

TEST_CASE("MetricPk values without a meaning here are refused") {
  PluginNames n;
  n.rDeg = 2;
  CHECK(error_of(n).find("rDeg=2") != std::string::npos);
  n = {};
  n.kDeg = 0;
  CHECK(error_of(n).find("kDeg") != std::string::npos);
  n.kDeg = 5;
  CHECK(error_of(n).find("kDeg") != std::string::npos);
  n = {};
  n.pExp = 0.5;
  CHECK(error_of(n).find("pExp") != std::string::npos);
  n.pExp = NAN;
  CHECK(error_of(n).find("pExp") != std::string::npos);
  n = {};
  n.mass = 0;
  CHECK(error_of(n).find("mass") != std::string::npos);
  n.mass = INFINITY;
  CHECK(error_of(n).find("mass") != std::string::npos);
  n = {};
  n.MetricType = 3;
  CHECK(error_of(n).find("MetricType") != std::string::npos);
  n = {};
  n.TriangulationType = -1;
  CHECK(error_of(n).find("TriangulationType") != std::string::npos);
  n = {};
  n.iterJacobiMetric = -1;
  CHECK(error_of(n).find("iterJacobi") != std::string::npos);
}
