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
// layer is resolved. (An adaptive rule, refining only the triangles whose two-level
// estimates disagree, would cut the cost where f is smooth; not needed so far.)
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
#include "anisometric/interpolation_error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anisometric/quadrature.hpp"

namespace anisometric {
namespace {

// Reference-element tables at the composite points: P2 basis (vertex k, then the edge
// opposite vertex k) and its reference gradients; P1 is (l0, l1, l2) = (1 - xi - eta, xi, eta).
struct RefTables {
  std::vector<QuadraturePoint> pts;
  std::vector<std::array<double, 6>> phi, dxi, deta;
};

RefTables make_tables(const QuadratureOptions& q, bool with_nodes) {
  RefTables r;
  r.pts = composite_rule(q.subdivisions, q.degree);
  if (with_nodes) {
    const auto nodes = composite_nodes(q.subdivisions);
    r.pts.insert(r.pts.end(), nodes.begin(), nodes.end());
  }
  const std::size_t n = r.pts.size();
  r.phi.resize(n);
  r.dxi.resize(n);
  r.deta.resize(n);
  static constexpr double gl[3][2] = {{-1, -1}, {1, 0}, {0, 1}};  // grad of l_k in (xi, eta)
  for (std::size_t i = 0; i < n; ++i) {
    const double l[3] = {1 - r.pts[i].xi - r.pts[i].eta, r.pts[i].xi, r.pts[i].eta};
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      r.phi[i][k] = l[k] * (2 * l[k] - 1);
      r.dxi[i][k] = (4 * l[k] - 1) * gl[k][0];
      r.deta[i][k] = (4 * l[k] - 1) * gl[k][1];
      r.phi[i][3 + k] = 4 * l[a] * l[b];
      r.dxi[i][3 + k] = 4 * (l[b] * gl[a][0] + l[a] * gl[b][0]);
      r.deta[i][3 + k] = 4 * (l[b] * gl[a][1] + l[a] * gl[b][1]);
    }
  }
  return r;
}

void check_p(double p) {
  if (!(p >= 1)) throw std::invalid_argument("fe_error: exponent p must be >= 1 (or infinity), got " + std::to_string(p));
}

void check_fe(const TriangleMesh& mesh, const EdgeTable& edges, const FeFunction& uh) {
  if (uh.degree != 1 && uh.degree != 2)
    throw std::invalid_argument("fe_error: FE degree must be 1 or 2, got " + std::to_string(uh.degree));
  if (uh.vertex_values.size() != mesh.num_vertices())
    throw std::invalid_argument("fe_error: " + std::to_string(uh.vertex_values.size()) + " vertex values for " +
                                std::to_string(mesh.num_vertices()) + " vertices");
  for (double v : uh.vertex_values)
    if (!std::isfinite(v)) throw std::invalid_argument("fe_error: non-finite vertex value");
  if (uh.degree == 2) {
    if (uh.edge_values.size() != edges.edges.size())
      throw std::invalid_argument("fe_error: " + std::to_string(uh.edge_values.size()) + " edge values for " +
                                  std::to_string(edges.edges.size()) + " edges");
    for (double v : uh.edge_values)
      if (!std::isfinite(v)) throw std::invalid_argument("fe_error: non-finite edge value");
  }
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
}

}  // namespace

FeFunction interpolate(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f, int degree) {
  if (degree != 1 && degree != 2)
    throw std::invalid_argument("interpolate: degree must be 1 or 2, got " + std::to_string(degree));
  mesh.validate();
  FeFunction uh;
  uh.degree = degree;
  uh.vertex_values.resize(mesh.num_vertices());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const double val = f.value(mesh.vertices[v].x, mesh.vertices[v].y);
    if (!std::isfinite(val)) throw std::invalid_argument("interpolate: f is not finite at vertex " + std::to_string(v));
    uh.vertex_values[v] = val;
  }
  if (degree == 2) {
    check_edges(mesh, edges);
    uh.edge_values.resize(edges.edges.size());
    const int nv = static_cast<int>(mesh.num_vertices());
    for (std::size_t e = 0; e < edges.edges.size(); ++e) {
      const auto [i, j] = edges.edges[e];
      if (i < 0 || j < 0 || i >= nv || j >= nv) throw std::invalid_argument("interpolate: edge refers to a missing vertex");
      const Vec2 a = mesh.vertices[i], b = mesh.vertices[j];
      const double val = f.value(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
      if (!std::isfinite(val)) throw std::invalid_argument("interpolate: f is not finite at the midpoint of edge " + std::to_string(e));
      uh.edge_values[e] = val;
    }
  }
  return uh;
}

