#pragma once
// MetricPk's named parameters in anisoMetric: translation of FreeFem's MetricPk spelling
// (kDeg, rDeg, pExp, mass, Derivatives, MetricType, TriangulationType, iterJacobiDeriv,
// iterJacobiMetric, rmax) into the plugin's own options (degree, norm, p, target,
// derivatives), so that a MetricPk script runs with only the function name changed.
//
// Input: which options the script gave, in either spelling (PluginNames). Output: the
// options in our spelling, still optional (unset = the plugin's default), plus the notes to
// print for MetricPk options that have no equivalent and are ignored.
// Throws std::invalid_argument (message naming the options) when both spellings of one
// option are given, or a MetricPk value has no meaning here (rDeg >= 2, kDeg outside 1..4,
// pExp < 1, mass <= 0, MetricType/TriangulationType outside MetricPk's range).
//
// Meanings (MetricPk: FreeFem-sources plugin/seq/MetricPk.cpp and TensorK.hpp):
//  - kDeg = k, the Lagrange degree (MetricPk: 1..4, default 2) -> degree; kDeg=4 has no P4
//    metric here and maps to degree 3, the nearest, with a note.
//  - rDeg = r, the error is measured in the W^{r,p} semi-norm (default 1): r = 0 -> L^p
//    ("L2" when p = 2, else "Lp"), r = 1 -> W^{1,p} ("H1" when p = 2, else "W1p").
//  - pExp = p (default 2) -> p.
//  - mass = int sqrt(det M) (default 1000). A triangle with unit edges in the metric has
//    metric area sqrt(3)/4, so the same metric has target = (4/sqrt 3) mass triangles
//    (predicted count; BAMG realises more, MetricPk's comment says about 2 mass).
//  - Derivatives = the array receiving the recovered m-th derivatives, (m+1) per vertex
//    (MetricPk requires that size) -> derivatives.
//  - MetricType (which equivalent of the shape function, 0..2), TriangulationType (graded
//    or quasi-acute variants of the shape function, 0..3), iterJacobiDeriv and
//    iterJacobiMetric (Jacobi smoothing sweeps of the derivatives and of the metric),
//    rmax (unused by MetricPk itself): no equivalent; accepted, ignored, noted.
// Once any MetricPk name is given, the options it shares with us that the script left
// unset take MetricPk's defaults (kDeg=2, rDeg=1, pExp=2, mass=1000): the call means what
// it meant with MetricPk.
#include <optional>
#include <string>
#include <vector>

namespace anisometric::plugin {

struct PluginNames {
  // our spelling
  std::optional<long> degree;
  std::optional<std::string> norm;
  std::optional<double> p;
  std::optional<double> target;
  bool derivatives = false;
  // MetricPk's spelling
  std::optional<long> kDeg, rDeg;
  std::optional<double> pExp, mass;
  bool Derivatives = false;
  std::optional<long> MetricType, TriangulationType, iterJacobiDeriv, iterJacobiMetric;
  std::optional<double> rmax;
};

enum class DerivativesArray { None, Ours, MetricPk };

struct ResolvedNames {
  std::optional<long> degree;
  std::optional<std::string> norm;
  std::optional<double> p;
  std::optional<double> target;
  DerivativesArray derivatives = DerivativesArray::None;
  bool metricpk_spelling = false;  // some MetricPk name was given
  std::vector<std::string> notes;  // one line each, to print
};

// target = (4/sqrt 3) * mass: the predicted triangle count of a metric of that mass.
double target_of_mass(double mass);

ResolvedNames resolve_names(const PluginNames& names);

}  // namespace anisometric::plugin
