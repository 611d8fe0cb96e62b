// The error-driven mesh optimiser; see edge_optimizer.hpp.
#include "anisometric/adapt/loop/edge_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "anisometric/lagrange_basis.hpp"
#include "anisometric/quadrature.hpp"
#include "anisometric/quality.hpp"

namespace anisometric {

namespace {

struct LocalRule {
  std::vector<QuadraturePoint> pts;
  // per point: P2 basis (vertex k, then the edge opposite vertex k) and reference gradients
  std::vector<std::array<double, 6>> phi, dxi, deta;
};

// The P2 basis of lagrange_basis.hpp at each point, with d/dxi = d/dl1 - d/dl0 and
// d/deta = d/dl2 - d/dl0 (l = (1 - xi - eta, xi, eta)).
LocalRule make_rule(int subdivisions) {
  LocalRule r;
  r.pts = composite_rule(subdivisions, 5);
  for (const QuadraturePoint& q : r.pts) {
    const LagrangeBasisValues b = lagrange_basis(2, {1 - q.xi - q.eta, q.xi, q.eta});
    std::array<double, 6> p{}, dx{}, de{};
    for (std::size_t n = 0; n < 6; ++n) {
      p[n] = b.value[n];
      dx[n] = b.d1[n][1] - b.d1[n][0];
      de[n] = b.d1[n][2] - b.d1[n][0];
    }
    r.phi.push_back(p), r.dxi.push_back(dx), r.deta.push_back(de);
  }
  return r;
}

class LocalError {
 public:
  explicit LocalError(const EdgeSwapOptions& o) : o_(o), rule_(make_rule(o.subdivisions)) {}

  // sum over the triangle of |e|^p (or |grad e|^p) for the interpolant of degree k of f
  double operator()(const SmoothFunction& f_, Vec2 a, Vec2 b, Vec2 c) const {
    const double j00 = b.x - a.x, j01 = c.x - a.x, j10 = b.y - a.y, j11 = c.y - a.y;
    const double det = j00 * j11 - j01 * j10;
    const double area = 0.5 * std::fabs(det);
    const Vec2 v[3] = {a, b, c};
    double nodal[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 3; ++k) nodal[k] = f_.value(v[k].x, v[k].y);
    if (o_.degree == 2)
      for (int k = 0; k < 3; ++k) {
        const Vec2 p = v[(k + 1) % 3], q = v[(k + 2) % 3];
        nodal[3 + k] = f_.value(0.5 * (p.x + q.x), 0.5 * (p.y + q.y));
      }
    // P1 gradient is constant
    const double g1xi = nodal[1] - nodal[0], g1eta = nodal[2] - nodal[0];
    double sum = 0;
    for (std::size_t q = 0; q < rule_.pts.size(); ++q) {
      const QuadraturePoint& qp = rule_.pts[q];
      const double x = a.x + j00 * qp.xi + j01 * qp.eta, y = a.y + j10 * qp.xi + j11 * qp.eta;
      double e;
      if (o_.norm == Norm::Lp) {
        double ih;
        if (o_.degree == 1) ih = nodal[0] * (1 - qp.xi - qp.eta) + nodal[1] * qp.xi + nodal[2] * qp.eta;
        else {
          ih = 0;
          for (int k = 0; k < 6; ++k) ih += nodal[k] * rule_.phi[q][static_cast<std::size_t>(k)];
        }
        e = std::fabs(f_.value(x, y) - ih);
      } else {
        double gxi = g1xi, geta = g1eta;
        if (o_.degree == 2) {
          gxi = geta = 0;
          for (int k = 0; k < 6; ++k)
            gxi += nodal[k] * rule_.dxi[q][static_cast<std::size_t>(k)], geta += nodal[k] * rule_.deta[q][static_cast<std::size_t>(k)];
        }
        // physical gradient: J^-T (gxi, geta)
        const double gx = (j11 * gxi - j10 * geta) / det, gy = (-j01 * gxi + j00 * geta) / det;
        const Taylor3 t = f_.taylor(x, y, 1);
        e = std::hypot(t.d1[0] - gx, t.d1[1] - gy);
      }
      sum += qp.w * (o_.p == 2 ? e * e : std::pow(e, o_.p));
    }
    return area * sum;
  }