std::vector<ErrorResult> fe_errors(const TriangleMesh& mesh, const EdgeTable& edges,
                                   std::span<const ErrorRequest> requests, const SmoothFunction& u, double p,
                                   const QuadratureOptions& quadrature) {
  check_p(p);
  check_quadrature(quadrature);
  mesh.validate();
  bool any_p2 = false, any_grad = false;
  for (const auto& r : requests) {
    if (r.uh == nullptr) throw std::invalid_argument("fe_errors: null FE function");
    check_fe(mesh, edges, *r.uh);
    any_p2 |= r.uh->degree == 2;
    any_grad |= r.norm == ErrorNorm::W1p;
  }
  if (any_p2) check_edges(mesh, edges);
  const std::size_t nr = requests.size(), nt = mesh.num_triangles();
  std::vector<ErrorResult> out(nr);
  for (auto& r : out) r.per_triangle.assign(nt, 0.0);
  if (nr == 0) return out;

  const bool inf = std::isinf(p);
  // |.|^p from the absolute value a (kind 0) or from the squared norm s (kind 1), without pow
  // in the common cases p = 1, 2.
  const int mode = inf ? 3 : p == 2 ? 2 : p == 1 ? 1 : 0;
  const auto pow_abs = [mode, p](double a) { return mode == 2 ? a * a : mode == 0 ? std::pow(a, p) : a; };
  const auto pow_sq = [mode, p](double s) {
    return mode == 2 ? s : mode == 0 ? std::pow(s, 0.5 * p) : std::sqrt(s);
  };

  const RefTables ref = make_tables(quadrature, inf);
  const std::size_t npts = ref.pts.size();
  const int order = any_grad ? 1 : 0;
  std::vector<double> sums(nr), totals(nr, 0.0);
  std::vector<std::array<double, 6>> coef(nr);

  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec2 p0 = mesh.vertices[tri[0]], p1 = mesh.vertices[tri[1]], p2 = mesh.vertices[tri[2]];
    // x = p0 + J (xi, eta); gradients: grad_x = J^{-T} grad_(xi,eta)
    const double j00 = p1.x - p0.x, j01 = p2.x - p0.x, j10 = p1.y - p0.y, j11 = p2.y - p0.y;
    const double det = j00 * j11 - j01 * j10, inv = 1 / det, area = 0.5 * std::fabs(det);
    for (std::size_t r = 0; r < nr; ++r) {
      const FeFunction& uh = *requests[r].uh;
      for (int k = 0; k < 3; ++k) coef[r][k] = uh.vertex_values[tri[k]];
      for (int k = 0; k < 3; ++k) coef[r][3 + k] = uh.degree == 2 ? uh.edge_values[edges.triangle_edges[t][k]] : 0.0;
      sums[r] = 0;
    }
    bool finite = true;
    for (std::size_t i = 0; i < npts; ++i) {
      const QuadraturePoint& q = ref.pts[i];
      const Taylor3 ft = u.taylor(p0.x + j00 * q.xi + j01 * q.eta, p0.y + j10 * q.xi + j11 * q.eta, order);
      finite = finite && std::isfinite(ft.f) && std::isfinite(ft.d1[0]) && std::isfinite(ft.d1[1]);
      const double l0 = 1 - q.xi - q.eta;
      for (std::size_t r = 0; r < nr; ++r) {
        const bool p2fe = requests[r].uh->degree == 2;
        const auto& c = coef[r];
        double g;
        if (requests[r].norm == ErrorNorm::Lp) {
          double v;
          if (p2fe) {
            const auto& ph = ref.phi[i];
            v = c[0] * ph[0] + c[1] * ph[1] + c[2] * ph[2] + c[3] * ph[3] + c[4] * ph[4] + c[5] * ph[5];
          } else {
            v = c[0] * l0 + c[1] * q.xi + c[2] * q.eta;
          }
          g = pow_abs(std::fabs(ft.f - v));
        } else {
          double gxi, geta;  // reference gradient of u_h
          if (p2fe) {
            const auto& dx = ref.dxi[i];
            const auto& dy = ref.deta[i];
            gxi = c[0] * dx[0] + c[1] * dx[1] + c[2] * dx[2] + c[3] * dx[3] + c[4] * dx[4] + c[5] * dx[5];
            geta = c[0] * dy[0] + c[1] * dy[1] + c[2] * dy[2] + c[3] * dy[3] + c[4] * dy[4] + c[5] * dy[5];
          } else {
            gxi = c[1] - c[0];
            geta = c[2] - c[0];
          }
          const double ex = ft.d1[0] - (j11 * gxi - j10 * geta) * inv;
          const double ey = ft.d1[1] - (j00 * geta - j01 * gxi) * inv;
          g = pow_sq(ex * ex + ey * ey);
        }
        if (inf)
          sums[r] = std::max(sums[r], g);
        else
          sums[r] += q.w * g;
      }
    }
    if (!finite)
      throw std::invalid_argument("fe_error: the exact function is not finite (value or gradient) in triangle " +
                                  std::to_string(t));
    for (std::size_t r = 0; r < nr; ++r) {
      if (inf) {
        out[r].per_triangle[t] = sums[r];
        totals[r] = std::max(totals[r], sums[r]);
      } else {
        const double integral = area * sums[r];
        out[r].per_triangle[t] = mode == 2 ? std::sqrt(integral) : mode == 1 ? integral : std::pow(integral, 1 / p);
        totals[r] += integral;
      }
    }
  }
  for (std::size_t r = 0; r < nr; ++r)
    out[r].total = inf ? totals[r] : mode == 2 ? std::sqrt(totals[r]) : mode == 1 ? totals[r] : std::pow(totals[r], 1 / p);
  return out;
}

