// From derivatives to a Riemannian metric field: shape matrix -> metric; thesis
// secOptAniso4p2 (L^p) and eq. optMetric (W^{1,p}).
#include "anisometric/metric_field.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/metric_algebra.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/shape_matrix.hpp"

namespace anisometric {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Condition-number safety net applied to every shape matrix, whatever alpha: a rank-one
// shape matrix (det [pi] = 0 in P1, for instance) would otherwise make (det H)^e infinite.
constexpr double kMaxAnisotropy = 1e6;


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

// The floor on the eigenvalues of a P3 optimum and the cap (the optimum itself does not depend
// on the floor, so the diameter rounds reuse it).
Sym2 floored_p3(const MetricSpec& spec, const Sym2& optimum, double floor) {
  if (floor == 0) return optimum;
  const Eigen2 e = eigen(optimum);
  const Sym2 m = from_eigen(std::fmax(e.l1, floor), std::fmax(e.l2, floor), e.cs, e.sn);
  return spec.alpha == 0 ? m : cap_anisotropy(m, spec.alpha);
}

}  // namespace

void MetricSpec::validate() const {
  if (!(p >= 1)) throw std::invalid_argument(fmt::format("p must be >= 1 (or inf), got {}", p));
  if (degree < 1 || degree > 3) throw std::invalid_argument(fmt::format("degree must be 1, 2 or 3, got {}", degree));
  // beyond kMaxAnisotropy the safety net binds anyway (and 1/alpha^2 would underflow)
  if (!(alpha == 0 || (alpha >= 1 && alpha <= kMaxAnisotropy)))
    throw std::invalid_argument(fmt::format("alpha must be 0 (no limit) or in [1, 1e6], got {}", alpha));
}

Sym2 shape_matrix(const MetricSpec& spec, std::span<const double> v) { return shape_matrix(spec, v, 0.0); }

