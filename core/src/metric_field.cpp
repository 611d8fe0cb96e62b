// From derivatives to a Riemannian metric field. Spec "From shape matrix to metric";
// thesis secOptAniso4p2 (L^p) and eq. optMetric (W^{1,p}).
#include "anisometric/metric_field.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/shape_matrix.hpp"

namespace anisometric {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Condition-number safety net applied to every shape matrix, whatever alpha: a rank-one
// shape matrix (det [pi] = 0 in P1, for instance) would otherwise make (det H)^e infinite.
constexpr double kMaxAnisotropy = 1e6;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// P3 (m = 4): no closed form (thesis section secOptAniso5), both generators are the numerical
// optimum with a floor relative to the largest inscribed disc (ratio 1/alpha^2), then the cap
// so that cond <= alpha^2 always holds. As for L^p P2, alpha = 0 ("no limit") still needs the
// floor, because the raw optimum is unbounded when pi has a triple root (x^3 y): the safety net
// kMaxAnisotropy is used.
Sym2 shape_matrix_p3(const MetricSpec& spec, std::span<const double> v) {
  const Quartic pi = Quartic::from_derivatives(v[0], v[1], v[2], v[3], v[4]);
  const double a = spec.alpha == 0 ? kMaxAnisotropy : spec.alpha;
  const double ratio = 1 / (a * a);
  const Sym2 h = spec.norm == Norm::Lp ? shape_lp_p3_relative(pi, ratio) : shape_w1p_p3(pi, ratio);
  return cap_anisotropy(h, a);
}

}  // namespace

void MetricSpec::validate() const {
  if (!(p >= 1)) throw std::invalid_argument(fmt::format("p must be >= 1 (or inf), got {}", p));
  if (degree < 1 || degree > 3) throw std::invalid_argument(fmt::format("degree must be 1, 2 or 3, got {}", degree));
  // beyond kMaxAnisotropy the safety net binds anyway (and 1/alpha^2 would underflow)
  if (!(alpha == 0 || (alpha >= 1 && alpha <= kMaxAnisotropy)))
    throw std::invalid_argument(fmt::format("alpha must be 0 (no limit) or in [1, 1e6], got {}", alpha));
}

Norm parse_norm(const std::string& name, double* p_if_fixed) {
  const std::string n = lower(name);
  if (n == "l2" || n == "h1") {
    if (p_if_fixed) *p_if_fixed = 2;
    return n == "l2" ? Norm::Lp : Norm::W1p;
  }
  if (n == "lp") return Norm::Lp;
  if (n == "w1p") return Norm::W1p;
  throw std::invalid_argument(fmt::format("unknown norm '{}' (expected L2, Lp, H1 or W1p)", name));
}

std::string norm_name(Norm norm, double p) {
  if (p == 2) return norm == Norm::Lp ? "L2" : "H1";
  return norm == Norm::Lp ? "Lp" : "W1p";
}