 private:
  EdgeSwapOptions o_;
  LocalRule rule_;
};

double orient2d(Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// The homogeneous polynomial pi(z - c) = sum_i C(m,i) d_i (x-cx)^(m-i) (y-cy)^i / m! of the
// m-th derivatives d (thesis: pi_z = d^m f(z) / m!): the part of the local Taylor model that
// the degree m-1 interpolant does not reproduce, hence the whole local interpolation error.
class HomogeneousModel final : public SmoothFunction {
 public:
  HomogeneousModel(int m, const double* d, Vec2 c) : m_(m), c_(c) {
    static constexpr double binom_over_fact[2][4] = {{0.5, 1.0, 0.5, 0}, {1.0 / 6, 0.5, 0.5, 1.0 / 6}};
    for (int i = 0; i <= m; ++i) coef_[i] = binom_over_fact[m - 2][i] * d[i];
  }
  Taylor3 taylor(double x, double y, int order) const override {
    const double dx = x - c_.x, dy = y - c_.y;
    Taylor3 t;
    if (m_ == 2) {
      t.f = coef_[0] * dx * dx + coef_[1] * dx * dy + coef_[2] * dy * dy;
      if (order >= 1) t.d1 = {2 * coef_[0] * dx + coef_[1] * dy, coef_[1] * dx + 2 * coef_[2] * dy};
    } else {
      t.f = ((coef_[0] * dx + coef_[1] * dy) * dx + coef_[2] * dy * dy) * dx + coef_[3] * dy * dy * dy;
      if (order >= 1)
        t.d1 = {3 * coef_[0] * dx * dx + 2 * coef_[1] * dx * dy + coef_[2] * dy * dy,
                coef_[1] * dx * dx + 2 * coef_[2] * dx * dy + 3 * coef_[3] * dy * dy};
    }
    return t;
  }

 private:
  int m_;
  Vec2 c_;
  double coef_[4] = {0, 0, 0, 0};
};

// The objective of one triangle: its local error plus w S(T)^2 (w = 0: the error alone). The
// error is that of the exact function, or, when only derivatives are known, of the
// triangle's own model: the homogeneous polynomial of the mean of its vertices' m-th
// derivatives (so each triangle's cost depends on the triangle alone, as swaps require).
class TriangleCost {
 public:
  TriangleCost(const TriangleMesh& mesh, const SmoothFunction* exact, const DerivativeField* model, const EdgeSwapOptions& o)
      : mesh_(mesh), exact_(exact), model_(model), error_(o), weight_(o.sliverness_penalty) {}
  double error(const std::array<int, 3>& t) const {
    const Vec2 a = mesh_.vertices[static_cast<std::size_t>(t[0])], b = mesh_.vertices[static_cast<std::size_t>(t[1])],
               c = mesh_.vertices[static_cast<std::size_t>(t[2])];
    if (exact_) return error_(*exact_, a, b, c);
    const int m = model_->order;
    double d[4] = {0, 0, 0, 0};
    for (int v : t) {
      const auto dv = model_->at(static_cast<std::size_t>(v));
      for (int i = 0; i <= m; ++i) d[i] += dv[static_cast<std::size_t>(i)] / 3;
    }
    const HomogeneousModel q(m, d, {(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3});
    return error_(q, a, b, c);
  }
  double operator()(const std::array<int, 3>& t) const {
    const double e = error(t);
    if (weight_ <= 0) return e;
    const double s = sliverness(mesh_.vertices[static_cast<std::size_t>(t[0])], mesh_.vertices[static_cast<std::size_t>(t[1])],
                                mesh_.vertices[static_cast<std::size_t>(t[2])]);
    return e + weight_ * s * s;
  }

 private:
  const TriangleMesh& mesh_;
  const SmoothFunction* exact_;
  const DerivativeField* model_;
  LocalError error_;
  double weight_;
};

EdgeSwapOptions finite_p(const EdgeSwapOptions& options) {
  EdgeSwapOptions o = options;
  if (!std::isfinite(o.p)) o.p = 8;  // a large finite p stands in for the max
  return o;
}

EdgeSwapReport swap_edges(TriangleMesh& mesh, const TriangleCost& tri_err, const EdgeSwapOptions& o) {
  EdgeSwapReport rep;
  std::vector<double> err(mesh.num_triangles());
  for (std::size_t t = 0; t < err.size(); ++t) err[t] = tri_err(mesh.triangles[t]), rep.before += err[t];
  rep.after = rep.before;
  std::vector<int> stamp(mesh.num_triangles(), -1);
  for (int sweep = 0; sweep < o.max_sweeps; ++sweep) {
    const EdgeTable edges = build_edges(mesh);
    // the two triangles of every edge
    std::vector<std::array<int, 2>> owner(edges.edges.size(), {-1, -1});
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
      for (int k = 0; k < 3; ++k) {
        auto& ow = owner[static_cast<std::size_t>(edges.triangle_edges[t][static_cast<std::size_t>(k)])];
        (ow[0] < 0 ? ow[0] : ow[1]) = static_cast<int>(t);
      }
    std::size_t swaps = 0;
    for (std::size_t e = 0; e < edges.edges.size(); ++e) {
      const int t1 = owner[e][0], t2 = owner[e][1];
      if (t1 < 0 || t2 < 0 || stamp[static_cast<std::size_t>(t1)] == sweep || stamp[static_cast<std::size_t>(t2)] == sweep) continue;
      const int a = edges.edges[e][0], b = edges.edges[e][1];
      auto opposite = [&](int t) {
        for (int v : mesh.triangles[static_cast<std::size_t>(t)])
          if (v != a && v != b) return v;
        return -1;
      };
      const int c = opposite(t1), d = opposite(t2);
      if (c < 0 || d < 0 || c == d) continue;
      const Vec2 pa = mesh.vertices[static_cast<std::size_t>(a)], pb = mesh.vertices[static_cast<std::size_t>(b)],
                 pc = mesh.vertices[static_cast<std::size_t>(c)], pd = mesh.vertices[static_cast<std::size_t>(d)];
      // the quadrilateral a-c-b-d must be strictly convex: a, b on opposite sides of cd
      const double oa = orient2d(pc, pd, pa), ob = orient2d(pc, pd, pb);
      const double ref = std::fabs(oa) + std::fabs(ob);
      if (!(oa * ob < 0) || std::fabs(oa) < 1e-10 * ref || std::fabs(ob) < 1e-10 * ref) continue;
      if (!(orient2d(pa, pb, pc) * orient2d(pa, pb, pd) < 0)) continue;
      std::array<int, 3> n1{c, d, a}, n2{c, d, b};
      if (oa < 0) std::swap(n1[0], n1[1]);
      if (ob < 0) std::swap(n2[0], n2[1]);
      const double old_sum = err[static_cast<std::size_t>(t1)] + err[static_cast<std::size_t>(t2)];
      const double e1 = tri_err(n1), e2 = tri_err(n2);
      if (!(e1 + e2 < (1 - o.min_gain) * old_sum)) continue;
      mesh.triangles[static_cast<std::size_t>(t1)] = n1;
      mesh.triangles[static_cast<std::size_t>(t2)] = n2;
      err[static_cast<std::size_t>(t1)] = e1, err[static_cast<std::size_t>(t2)] = e2;
      stamp[static_cast<std::size_t>(t1)] = stamp[static_cast<std::size_t>(t2)] = sweep;
      rep.after += e1 + e2 - old_sum;
      ++swaps;
    }
    rep.swaps += swaps;
    rep.sweeps = sweep + 1;
    if (swaps == 0) break;
  }
  mesh.orient();
  return rep;
}

std::size_t move_vertices(TriangleMesh& mesh, const TriangleCost& tri_err, const EdgeSwapOptions& o, int rounds, double step) {
  const EdgeTable edges = build_edges(mesh);
  const std::size_t nv = mesh.num_vertices();
  std::vector<std::vector<int>> star(nv), nbr(nv);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    for (int v : mesh.triangles[t]) star[static_cast<std::size_t>(v)].push_back(static_cast<int>(t));
  for (const auto& e : edges.edges) {
    nbr[static_cast<std::size_t>(e[0])].push_back(e[1]);
    nbr[static_cast<std::size_t>(e[1])].push_back(e[0]);
  }
  std::vector<double> err(mesh.num_triangles());
  for (std::size_t t = 0; t < err.size(); ++t) err[t] = tri_err(mesh.triangles[t]);
  std::size_t moves = 0;
  std::vector<double> trial;
  for (int round = 0; round < rounds; ++round) {
    const double s = step / (1 << round);
    for (std::size_t v = 0; v < nv; ++v) {
      if (edges.vertex_on_boundary[v] || star[v].empty()) continue;
      double base = 0;
      for (int t : star[v]) base += err[static_cast<std::size_t>(t)];
      const Vec2 home = mesh.vertices[v];
      Vec2 best_pos = home;
      double best = base * (1 - o.min_gain);
      std::vector<double> best_err;
      for (int n : nbr[v])
        for (double sign : {1.0, -1.0}) {
          const Vec2 q = mesh.vertices[static_cast<std::size_t>(n)];
          mesh.vertices[v] = {home.x + sign * s * (q.x - home.x), home.y + sign * s * (q.y - home.y)};
          bool ok = true;
          double sum = 0;
          trial.clear();
          for (int t : star[v]) {
            const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
            const Vec2 a = mesh.vertices[static_cast<std::size_t>(tri[0])], b = mesh.vertices[static_cast<std::size_t>(tri[1])],
                       c = mesh.vertices[static_cast<std::size_t>(tri[2])];
            const double before = std::fabs(orient2d(a, b, c));
            if (!(orient2d(a, b, c) > 1e-12 * before + 0.0) || orient2d(a, b, c) <= 0) {
              ok = false;
              break;
            }
            const double e = tri_err(tri);
            trial.push_back(e);
            sum += e;
            if (sum >= best) {
              ok = false;
              break;
            }
          }
          if (ok && sum < best) best = sum, best_pos = mesh.vertices[v], best_err = trial;
        }
      mesh.vertices[v] = best_pos;
      if (!best_err.empty()) {
        for (std::size_t i = 0; i < star[v].size(); ++i) err[static_cast<std::size_t>(star[v][i])] = best_err[i];
        ++moves;
      }
    }
  }
  return moves;
}

void check_degree(const EdgeSwapOptions& o) {
  if (o.degree != 1 && o.degree != 2) throw std::invalid_argument("mesh optimiser: degree 1 or 2");
}

void check_model(const TriangleMesh& mesh, const DerivativeField& d, const EdgeSwapOptions& o) {
  check_degree(o);
  if (d.order != o.degree + 1)
    throw std::invalid_argument(fmt::format("mesh optimiser: P{} needs derivatives of order {}, got {}", o.degree, o.degree + 1, d.order));
  if (d.size() != mesh.num_vertices() || d.values.size() != d.size() * static_cast<std::size_t>(d.order + 1))
    throw std::invalid_argument(fmt::format("mesh optimiser: {} derivative values for {} vertices", d.values.size(), mesh.num_vertices()));
  for (double x : d.values)
    if (!std::isfinite(x)) throw std::invalid_argument("mesh optimiser: non-finite derivatives");
}

MeshOptimizationReport optimize(TriangleMesh& mesh, const SmoothFunction* exact, const DerivativeField* model,
                                const EdgeSwapOptions& local, const MeshOptimizationOptions& options) {
  const double weight = options.sliverness_weight;
  if (!(weight >= 0) || !std::isfinite(weight))
    throw std::invalid_argument(fmt::format("mesh optimiser: sliverness weight must be >= 0, got {}", weight));
  MeshOptimizationReport r;
  mesh.orient();
  EdgeSwapOptions o = finite_p(local);
  if (!options.swap_edges) o.max_sweeps = 0;
  if (weight > 0) {
    // w = weight * (mean local error per triangle): the penalty in the error's own units
    o.sliverness_penalty = 0;
    const TriangleCost error_only(mesh, exact, model, o);
    double sum = 0;
    for (const auto& t : mesh.triangles) sum += error_only(t);
    o.sliverness_penalty = weight * sum / static_cast<double>(std::max<std::size_t>(1, mesh.num_triangles()));
  }
  const TriangleCost cost(mesh, exact, model, o);
  r.swaps += swap_edges(mesh, cost, o).swaps;
  if (options.relocate_vertices) {
    r.moves += move_vertices(mesh, cost, o, 3, 0.2);
    r.swaps += swap_edges(mesh, cost, o).swaps;
  }
  return r;
}

}  // namespace

EdgeSwapReport optimize_edges(TriangleMesh& mesh, const SmoothFunction& f, const EdgeSwapOptions& options) {
  check_degree(options);
  const EdgeSwapOptions o = finite_p(options);
  return swap_edges(mesh, TriangleCost(mesh, &f, nullptr, o), o);
}

std::size_t relocate_vertices(TriangleMesh& mesh, const SmoothFunction& f, const EdgeSwapOptions& options, int rounds,
                              double step) {
  check_degree(options);
  const EdgeSwapOptions o = finite_p(options);
  return move_vertices(mesh, TriangleCost(mesh, &f, nullptr, o), o, rounds, step);
}

MeshOptimizationReport optimize_mesh(TriangleMesh& mesh, const SmoothFunction& f, const EdgeSwapOptions& local,
                                     const MeshOptimizationOptions& options) {
  check_degree(local);
  return optimize(mesh, &f, nullptr, local, options);
}

MeshOptimizationReport optimize_mesh(TriangleMesh& mesh, const DerivativeField& derivatives, const EdgeSwapOptions& local,
                                     const MeshOptimizationOptions& options) {
  check_model(mesh, derivatives, local);
  return optimize(mesh, nullptr, &derivatives, local, options);
}

}  // namespace anisometric
