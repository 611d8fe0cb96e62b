// Errors of P1/P2 Lagrange functions against a known smooth function (the interpolation
// errors of the thesis' tables, chapter W^{1,p}, section secW1P4, and true FE errors).
//
// Quadrature. The integrands |u - u_h|^p and |grad(u - u_h)|^p are smooth on each triangle
// only at the scale of the function: across a sharp layer (width 0.1 in the reference
// function below, comparable to or smaller than a triangle of a coarse or anisotropic mesh)
// a single Dunavant rule on T samples the layer at a few points and can be badly wrong.
// We therefore use a composite rule: T is split into s^2 similar sub-triangles and a
// degree-6 Dunavant rule (12 points) is applied on each. On a sub-triangle of diameter
// diam(T)/s the integrand is well resolved, and the rule error decreases like s^-7 once the
// layer is resolved. An adaptive variant (QuadratureOptions::adaptive_tolerance > 0) doubles
// s per triangle until two levels agree; it is opt-in, the default stays the fixed s = 4.
//
// Measured (bench_errors --accuracy; f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2), relative
// change of the errors L2-P1, H1-P1, L2-P2, H1-P2 from s/2 to s:
//   structured_rectangle(-1,1,-1,1,32,32), 2048 triangles (h = 0.0625 < layer width):
//     s=1->2: 9.0e-4 2.4e-3 1.5e-2 8.2e-3     s=2->4: 8.1e-7 2.3e-8 7.4e-6 3.4e-6
//     s=4->8: 2.0e-9 3.0e-9 2.2e-8 1.6e-8
//   structured_rectangle(-1,1,-1,1,8,8), 128 triangles (h = 0.25, layer under-resolved):
//     s=2->4: 2.2e-3 1.0e-2 1.2e-3 1.1e-2     s=4->8: 6.5e-5 1.4e-3 2.7e-4 1.5e-3
//     s=8->16: < 3e-7
// So s = 4 (192 points per triangle) gives the table errors to ~1e-8 relative on the
// 2000-triangle mesh and to ~1e-3 even when a triangle is wider than the layer; the default
// is s = 4. Raise it for meshes much coarser than the features of f.
// Adaptive, relative error against s = 32 (L2-P1 H1-P1 L2-P2 H1-P2), points per triangle:
//   2048 triangles: tol 1e-2:  73 pts, < 2.7e-6;  tol 1e-3:  94 pts, < 5e-8
//   128 triangles:  tol 1e-2: 312 pts, < 4.6e-4;  tol 1e-3: 810 pts, < 4.3e-7
// (fixed s = 4 on the 128 triangles: up to 1.5e-3). Timings: bench_errors.
#include "anisometric/interpolation_error.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anisometric/lagrange_basis.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/quadrature.hpp"