Sym2 shape_matrix(const MetricSpec& spec, std::span<const double> v) {
  const std::size_t expected = static_cast<std::size_t>(spec.order() + 1);
  if (v.size() != expected)
    throw std::invalid_argument(fmt::format("degree {} needs {} derivative values (order {}), got {}", spec.degree,
                                            expected, spec.order(), v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument("non-finite derivative value");
  const double alpha = spec.alpha;
  if (spec.degree == 1) {
    const Quadratic pi = Quadratic::from_derivatives(v[0], v[1], v[2]);
    if (spec.norm == Norm::Lp) {
      // Diameter constraint (eq. family2) with the floor tied to the largest eigenvalue,
      // so that cond <= alpha^2 and the construction stays homogeneous in pi.
      if (alpha == 0) return shape_lp_p1(pi);
      const Eigen2 e = eigen(pi.matrix());  // one decomposition for both steps
      const double l1 = std::fabs(e.l1), l2 = std::fabs(e.l2);
      const double floor = std::fmax(l1, l2) / (alpha * alpha);
      return from_eigen(std::fmax(l1, floor), std::fmax(l2, floor), e.cs, e.sn);
    }
    const Sym2 m = shape_w1p_p1(pi);
    return alpha == 0 ? m : cap_anisotropy(m, alpha);
  }
  if (spec.degree == 3) return shape_matrix_p3(spec, v);
  const Cubic pi = Cubic::from_derivatives(v[0], v[1], v[2], v[3]);
  if (spec.norm == Norm::Lp) {
    // h_{pi, floor} of Proposition family3 with floor = mu_pi / alpha^2 (the largest inscribed
    // disc's eigenvalue over alpha^2), then the cap so that cond <= alpha^2 always holds.
    // alpha = 0 ("no limit") still needs the constrained family, because the raw optimum
    // does not exist for cubics with a double root (x^2 y): it uses the safety net kMaxAnisotropy.
    const double a = alpha == 0 ? kMaxAnisotropy : alpha;
    return cap_anisotropy(shape_lp_p2_relative(pi, 1 / (a * a)), a);
  }
  const Sym2 m = shape_w1p_p2(pi);
  return alpha == 0 ? m : cap_anisotropy(m, alpha);
}

double equidistribution_exponent(const MetricSpec& spec) {
  const double m = spec.order();
  if (spec.p == kInf) return 0;
  if (spec.norm == Norm::Lp) return -1.0 / (m * spec.p + 2);  // secOptAniso4p2
  const double tau = 1.0 / ((m - 1) / 2 + 1 / spec.p);        // eq. optMetric
  return -tau / (2 * spec.p);
}

void MetricOptions::validate() const {
  spec.validate();
  if (!(target_triangles > 0) || !std::isfinite(target_triangles))
    throw std::invalid_argument(fmt::format("target must be a positive number of triangles, got {}", target_triangles));
  if (!(hmin > 0) || !(hmax > hmin) || !std::isfinite(hmax))
    throw std::invalid_argument(fmt::format("need 0 < hmin < hmax < inf, got hmin={} hmax={}", hmin, hmax));
}

double predicted_triangle_count(const TriangleMesh& mesh, std::span<const Sym2> metric) {
  if (metric.size() != mesh.num_vertices()) throw std::invalid_argument("metric size differs from vertex count");
  std::vector<double> root(metric.size());
  for (std::size_t v = 0; v < metric.size(); ++v) root[v] = std::sqrt(std::fmax(metric[v].det(), 0.0));
  double sum = 0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& tri = mesh.triangles[t];
    sum += mesh.area(t) * (root[tri[0]] + root[tri[1]] + root[tri[2]]) / 3;
  }
  return 4 / std::sqrt(3.0) * sum;
}

namespace {

// The unscaled metric g = (det H)^e H, computed on H normalised by its largest eigenvalue s:
// g = s^(1 + 2e) (det Hn)^e Hn, so that no power of a tiny determinant under/overflows.
// Returned as eigen-decomposition so that scaling and clamping are cheap.
Eigen2 unscaled_metric(const Sym2& shape, double e) {
  Eigen2 eig = eigen(shape);
  eig.l1 = std::fmax(eig.l1, 0.0);
  eig.l2 = std::fmax(eig.l2, eig.l1 / (kMaxAnisotropy * kMaxAnisotropy));
  const double s = eig.l1;
  if (!(s > 0) || !std::isfinite(s)) return {0, 0, eig.cs, eig.sn};
  const double ratio = eig.l2 / s;                                // in (0, 1]
  const double factor = std::pow(s, 1 + 2 * e) * std::pow(ratio, e);  // s^(1+2e) det(Hn)^e
  return {factor, factor * ratio, eig.cs, eig.sn};
}

struct ScaleSolution {
  double scale = 1, count = 0;
};

// Solve count(C) = target for count(C) = 4/sqrt3 sum_v w_v sqrt(clamp(C l1) clamp(C l2)),
// w_v the integral of the vertex's hat function. Without clamps count is linear in C; with
// them it is continuous and non-decreasing: bracket in log C, then a safeguarded secant in
// (log C, log count). Unreachable targets saturate at the clamps.
ScaleSolution solve_scale(const TriangleMesh& mesh, const std::vector<Eigen2>& g, double target, double hmin,
                          double hmax) {
  const std::size_t n = g.size();
  std::vector<double> weight(n, 0.0);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const double a = mesh.area(t) / 3;
    for (int k : mesh.triangles[t]) weight[k] += a;
  }
  const double lmin = 1 / (hmax * hmax), lmax = 1 / (hmin * hmin);
  auto clampl = [&](double l) { return std::clamp(l, lmin, lmax); };
  auto count = [&](double scale) {
    double sum = 0;
    for (std::size_t v = 0; v < n; ++v) sum += weight[v] * std::sqrt(clampl(scale * g[v].l1) * clampl(scale * g[v].l2));
    return 4 / std::sqrt(3.0) * sum;
  };
  double unclamped = 0;
  for (std::size_t v = 0; v < n; ++v) unclamped += weight[v] * std::sqrt(g[v].l1 * g[v].l2);
  unclamped *= 4 / std::sqrt(3.0);
  double scale = unclamped > 0 ? target / unclamped : 1.0;
  if (!std::isfinite(scale) || scale <= 0) scale = 1.0;
  const double cmin = count(0.0), cmax = count(1e300);
  if (target <= cmin) return {0.0, cmin};
  if (target >= cmax) return {1e300, cmax};
  double lo = scale, hi = scale;
  double clo = count(lo), chi = clo;
  while (clo > target) lo /= 2, clo = count(lo);
  while (chi < target) hi *= 2, chi = count(hi);
  for (int it = 0; it < 200; ++it) {
    double mid;
    if (chi > clo) {
      const double s = (std::log(target) - std::log(clo)) / (std::log(chi) - std::log(clo));
      mid = std::exp(std::log(lo) + std::clamp(s, 0.05, 0.95) * (std::log(hi) - std::log(lo)));
    } else {
      mid = std::sqrt(lo * hi);
    }
    const double cm = count(mid);
    if (std::fabs(cm - target) <= 1e-9 * target) return {mid, cm};
    if (cm < target) lo = mid, clo = cm;
    else hi = mid, chi = cm;
    if (hi / lo - 1 < 1e-14) break;
  }
  return std::fabs(clo - target) < std::fabs(chi - target) ? ScaleSolution{lo, clo} : ScaleSolution{hi, chi};
}

std::vector<Sym2> apply_scale(const std::vector<Eigen2>& g, double scale, double hmin, double hmax) {
  const double lmin = 1 / (hmax * hmax), lmax = 1 / (hmin * hmin);
  std::vector<Sym2> metric(g.size());
  for (std::size_t v = 0; v < g.size(); ++v)
    metric[v] = from_eigen(std::clamp(scale * g[v].l1, lmin, lmax), std::clamp(scale * g[v].l2, lmin, lmax), g[v].cs,
                           g[v].sn);
  return metric;
}

}  // namespace