ErrorResult fe_error(const TriangleMesh& mesh, const EdgeTable& edges, const FeFunction& uh, const SmoothFunction& u,
                     ErrorNorm norm, double p, const QuadratureOptions& quadrature) {
  const ErrorRequest r{&uh, norm};
  return std::move(fe_errors(mesh, edges, std::span<const ErrorRequest>(&r, 1), u, p, quadrature)[0]);
}

ErrorResult interpolation_error(const TriangleMesh& mesh, const EdgeTable& edges, const SmoothFunction& f, int degree,
                                ErrorNorm norm, double p, const QuadratureOptions& quadrature) {
  check_p(p);
  return fe_error(mesh, edges, interpolate(mesh, edges, f, degree), f, norm, p, quadrature);
}

InterpolationErrors interpolation_errors(const TriangleMesh& mesh, const SmoothFunction& f,
                                         const QuadratureOptions& quadrature) {
  const EdgeTable edges = build_edges(mesh);
  FeFunction p2 = interpolate(mesh, edges, f, 2);
  FeFunction p1{1, p2.vertex_values, {}};
  const ErrorRequest req[4] = {{&p1, ErrorNorm::Lp}, {&p1, ErrorNorm::W1p}, {&p2, ErrorNorm::Lp}, {&p2, ErrorNorm::W1p}};
  const auto e = fe_errors(mesh, edges, req, f, 2.0, quadrature);
  return {e[0].total, e[1].total, e[2].total, e[3].total};
}

}  // namespace anisometric