namespace anisometric {
namespace {

// Reference-element tables at the composite points, structure-of-arrays: weights, and for
// P2 and P3 the Lagrange basis (lagrange_basis.hpp) with its reference gradients; P1 is
// (l0, l1, l2) = (1 - xi - eta, xi, eta) in closed form.
struct BasisTable {
  std::array<std::vector<double>, kMaxLocalNodes> phi, dxi, deta;
};
struct RefTables {
  std::size_t n = 0;
  std::vector<double> xi, eta, w;
  std::array<BasisTable, kMaxLagrangeDegree + 1> basis;  // [degree], degrees 2..max_degree
};

void fill_basis(RefTables& r, int degree) {
  const int nloc = lagrange_local_size(degree);
  BasisTable& b = r.basis[degree];
  for (int k = 0; k < nloc; ++k) {
    b.phi[k].resize(r.n);
    b.dxi[k].resize(r.n);
    b.deta[k].resize(r.n);
  }
  for (std::size_t i = 0; i < r.n; ++i) {
    const LagrangeBasisValues s = lagrange_basis(degree, {1 - r.xi[i] - r.eta[i], r.xi[i], r.eta[i]});
    for (int k = 0; k < nloc; ++k) {  // d/dxi = d/dl1 - d/dl0, d/deta = d/dl2 - d/dl0
      b.phi[k][i] = s.value[k];
      b.dxi[k][i] = s.d1[k][1] - s.d1[k][0];
      b.deta[k][i] = s.d1[k][2] - s.d1[k][0];
    }
  }
}

RefTables make_tables(const QuadratureOptions& q, bool with_nodes, int max_degree) {
  std::vector<QuadraturePoint> pts = composite_rule(q.subdivisions, q.degree);
  if (with_nodes) {
    const auto nodes = composite_nodes(q.subdivisions);
    pts.insert(pts.end(), nodes.begin(), nodes.end());
  }
  RefTables r;
  r.n = pts.size();
  r.xi.resize(r.n);
  r.eta.resize(r.n);
  r.w.resize(r.n);
  for (std::size_t i = 0; i < r.n; ++i) {
    r.xi[i] = pts[i].xi;
    r.eta[i] = pts[i].eta;
    r.w[i] = pts[i].w;
  }
  for (int d = 2; d <= max_degree; ++d) fill_basis(r, d);
  return r;
}

// Values of the exact function at the points of one triangle, and a scratch buffer.
struct PointValues {
  std::vector<double> f, fx, fy, scratch;
};

// Geometry of one triangle: x = p0 + J (xi, eta); grad_x = J^{-T} grad_(xi,eta).
struct Jacobian {
  double j00, j01, j10, j11, inv;
};

// Exponent modes: 1 (p = 1), 2 (p = 2), 0 (other finite p, computed with scaling by the max
// so that |e|^p cannot overflow), 3 (p = infinity).
//
// Returns the mean norm (sum_q w_q |e(x_q)|^p)^(1/p) on one triangle (max_q |e(x_q)| for
// Mode 3), e = u - u_h or grad(u - u_h); c = the local FE coefficients (3, 6 or 10).
// Then ||e||_{L^p(T)} = |T|^(1/p) times this.
template <int Degree, bool Grad, int Mode>
double triangle_mean_norm(const RefTables& ref, PointValues& u, const double* c, const Jacobian& J, double p) {
  const std::size_t n = ref.n;
  double acc = 0;
  // e at point i: (ex, ey) for the gradient, (d, 0) for the value
  const auto error = [&](std::size_t i) -> std::array<double, 2> {
    constexpr int nloc = (Degree + 1) * (Degree + 2) / 2;
    if constexpr (!Grad) {
      double v = 0;
      if constexpr (Degree >= 2)
        for (int k = 0; k < nloc; ++k) v += c[k] * ref.basis[Degree].phi[k][i];
      else
        v = c[0] + (c[1] - c[0]) * ref.xi[i] + (c[2] - c[0]) * ref.eta[i];
      return {u.f[i] - v, 0.0};
    } else {
      double gxi = 0, geta = 0;  // reference gradient of u_h (constant for P1)
      if constexpr (Degree >= 2) {
        for (int k = 0; k < nloc; ++k) {
          gxi += c[k] * ref.basis[Degree].dxi[k][i];
          geta += c[k] * ref.basis[Degree].deta[k][i];
        }
      } else {
        gxi = c[1] - c[0];
        geta = c[2] - c[0];
      }
      return {u.fx[i] - (J.j11 * gxi - J.j10 * geta) * J.inv, u.fy[i] - (J.j00 * geta - J.j01 * gxi) * J.inv};
    }
  };
  const auto square_error = [&](std::size_t i) {
    const auto e = error(i);
    if constexpr (Grad) return e[0] * e[0] + e[1] * e[1];
    else return e[0] * e[0];
  };
  const auto abs_error = [&](std::size_t i) {  // without squaring: no overflow
    const auto e = error(i);
    if constexpr (Grad) return std::hypot(e[0], e[1]);
    else return std::fabs(e[0]);
  };
  if constexpr (Mode == 2) {
    for (std::size_t i = 0; i < n; ++i) acc += ref.w[i] * square_error(i);
    return std::sqrt(acc);
  } else if constexpr (Mode == 1) {
    for (std::size_t i = 0; i < n; ++i) acc += ref.w[i] * abs_error(i);
    return acc;
  } else if constexpr (Mode == 3) {
    for (std::size_t i = 0; i < n; ++i) acc = std::max(acc, abs_error(i));
    return acc;
  } else {
    double m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      u.scratch[i] = abs_error(i);
      m = std::max(m, u.scratch[i]);
    }
    if (m == 0) return 0.0;
    for (std::size_t i = 0; i < n; ++i) acc += ref.w[i] * std::pow(u.scratch[i] / m, p);
    return m * std::pow(acc, 1 / p);
  }
}

using TriangleMeanNorm = double (*)(const RefTables&, PointValues&, const double*, const Jacobian&, double);

template <int Mode>
TriangleMeanNorm pick(int degree, bool grad) {
  if (degree == 1) return grad ? &triangle_mean_norm<1, true, Mode> : &triangle_mean_norm<1, false, Mode>;
  if (degree == 2) return grad ? &triangle_mean_norm<2, true, Mode> : &triangle_mean_norm<2, false, Mode>;
  return grad ? &triangle_mean_norm<3, true, Mode> : &triangle_mean_norm<3, false, Mode>;
}
TriangleMeanNorm pick(int mode, int degree, bool grad) {
  switch (mode) {
    case 1: return pick<1>(degree, grad);
    case 2: return pick<2>(degree, grad);
    case 3: return pick<3>(degree, grad);
    default: return pick<0>(degree, grad);
  }
}

// (sum_T e_T^p)^(1/p), scaled by the max so that it cannot overflow.
double combine(const std::vector<double>& e, int mode, double p) {
  double m = 0;
  for (double x : e) m = std::max(m, x);
  if (mode == 3 || m == 0) return m;
  double s = 0;
  if (mode == 1) {
    for (double x : e) s += x;
    return s;
  }
  if (mode == 2) {
    for (double x : e) s += (x / m) * (x / m);
    return m * std::sqrt(s);
  }
  for (double x : e) s += std::pow(x / m, p);
  return m * std::pow(s, 1 / p);
}

void check_p(double p) {
  if (!(p >= 1)) throw std::invalid_argument("fe_error: exponent p must be >= 1 (or infinity), got " + std::to_string(p));
}

void check_fe(const TriangleMesh& mesh, const EdgeTable& edges, const FeFunction& uh) {
  if (uh.degree < 1 || uh.degree > kMaxLagrangeDegree)
    throw std::invalid_argument("fe_error: FE degree must be 1, 2 or 3, got " + std::to_string(uh.degree));
  if (uh.vertex_values.size() != mesh.num_vertices())
    throw std::invalid_argument("fe_error: " + std::to_string(uh.vertex_values.size()) + " vertex values for " +
                                std::to_string(mesh.num_vertices()) + " vertices");
  for (double v : uh.vertex_values)
    if (!std::isfinite(v)) throw std::invalid_argument("fe_error: non-finite vertex value");
  if (uh.degree == 1) return;  // P1 ignores edge and triangle values
  const std::size_t per_edge = uh.degree - 1, per_cell = uh.degree == 3 ? 1 : 0;
  if (uh.edge_values.size() != per_edge * edges.edges.size())
    throw std::invalid_argument("fe_error: " + std::to_string(uh.edge_values.size()) + " edge values for " +
                                std::to_string(edges.edges.size()) + " edges (degree " +
                                std::to_string(uh.degree) + ")");
  if (per_cell > 0 && uh.cell_values.size() != per_cell * mesh.num_triangles())
    throw std::invalid_argument("fe_error: " + std::to_string(uh.cell_values.size()) + " triangle values for " +
                                std::to_string(mesh.num_triangles()) + " triangles (degree " +
                                std::to_string(uh.degree) + ")");
  for (double v : uh.edge_values)
    if (!std::isfinite(v)) throw std::invalid_argument("fe_error: non-finite edge value");
  for (double v : uh.cell_values)
    if (!std::isfinite(v)) throw std::invalid_argument("fe_error: non-finite triangle value");
}

void check_edges(const TriangleMesh& mesh, const EdgeTable& edges) {
  if (edges.triangle_edges.size() != mesh.num_triangles())
    throw std::invalid_argument("edge table has " + std::to_string(edges.triangle_edges.size()) +
                                " triangles, mesh has " + std::to_string(mesh.num_triangles()));
  const int ne = static_cast<int>(edges.edges.size());
  for (const auto& te : edges.triangle_edges)
    for (int e : te)
      if (e < 0 || e >= ne) throw std::invalid_argument("edge table refers to a missing edge");
}

void check_quadrature(const QuadratureOptions& q) {
  if (q.subdivisions < 1 || q.subdivisions > 64)
    throw std::invalid_argument("quadrature: subdivisions must be in 1..64, got " + std::to_string(q.subdivisions));
  if (!(q.adaptive_tolerance >= 0) || !std::isfinite(q.adaptive_tolerance))
    throw std::invalid_argument("quadrature: adaptive_tolerance must be finite and >= 0");
  if (q.adaptive_tolerance > 0 && (q.max_subdivisions < 1 || q.max_subdivisions > 64))
    throw std::invalid_argument("quadrature: max_subdivisions must be in 1..64, got " +
                                std::to_string(q.max_subdivisions));
}

thread_local std::size_t last_evaluation_count_ = 0;

}  // namespace