Sym2 shape_matrix(const MetricSpec& spec, std::span<const double> v, double floor) {
  const std::size_t expected = static_cast<std::size_t>(spec.order() + 1);
  if (v.size() != expected)
    throw std::invalid_argument(fmt::format("degree {} needs {} derivative values (order {}), got {}", spec.degree,
                                            expected, spec.order(), v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument("non-finite derivative value");
  if (!(floor >= 0) || !std::isfinite(floor)) throw std::invalid_argument("the diameter floor must be finite and >= 0");
  const double alpha = spec.alpha;
  auto floored = [floor](const Sym2& m) {
    if (floor == 0) return m;
    const Eigen2 e = eigen(m);
    return from_eigen(std::fmax(e.l1, floor), std::fmax(e.l2, floor), e.cs, e.sn);
  };
  if (spec.degree == 1) {
    const Quadratic pi = Quadratic::from_derivatives(v[0], v[1], v[2]);
    if (spec.norm == Norm::Lp) {
      // Diameter constraint (eq. family2): the absolute floor, and the floor tied to the
      // largest eigenvalue (cond <= alpha^2, homogeneous in pi).
      if (alpha == 0) return floor > 0 ? shape_lp_p1(pi, floor) : shape_lp_p1(pi);
      const Eigen2 e = eigen(pi.matrix());  // one decomposition for both steps
      const double l1 = std::fabs(e.l1), l2 = std::fabs(e.l2);
      const double f = std::fmax(std::fmax(l1, l2) / (alpha * alpha), floor);
      return from_eigen(std::fmax(l1, f), std::fmax(l2, f), e.cs, e.sn);
    }
    const Sym2 m = floored(spec.any_orientation ? shape_w1p_p1_any_orientation(pi) : shape_w1p_p1(pi));
    return alpha == 0 ? m : cap_anisotropy(m, alpha);
  }
  if (spec.degree == 3)  // no constrained family for quartics: the floor on the eigenvalues
    return floored_p3(spec, shape_matrix_p3(spec, v), floor);
  const Cubic pi = Cubic::from_derivatives(v[0], v[1], v[2], v[3]);
  if (spec.norm == Norm::Lp) {
    // h_{pi, floor} of Proposition family3 with floor = mu_pi / alpha^2 (the largest inscribed
    // disc's eigenvalue over alpha^2), then the cap so that cond <= alpha^2 always holds.
    // alpha = 0 ("no limit") still needs the constrained family, because the raw optimum
    // does not exist for cubics with a double root (x^2 y): the absolute floor when given,
    // else the safety net kMaxAnisotropy.
    if (alpha == 0 && floor > 0) return shape_lp_p2(pi, floor);
    const double a = alpha == 0 ? kMaxAnisotropy : alpha;
    const Sym2 m = cap_anisotropy(shape_lp_p2_relative(pi, 1 / (a * a)), a);
    return floor > 0 ? cap_anisotropy(floored(m), a) : m;
  }
  const Sym2 m = floored(shape_w1p_p2(pi));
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
  if (!(max_diameter >= 0) || !std::isfinite(max_diameter))
    throw std::invalid_argument(fmt::format("max_diameter must be finite and >= 0 (0 = off), got {}", max_diameter));
}

double diameter_bound(double factor, double area, double target_triangles) {
  if (!(factor >= 0) || !std::isfinite(factor)) throw std::invalid_argument(fmt::format("diameter factor must be >= 0, got {}", factor));
  if (!(area > 0) || !(target_triangles > 0)) throw std::invalid_argument("diameter_bound: area and count must be positive");
  return factor * std::sqrt(4 * area / (std::sqrt(3.0) * target_triangles));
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

// Below this many vertices the loops run on one thread: a parallel region costs more.
constexpr std::size_t kParallelMinimum = 4096;

// The unscaled metric g = (det H)^e H, computed on H normalised by its largest eigenvalue s:
// g = s^(1 + 2e) (det Hn)^e Hn, so that no power of a tiny determinant under/overflows.
// Returned as eigen-decomposition so that scaling and clamping are cheap.
// `shape_l1`: the largest eigenvalue of the shape itself (before the safety net).
Eigen2 unscaled_metric(const Sym2& shape, double e, double& shape_l1) {
  Eigen2 eig = eigen(shape);
  shape_l1 = eig.l1;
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
// w_v: the integral of the hat function of v (a third of the area of its triangles).
std::vector<double> hat_integrals(const TriangleMesh& mesh) {
  std::vector<double> weight(mesh.num_vertices(), 0.0);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const double a = mesh.area(t) / 3;
    for (int k : mesh.triangles[t]) weight[k] += a;
  }
  return weight;
}

ScaleSolution solve_scale(const std::vector<double>& weight, const std::vector<Eigen2>& g, double target, double hmin,
                          double hmax) {
  const std::size_t n = g.size();
  const double lmin = 1 / (hmax * hmax), lmax = 1 / (hmin * hmin);
  auto clampl = [&](double l) { return std::clamp(l, lmin, lmax); };
  auto count = [&](double scale) {
    return 4 / std::sqrt(3.0) * chunked_sum(n, [&](std::size_t v) {
             return weight[v] * std::sqrt(clampl(scale * g[v].l1) * clampl(scale * g[v].l2));
           });
  };
  const double unclamped =
      4 / std::sqrt(3.0) * chunked_sum(n, [&](std::size_t v) { return weight[v] * std::sqrt(g[v].l1 * g[v].l2); });
  double scale = unclamped > 0 ? target / unclamped : 1.0;
  if (!std::isfinite(scale) || scale <= 0) scale = 1.0;
  // no clamp binds at the linear solution (the usual case): it is the solution
  double largest = 0, smallest = kInf;
  for (const Eigen2& e : g) largest = std::fmax(largest, e.l1), smallest = std::fmin(smallest, e.l2);
  if (unclamped > 0 && scale * largest <= lmax && scale * smallest >= lmin) return {scale, count(scale)};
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
#pragma omp parallel for schedule(static) if (g.size() > kParallelMinimum)
  for (std::size_t v = 0; v < g.size(); ++v)
    metric[v] = from_eigen(std::clamp(scale * g[v].l1, lmin, lmax), std::clamp(scale * g[v].l2, lmin, lmax), g[v].cs,
                           g[v].sn);
  return metric;
}

// The smallest shape above both (metric intersection). Shapes may be semi-definite (a rank-one
// Hessian, no derivative at all): the dominant one when one dominates, else the intersection
// of both lifted by 1e-12 of the larger trace (below the safety net cond <= 1e12).
Sym2 dominant_shape(const Sym2& a, const Sym2& b) {
  if (dominates(a, b, 0)) return a;
  if (dominates(b, a, 0)) return b;
  const double eps = 1e-12 * std::fmax(a.a + a.c, b.a + b.c);
  return intersect(Sym2{a.a + eps, a.b, a.c + eps}, Sym2{b.a + eps, b.b, b.c + eps});
}

// The vertex patches (the vertex and its edge neighbours) of MetricOptions::patch_supremum.
struct Patches {
  EdgeTable edges;
  VertexEdges rows;
};

Patches build_patches(const TriangleMesh& mesh) {
  Patches p{build_edges(mesh), {}};
  p.rows = vertex_edges(p.edges, mesh.num_vertices());
  return p;
}

// shape_v <- the intersection of the shapes of the patch of v (thesis section secOptAniso3:
// pi over the element, up to its modulus of continuity, rather than at the vertex).
void patch_supremum(const Patches& p, std::vector<Sym2>& shapes) {
  const std::vector<Sym2> point = shapes;
#pragma omp parallel for schedule(static) if (point.size() > kParallelMinimum)
  for (std::size_t v = 0; v < point.size(); ++v) {
    Sym2 s = point[v];
    for (int e : p.rows.row(static_cast<int>(v))) {
      const auto& ed = p.edges.edges[static_cast<std::size_t>(e)];
      s = dominant_shape(s, point[static_cast<std::size_t>(ed[0]) == v ? ed[1] : ed[0]]);
    }
    shapes[v] = s;
  }
}

// The shape matrices of every vertex with the floors delta (empty: none); p3 (empty for P1/P2):
// the P3 optima without floor, of which only the eigenvalues are floored. Throws
// std::invalid_argument naming the first vertex (in vertex order) whose derivatives give no
// finite shape.
std::vector<Sym2> point_shapes(const DerivativeField& derivatives, const MetricOptions& options,
                               const std::vector<double>& delta, const std::vector<Sym2>& p3) {
  const std::size_t n = derivatives.size();
  std::vector<Sym2> shapes(n);
  std::vector<std::uint8_t> failed(n, 0);
  auto shape_at = [&](std::size_t v) {
    const double floor = delta.empty() ? 0.0 : delta[v];
    return p3.empty() ? shape_matrix(options.spec, derivatives.at(v), floor) : floored_p3(options.spec, p3[v], floor);
  };
#pragma omp parallel for schedule(static) if (n > kParallelMinimum)
  for (std::size_t v = 0; v < n; ++v) {
    try {
      shapes[v] = shape_at(v);
      if (!shapes[v].finite()) failed[v] = 1;
    } catch (const std::invalid_argument&) {
      failed[v] = 2;
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (failed[v] == 1)
      throw std::invalid_argument(fmt::format("vertex {}: derivatives too large: the shape matrix overflows", v));
    if (failed[v] == 2) {
      try {
        shape_at(v);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument(fmt::format("vertex {}: {}", v, err.what()));
      }
    }
  }
  return shapes;
}

// point_shapes, then the patch supremum when asked for.
std::vector<Sym2> shapes_of(const DerivativeField& derivatives, const MetricOptions& options,
                            const std::vector<double>& delta, const Patches* patches, const std::vector<Sym2>& p3) {
  std::vector<Sym2> shapes = point_shapes(derivatives, options, delta, p3);
  if (patches) patch_supremum(*patches, shapes);
  return shapes;
}

// The unscaled metrics of the shapes, and their largest eigenvalues (for the floors below).
void unscaled_metrics(const std::vector<Sym2>& shapes, double e, std::vector<Eigen2>& g, std::vector<double>& l1) {
  g.resize(shapes.size());
  l1.resize(shapes.size());
#pragma omp parallel for schedule(static) if (shapes.size() > kParallelMinimum)
  for (std::size_t v = 0; v < shapes.size(); ++v) g[v] = unscaled_metric(shapes[v], e, l1[v]);
}

// The floor delta_v = 1 / (C (det h_v)^e D^2) of the diameter constraint from the current
// unscaled metric (g, l1 = its shape's largest eigenvalue): (det h)^e = g.l1 / h.l1; a zero
// shape (no derivative) gives the fixed point of delta = 1 / (C delta^(2e) D^2) directly.
double diameter_floor(const Eigen2& g, double l1, double scale, double d2, double e) {
  const double factor = g.l1 > 0 ? g.l1 / l1 : std::pow(1 / (scale * d2), 2 * e / (1 + 2 * e));
  return 1 / (scale * factor * d2);
}

// What the rounds of one vertex start from when the constrained shape floors the eigenvalues:
// its unconstrained metric and the logs of its shape's eigenvalues. A floor at most the shape's
// smallest eigenvalue leaves it unchanged (the unconstrained optimum satisfies the constraint:
// eq. family2, Proposition family3). L^p P2 without alpha has an absolute floor instead of the
// relative one of the unconstrained shape: there every floor is computed (vertex_rounds).
// `eigenvalue_floor`: the constrained shape is the unconstrained one with its eigenvalues
// floored, max(l_i, delta) in its frame, for every generator but L^p P2 without alpha: L^p P1
// (eigenvalues max(|lambda_i|, lambda_max / alpha^2, delta), eq. family2); the others floor the
// eigenvalues and cap the anisotropy (l_2 >= l_1 / alpha^2, cap_anisotropy), two maps of the
// eigenvalues in one frame that commute, and flooring a capped shape keeps it capped. Then the
// rounds run on log l_i (ln[0] >= ln[1]) without building any matrix.
struct Unconstrained {
  std::vector<Eigen2> g;
  bool eigenvalue_floor = false;
  std::vector<std::array<double, 2>> ln;  // log of the shape's eigenvalues (-inf for <= 0)
};

bool floors_eigenvalues(const MetricSpec& spec) {
  return !(spec.norm == Norm::Lp && spec.degree == 2 && spec.alpha == 0);
}

Unconstrained unconstrained(const std::vector<Sym2>& shapes, const MetricSpec& spec, const std::vector<Eigen2>& g) {
  Unconstrained u{{}, floors_eigenvalues(spec), {}};
  if (!u.eigenvalue_floor) return u;
  u.g = g;
  u.ln.resize(shapes.size());
  auto log_of = [](double l) { return l > 0 ? std::log(l) : -kInf; };
  for_each_chunk(shapes.size(), [&](std::size_t b, std::size_t end) {
    for (std::size_t v = b; v < end; ++v) {
      const Eigen2 eig = eigen(shapes[v]);
      u.ln[v] = {log_of(eig.l1), log_of(eig.l2)};
    }
  });
  return u;
}

// The rounds of one vertex for an eigenvalue floor, in logs: ln delta = -ln(C D^2) - ln_factor,
// ln_factor = ln (det h)^e = e (ln a + ln b) with a, b the floored eigenvalues (b >= a /
// kMaxAnisotropy^2, the safety net of unscaled_metric), kept between rounds; the unscaled metric
// a^(1+e) b^e (1, b/a) in the shape's frame at the end. A zero shape (no derivative) is
// isotropic at the fixed point delta^(1+2e) = 1/(C D^2).
double unconstrained_ln_factor(double e, double l_a, double l_b, double ln_net) {
  return l_a == -kInf ? 0.0 : e * (l_a + std::max(l_b, l_a - ln_net));
}

void vertex_rounds_in_logs(std::size_t v, double e, double ln_cd2, double ln_net, const Unconstrained& u, Eigen2& g,
                           double& ln_factor) {
  const double l_a = u.ln[v][0], l_b = u.ln[v][1];
  double la = -ln_cd2 / (1 + 2 * e), lb = la;
  if (l_a > -kInf) {
    for (int inner = 0; inner < 3; ++inner) {
      const double ln_delta = -ln_cd2 - ln_factor;
      if (ln_delta <= l_b) {  // inactive: the unconstrained shape
        g = u.g[v];
        ln_factor = unconstrained_ln_factor(e, l_a, l_b, ln_net);
        return;
      }
      la = std::max(l_a, ln_delta);  // logs of positive numbers or -inf: no NaN
      lb = std::max(ln_delta, la - ln_net);
      ln_factor = e * (la + lb);
    }
  }
  const double factor = std::exp((1 + e) * la + e * lb);
  g = {factor, factor * std::exp(lb - la), u.g[v].cs, u.g[v].sn};
}

// The inner rounds of one vertex at the scale C (no patch supremum: vertices are independent):
// floor, constrained shape, metric, three times.
void vertex_rounds(std::size_t v, const DerivativeField& derivatives, const MetricOptions& options, double e,
                   double scale, double d2, const std::vector<Sym2>& p3, Eigen2& g, double& l1) {
  for (int inner = 0; inner < 3; ++inner) {
    const double delta = diameter_floor(g, l1, scale, d2, e);
    Sym2 shape;
    try {
      shape = p3.empty() ? shape_matrix(options.spec, derivatives.at(v), delta) : floored_p3(options.spec, p3[v], delta);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument(fmt::format("vertex {}: {}", v, err.what()));
    }
    if (!shape.finite()) throw std::invalid_argument(fmt::format("vertex {}: derivatives too large: the shape matrix overflows", v));
    g = unscaled_metric(shape, e, l1);
  }
}

// The diameter constraint (eq. family2, Proposition family3) tied to the final scale: the
// final metric is C (det h_v)^e h_v; with h_v >= delta_v Id its eigenvalues are >= 1/D^2 when
// delta_v = 1 / (C (det h_v)^e D^2). delta_v depends on h_v (through det, with e < 0: a
// contraction of rate |e| <= 1/4) and C on all of them: rounds of both until C settles (1e-4).
// Without the patch supremum the three inner rounds run per vertex (and stop where the floor
// is inactive); with it the shapes of neighbours couple, so each inner round is a sweep.
// p3: the P3 optima without floor (empty for P1/P2). shapes: the unconstrained shapes.
ScaleSolution constrain_diameter(const std::vector<double>& weight, const DerivativeField& derivatives,
                                 const MetricOptions& options, double e, const Patches* patches,
                                 const std::vector<Sym2>& p3, std::vector<Sym2> shapes, std::vector<Eigen2>& g,
                                 std::vector<double>& l1, ScaleSolution sol) {
  const double d2 = options.max_diameter * options.max_diameter;
  const Unconstrained u = patches ? Unconstrained{} : unconstrained(shapes, options.spec, g);
  std::vector<Sym2>().swap(shapes);
  std::vector<double> delta(patches ? g.size() : 0, 0.0);
  const double ln_net = 2 * std::log(kMaxAnisotropy);
  std::vector<double> ln_factor(u.eigenvalue_floor ? g.size() : 0);
  for (std::size_t v = 0; v < ln_factor.size(); ++v) ln_factor[v] = unconstrained_ln_factor(e, u.ln[v][0], u.ln[v][1], ln_net);
  for (int round = 0; round < 30; ++round) {
    const double previous = sol.scale;
    // saturated at the clamps (e.g. no derivative anywhere: the count does not depend on C)
    if (!(sol.scale > 0) || !(sol.scale < 1e300)) break;
    if (u.eigenvalue_floor) {
      const double ln_cd2 = std::log(sol.scale * d2);
      for_each_chunk(g.size(), [&](std::size_t b, std::size_t end) {
        for (std::size_t v = b; v < end; ++v) vertex_rounds_in_logs(v, e, ln_cd2, ln_net, u, g[v], ln_factor[v]);
      });
    } else if (!patches) {
      for_each_chunk(g.size(), [&](std::size_t b, std::size_t end) {
        for (std::size_t v = b; v < end; ++v) vertex_rounds(v, derivatives, options, e, sol.scale, d2, p3, g[v], l1[v]);
      });
    } else {
      for (int inner = 0; inner < 3; ++inner) {
        for (std::size_t v = 0; v < g.size(); ++v) delta[v] = diameter_floor(g[v], l1[v], sol.scale, d2, e);
        unscaled_metrics(shapes_of(derivatives, options, delta, patches, p3), e, g, l1);
      }
    }
    sol = solve_scale(weight, g, options.target_triangles, options.hmin, options.hmax);
    if (std::fabs(sol.scale / previous - 1) < 1e-4) break;
  }
  return sol;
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
  const std::optional<Patches> patches =
      options.patch_supremum ? std::optional<Patches>(build_patches(mesh)) : std::nullopt;
  const Patches* pp = patches ? &*patches : nullptr;
  // the P3 optima without floor, computed once: the diameter rounds only floor their eigenvalues
  const std::vector<Sym2> p3 = spec.degree == 3 ? point_shapes(derivatives, options, {}, {}) : std::vector<Sym2>{};
  std::vector<Eigen2> g;
  std::vector<double> l1;
  std::vector<Sym2> shapes = shapes_of(derivatives, options, {}, pp, p3);
  unscaled_metrics(shapes, e, g, l1);
  const std::vector<double> weight = hat_integrals(mesh);
  ScaleSolution sol = solve_scale(weight, g, options.target_triangles, options.hmin, options.hmax);
  if (options.max_diameter > 0) sol = constrain_diameter(weight, derivatives, options, e, pp, p3, std::move(shapes), g, l1, sol);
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
  for_each_chunk(metric.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) g[v] = eigen(metric[v]);
  });
  const ScaleSolution sol = solve_scale(hat_integrals(mesh), g, target, hmin, hmax);
  metric = apply_scale(g, sol.scale, hmin, hmax);
  return sol.scale;
}

}  // namespace anisometric
