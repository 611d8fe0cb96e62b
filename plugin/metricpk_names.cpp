// MetricPk's named parameters -> anisoMetric's options (see metricpk_names.hpp).
#include "metricpk_names.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace anisometric::plugin {

namespace {

// MetricPk's defaults (MetricPk.cpp: kDeg=2, rDeg=1, pExp=2, mass=1000).
constexpr long kMetricPkDegree = 2;
constexpr long kMetricPkRDeg = 1;
constexpr double kMetricPkMass = 1000;
constexpr long kLargestDegree = 3;  // the highest degree with a metric here (P3, m = 4)

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

template <class A, class B>
void refuse_both(const A& ours, const B& theirs, const char* our_name, const char* their_name) {
  if (ours && theirs)
    throw std::invalid_argument(std::string("give either ") + our_name + "= or " + their_name +
                                "= (MetricPk's name for the same option), not both");
}

void refuse_mixed_spellings(const PluginNames& n) {
  refuse_both(n.degree, n.kDeg, "degree", "kDeg");
  refuse_both(n.norm, n.rDeg, "norm", "rDeg");
  refuse_both(n.p, n.pExp, "p", "pExp");
  refuse_both(n.target, n.mass, "target", "mass");
  refuse_both(n.derivatives, n.Derivatives, "derivatives", "Derivatives");
}

bool uses_metricpk_spelling(const PluginNames& n) {
  return n.kDeg || n.rDeg || n.pExp || n.mass || n.Derivatives || n.MetricType || n.TriangulationType ||
         n.iterJacobiDeriv || n.iterJacobiMetric || n.rmax;
}

long degree_of_kdeg(long k, std::vector<std::string>& notes) {
  if (k < 1 || k > 4) throw std::invalid_argument("kDeg must be 1..4 (MetricPk's range), got " + num(k));
  if (k > kLargestDegree) {
    notes.push_back("kDeg=" + num(k) + ": no P" + num(k) + " metric here; using the P" + num(kLargestDegree) +
                    " metric (kDeg=" + num(kLargestDegree) + "), the nearest");
    return kLargestDegree;
  }
  return k;
}

// rDeg = 0 -> L^p, 1 -> W^{1,p}; p = 2 gets the names L2 / H1.
std::string norm_of_rdeg(long r, std::optional<double> p) {
  if (r != 0 && r != 1)
    throw std::invalid_argument("rDeg=" + num(r) +
                                " has no equivalent: the thesis' metrics measure the error in L^p "
                                "(rDeg=0) or in the W^{1,p} semi-norm (rDeg=1)");
  const bool p2 = !p || *p == 2;
  if (r == 0) return p2 ? "L2" : "Lp";
  return p2 ? "H1" : "W1p";
}

void check_metricpk_values(const PluginNames& n) {
  if (n.pExp && !(*n.pExp >= 1))
    throw std::invalid_argument("pExp must be >= 1 (or 1e300 for infinity), got " + num(*n.pExp));
  if (n.mass && !(*n.mass > 0 && std::isfinite(*n.mass)))
    throw std::invalid_argument("mass must be > 0, got " + num(*n.mass));
  if (n.MetricType && (*n.MetricType < 0 || *n.MetricType > 2))
    throw std::invalid_argument("MetricType must be 0, 1 or 2 (MetricPk's range), got " + num(*n.MetricType));
  if (n.TriangulationType && (*n.TriangulationType < 0 || *n.TriangulationType > 3))
    throw std::invalid_argument("TriangulationType must be 0..3 (MetricPk's range), got " +
                                num(*n.TriangulationType));
  if ((n.iterJacobiDeriv && *n.iterJacobiDeriv < 0) || (n.iterJacobiMetric && *n.iterJacobiMetric < 0))
    throw std::invalid_argument("iterJacobiDeriv and iterJacobiMetric must be >= 0");
}

void note_ignored(const PluginNames& n, std::vector<std::string>& notes) {
  if (n.MetricType)
    notes.push_back("MetricType=" + num(*n.MetricType) +
                    " ignored: it picks one of MetricPk's equivalents of the shape function; anisoMetric "
                    "uses the thesis' optimal shape matrix itself");
  if (n.TriangulationType)
    notes.push_back("TriangulationType=" + num(*n.TriangulationType) +
                    " ignored: no equivalent; for the thesis' graded / quasi-acute regularisation use "
                    "grading= / lipschitz=");
  if (n.iterJacobiDeriv || n.iterJacobiMetric)
    notes.push_back("iterJacobiDeriv / iterJacobiMetric ignored: anisoMetric recovers derivatives by local "
                    "least-squares fits and does not smooth the metric");
  if (n.rmax) notes.push_back("rmax ignored (MetricPk does not use it either); use hmax=");
}

}  // namespace

double target_of_mass(double mass) { return 4 / std::sqrt(3.0) * mass; }

ResolvedNames resolve_names(const PluginNames& n) {
  refuse_mixed_spellings(n);
  check_metricpk_values(n);
  ResolvedNames r;
  r.metricpk_spelling = uses_metricpk_spelling(n);
  r.degree = n.kDeg ? std::optional<long>(degree_of_kdeg(*n.kDeg, r.notes)) : n.degree;
  r.p = n.pExp ? n.pExp : n.p;
  r.norm = n.rDeg ? std::optional<std::string>(norm_of_rdeg(*n.rDeg, r.p)) : n.norm;
  r.target = n.mass ? std::optional<double>(target_of_mass(*n.mass)) : n.target;
  r.derivatives = n.Derivatives ? DerivativesArray::MetricPk
                  : n.derivatives ? DerivativesArray::Ours
                                  : DerivativesArray::None;
  if (r.metricpk_spelling) {
    if (!r.degree) r.degree = kMetricPkDegree;
    if (!r.norm) r.norm = norm_of_rdeg(kMetricPkRDeg, r.p);
    if (!r.target) r.target = target_of_mass(kMetricPkMass);
  }
  note_ignored(n, r.notes);
  return r;
}

}  // namespace anisometric::plugin