namespace {

double checked_value(const SmoothFunction& f, Vec2 z, const char* where, std::size_t i) {
  const double v = f.value(z.x, z.y);
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("interpolate: f is not finite at ") + where + " " + std::to_string(i));
  return v;
}

Vec2 along(Vec2 a, Vec2 b, double s) { return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)}; }

// The values of f at the edge nodes: P2 the midpoint, P3 the points at 1/3 and 2/3 from edges[e][0].
std::vector<double> edge_node_values(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f, int degree) {
  const int nv = static_cast<int>(mesh.num_vertices());
  std::vector<double> out;
  out.reserve(edges.edges.size() * (degree - 1));
  for (std::size_t e = 0; e < edges.edges.size(); ++e) {
    const auto [i, j] = edges.edges[e];
    if (i < 0 || j < 0 || i >= nv || j >= nv) throw std::invalid_argument("interpolate: edge refers to a missing vertex");
    const Vec2 a = mesh.vertices[i], b = mesh.vertices[j];
    for (int k = 1; k < degree; ++k)
      out.push_back(checked_value(f, along(a, b, static_cast<double>(k) / degree), "a node of edge", e));
  }
  return out;
}

}  // namespace

FeFunction interpolate(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f, int degree) {
  if (degree < 1 || degree > kMaxLagrangeDegree)
    throw std::invalid_argument("interpolate: degree must be 1, 2 or 3, got " + std::to_string(degree));
  mesh.validate();
  FeFunction uh;
  uh.degree = degree;
  uh.vertex_values.resize(mesh.num_vertices());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) uh.vertex_values[v] = checked_value(f, mesh.vertices[v], "vertex", v);
  if (degree == 1) return uh;
  check_edges(mesh, edges);
  uh.edge_values = edge_node_values(mesh, edges, f, degree);
  if (degree == 3) {
    uh.cell_values.resize(mesh.num_triangles());
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const auto& tri = mesh.triangles[t];
      const Vec2 p = mesh.vertices[tri[0]], q = mesh.vertices[tri[1]], r = mesh.vertices[tri[2]];
      uh.cell_values[t] = checked_value(f, {(p.x + q.x + r.x) / 3, (p.y + q.y + r.y) / 3}, "the centroid of triangle", t);
    }
  }
  return uh;
}