MetricFieldResult build_metric_field(const TriangleMesh& mesh, const DerivativeField& derivatives,
                                     const MetricOptions& options) {
  options.validate();
  const MetricSpec& spec = options.spec;
  if (derivatives.order != spec.order())
    throw std::invalid_argument(fmt::format("degree {} needs derivatives of order {}, got order {}", spec.degree,
                                            spec.order(), derivatives.order));
  const std::size_t n = mesh.num_vertices();
  if (derivatives.size() != n || derivatives.values.size() != n * static_cast<std::size_t>(spec.order() + 1))
    throw std::invalid_argument(
        fmt::format("derivative field has {} vertices, mesh has {}", derivatives.size(), n));
  const double e = equidistribution_exponent(spec);

  std::vector<Eigen2> g(n);
  for (std::size_t v = 0; v < n; ++v) {
    try {
      const Sym2 shape = shape_matrix(spec, derivatives.at(v));
      if (!shape.finite()) throw std::invalid_argument("derivatives too large: the shape matrix overflows");
      g[v] = unscaled_metric(shape, e);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument(fmt::format("vertex {}: {}", v, err.what()));
    }
  }
  const ScaleSolution sol = solve_scale(mesh, g, options.target_triangles, options.hmin, options.hmax);
  MetricFieldResult result;
  result.metric = apply_scale(g, sol.scale, options.hmin, options.hmax);
  result.scale = sol.scale;
  result.predicted_triangles = sol.count;
  return result;
}

double rescale_to_target(const TriangleMesh& mesh, std::vector<Sym2>& metric, double target, double hmin,
                         double hmax) {
  if (metric.size() != mesh.num_vertices()) throw std::invalid_argument("metric size differs from vertex count");
  if (!(target > 0) || !(hmin > 0) || !(hmax > hmin)) throw std::invalid_argument("rescale_to_target: bad target or bounds");
  std::vector<Eigen2> g(metric.size());
  for (std::size_t v = 0; v < metric.size(); ++v) g[v] = eigen(metric[v]);
  const ScaleSolution sol = solve_scale(mesh, g, target, hmin, hmax);
  metric = apply_scale(g, sol.scale, hmin, hmax);
  return sol.scale;
}

}  // namespace anisometric