namespace {

// Evaluates the errors of all requests on one triangle with a given composite rule.
class TriangleEvaluator {
 public:
  std::vector<double> current, coarse;  // scratch of the callers: e_T per request at two levels
  TriangleEvaluator(const TriangleMesh& mesh, const EdgeTable& edges, std::span<const ErrorRequest> requests,
                    const SmoothFunction& u, double p, int mode)
      : current(requests.size()), coarse(requests.size()), mesh_(mesh), edges_(edges), req_(requests), u_(u), p_(p),
        mode_(mode), coef_(requests.size()) {
    for (const auto& r : requests) {
      const bool grad = r.norm == Norm::W1p;
      kernel_.push_back(pick(mode, r.uh->degree, grad));
      fallback_.push_back(pick(0, r.uh->degree, grad));  // scaled, for |e|^2 overflowing
      order_ = std::max(order_, grad ? 1 : 0);
    }
  }

  // Select triangle t: geometry and local FE coefficients.
  void load(std::size_t t) {
    t_ = t;
    const auto& tri = mesh_.triangles[t];
    p0_ = mesh_.vertices[tri[0]];
    const Vec2 p1 = mesh_.vertices[tri[1]], p2 = mesh_.vertices[tri[2]];
    J_ = {p1.x - p0_.x, p2.x - p0_.x, p1.y - p0_.y, p2.y - p0_.y, 0};
    const double det = J_.j00 * J_.j11 - J_.j01 * J_.j10, area = 0.5 * std::fabs(det);
    J_.inv = 1 / det;
    area_factor_ = mode_ == 3 ? 1.0 : mode_ == 2 ? std::sqrt(area) : mode_ == 1 ? area : std::pow(area, 1 / p_);
    for (std::size_t r = 0; r < req_.size(); ++r) {
      const FeFunction& uh = *req_[r].uh;
      auto& c = coef_[r];
      for (int k = 0; k < 3; ++k) c[k] = uh.vertex_values[tri[k]];
      if (uh.degree == 2)
        for (int k = 0; k < 3; ++k) c[3 + k] = uh.edge_values[edges_.triangle_edges[t][k]];
      if (uh.degree == 3) {
        for (int k = 0; k < 3; ++k) {
          const auto ev = p3_edge_values(mesh_, edges_, t, k);
          c[3 + 2 * k] = uh.edge_values[ev[0]];
          c[4 + 2 * k] = uh.edge_values[ev[1]];
        }
        c[9] = uh.cell_values[t];
      }
    }
  }

  // e_T for every request, with the rule `ref`, into e[0..nr).
  void evaluate(const RefTables& ref, double* e) {
    const std::size_t n = ref.n;
    if (val_.f.size() < n) {
      val_.f.resize(n);
      val_.fx.resize(n);
      val_.fy.resize(n);
      val_.scratch.resize(n);
    }
    // the exact function, once per point for all requests
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
      const Taylor3 ft = u_.taylor(p0_.x + J_.j00 * ref.xi[i] + J_.j01 * ref.eta[i],
                                   p0_.y + J_.j10 * ref.xi[i] + J_.j11 * ref.eta[i], order_);
      val_.f[i] = ft.f;
      val_.fx[i] = ft.d1[0];
      val_.fy[i] = ft.d1[1];
      finite &= std::isfinite(ft.f) & std::isfinite(ft.d1[0]) & std::isfinite(ft.d1[1]);
    }
    evaluations_ += n;
    if (!finite)
      throw std::invalid_argument("fe_error: the exact function is not finite (value or gradient) in triangle " +
                                  std::to_string(t_));
    for (std::size_t r = 0; r < req_.size(); ++r) {
      double m = kernel_[r](ref, val_, coef_[r].data(), J_, p_);
      if (std::isinf(m) && mode_ == 2) m = fallback_[r](ref, val_, coef_[r].data(), J_, p_);  // |e|^2 overflowed
      e[r] = m * area_factor_;
      if (!std::isfinite(e[r]))  // inputs are finite: only an overflow gets here
        throw std::overflow_error("fe_error: the error on triangle " + std::to_string(t_) +
                                  " overflows the double range");
    }
  }

 private:
  const TriangleMesh& mesh_;
  const EdgeTable& edges_;
  std::span<const ErrorRequest> req_;
  const SmoothFunction& u_;
  double p_;
  int mode_, order_ = 0;
  std::vector<TriangleMeanNorm> kernel_, fallback_;
  std::vector<std::array<double, kMaxLocalNodes>> coef_;
  PointValues val_;
  std::size_t t_ = 0;
  Vec2 p0_;
  Jacobian J_{};
  double area_factor_ = 1;

 public:
  std::size_t evaluations_ = 0;  // number of evaluations of u
};

// visit(evaluator, t) for every triangle t, in parallel by fixed chunks of triangles when u
// may be evaluated concurrently (each chunk with its own evaluator; e_T depends on T alone,
// so the results do not depend on the number of threads). Returns the evaluations of u.
constexpr std::size_t kTriangleChunk = 256;
template <class Visit>
std::size_t for_each_triangle(const TriangleMesh& mesh, const EdgeTable& edges, std::span<const ErrorRequest> requests,
                              const SmoothFunction& u, double p, int mode, Visit&& visit) {
  std::atomic<std::size_t> evaluations{0};
  for_each_chunk(
      mesh.num_triangles(),
      [&](std::size_t b, std::size_t end) {
        TriangleEvaluator ev(mesh, edges, requests, u, p, mode);
        for (std::size_t t = b; t < end; ++t) visit(ev, t);
        evaluations += ev.evaluations_;
      },
      u.thread_safe(), kTriangleChunk);
  return evaluations;
}

}  // namespace

std::vector<ErrorResult> fe_errors(const TriangleMesh& mesh, const EdgeTable& edges,
                                   std::span<const ErrorRequest> requests, const SmoothFunction& u, double p,
                                   const QuadratureOptions& quadrature) {
  check_p(p);
  check_quadrature(quadrature);
  mesh.validate();
  int max_degree = 1;
  for (const auto& r : requests) {
    if (r.uh == nullptr) throw std::invalid_argument("fe_errors: null FE function");
    max_degree = std::max(max_degree, r.uh->degree);
  }
  if (max_degree >= 2) check_edges(mesh, edges);
  for (const auto& r : requests) check_fe(mesh, edges, *r.uh);
  const std::size_t nr = requests.size(), nt = mesh.num_triangles();
  std::vector<ErrorResult> out(nr);
  for (auto& r : out) r.per_triangle.assign(nt, 0.0);
  if (nr == 0) return out;

  const bool inf = std::isinf(p);
  const int mode = inf ? 3 : p == 2 ? 2 : p == 1 ? 1 : 0;
  auto store = [&](std::size_t t, const std::vector<double>& e) {
    for (std::size_t r = 0; r < nr; ++r) out[r].per_triangle[t] = e[r];
  };
  std::size_t evaluations = 0;
  if (quadrature.adaptive_tolerance == 0 || inf) {  // fixed composite rule
    const RefTables ref = make_tables(quadrature, inf, max_degree);
    evaluations = for_each_triangle(mesh, edges, requests, u, p, mode, [&](TriangleEvaluator& ev, std::size_t t) {
      ev.load(t);
      ev.evaluate(ref, ev.current.data());
      store(t, ev.current);
    });
  } else {
    // Adaptive: levels s = 1, 2, 4, ... <= max_subdivisions. Pass 1: s = 1 and s = 2 on every
    // triangle, giving a typical triangle error e_typ = ||e|| / nt^(1/p) per request. Pass 2:
    // on each triangle, double s while some request has |e_T(s) - e_T(s/2)| > tol (e_T(s) + e_typ).
    const double tol = quadrature.adaptive_tolerance;
    std::vector<RefTables> levels;  // levels[k]: s = 2^k
    for (int s = 1; s <= quadrature.max_subdivisions; s *= 2) levels.push_back(make_tables({s, quadrature.degree}, false, max_degree));
    std::vector<double> coarse(nt * nr);
    evaluations = for_each_triangle(mesh, edges, requests, u, p, mode, [&](TriangleEvaluator& ev, std::size_t t) {
      ev.load(t);
      ev.evaluate(levels[0], ev.coarse.data());
      std::copy(ev.coarse.begin(), ev.coarse.end(), coarse.begin() + t * nr);
      if (levels.size() > 1) ev.evaluate(levels[1], ev.current.data());
      store(t, levels.size() > 1 ? ev.current : ev.coarse);
    });
    std::vector<double> typical(nr);
    for (std::size_t r = 0; r < nr; ++r)
      typical[r] = combine(out[r].per_triangle, mode, p) / std::pow(static_cast<double>(nt), 1 / p);
    evaluations += for_each_triangle(mesh, edges, requests, u, p, mode, [&](TriangleEvaluator& ev, std::size_t t) {
      std::vector<double>&e = ev.current, &e1 = ev.coarse;
      for (std::size_t r = 0; r < nr; ++r) e[r] = out[r].per_triangle[t];
      std::copy_n(coarse.begin() + t * nr, nr, e1.begin());
      bool loaded = false;
      for (std::size_t k = 2; k < levels.size(); ++k) {
        bool converged = true;
        for (std::size_t r = 0; r < nr && converged; ++r)
          converged = std::fabs(e[r] - e1[r]) <= tol * (e[r] + typical[r]);
        if (converged) break;
        if (!loaded) ev.load(t);
        loaded = true;
        e1 = e;
        ev.evaluate(levels[k], e.data());
      }
      store(t, e);
    });
  }
  last_evaluation_count_ = evaluations;
  for (std::size_t r = 0; r < nr; ++r) {
    out[r].total = combine(out[r].per_triangle, mode, p);
    if (!std::isfinite(out[r].total))
      throw std::overflow_error("fe_error: the error norm overflows the double range");
  }
  return out;
}

std::size_t last_error_evaluation_count() { return last_evaluation_count_; }

ErrorResult fe_error(const TriangleMesh& mesh, const EdgeTable& edges, const FeFunction& uh, const SmoothFunction& u,
                     Norm norm, double p, const QuadratureOptions& quadrature) {
  const ErrorRequest r{&uh, norm};
  return std::move(fe_errors(mesh, edges, std::span<const ErrorRequest>(&r, 1), u, p, quadrature)[0]);
}

ErrorResult interpolation_error(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f, int degree,
                                Norm norm, double p, const QuadratureOptions& quadrature) {
  check_p(p);
  return fe_error(mesh, edges, interpolate(mesh, edges, f, degree), f, norm, p, quadrature);
}

InterpolationErrors interpolation_errors(const TriangleMesh& mesh, const SmoothFunction& f,
                                         const QuadratureOptions& quadrature) {
  const EdgeTable edges = build_edges(mesh);
  FeFunction p2 = interpolate(mesh, edges, f, 2);
  FeFunction p1{1, p2.vertex_values, {}, {}};
  const ErrorRequest req[4] = {{&p1, Norm::Lp}, {&p1, Norm::W1p}, {&p2, Norm::Lp}, {&p2, Norm::W1p}};
  const auto e = fe_errors(mesh, edges, req, f, 2.0, quadrature);
  InterpolationErrors out;
  out.L2_P1 = e[0].total, out.H1_P1 = e[1].total, out.L2_P2 = e[2].total, out.H1_P2 = e[3].total;
  return out;
}

}  // namespace anisometric
