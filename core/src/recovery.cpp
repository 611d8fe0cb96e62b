// Derivative recovery by whitened local least-squares fits on growing vertex patches.
// See recovery.hpp for the method.
#include "anisometric/recovery.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "anisometric/sym2.hpp"

namespace anisometric {

namespace {

void check_order(int order, const char* who) {
  if (order != 2 && order != 3)
    throw std::invalid_argument(std::string(who) + ": derivative order must be 2 or 3, got " + std::to_string(order));
}

DerivativeField make_field(std::size_t n, int order) {
  DerivativeField field;
  field.order = order;
  field.values.assign(n * static_cast<std::size_t>(order + 1), 0.0);
  return field;
}

// Compressed adjacency lists.
struct Csr {
  std::vector<int> start, items;
  std::span<const int> row(int v) const {
    return {items.data() + start[v], static_cast<std::size_t>(start[v + 1] - start[v])};
  }
};

Csr vertex_neighbours(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.num_vertices());
  Csr g;
  g.start.assign(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int k : t) g.start[k + 1] += 2;
  for (int v = 0; v < nv; ++v) g.start[v + 1] += g.start[v];
  g.items.resize(g.start[nv]);
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      g.items[fill[a]++] = t[(k + 1) % 3];
      g.items[fill[a]++] = t[(k + 2) % 3];
    }
  // sort + unique each row, compacting in place
  int out = 0;
  for (int v = 0; v < nv; ++v) {
    auto b = g.items.begin() + g.start[v], e = g.items.begin() + g.start[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    const int len = static_cast<int>(e - b);
    std::copy(b, e, g.items.begin() + out);
    g.start[v] = out;
    out += len;
  }
  g.start[nv] = out;
  g.items.resize(out);
  return g;
}

// A vertex of a manifold triangulation is interior iff it has as many neighbours as incident
// triangles (its link is a closed cycle).
std::vector<std::uint8_t> boundary_vertices(const TriangleMesh& mesh, const Csr& g) {
  std::vector<int> tri_count(mesh.num_vertices(), 0);
  for (const auto& t : mesh.triangles)
    for (int k : t) ++tri_count[k];
  std::vector<std::uint8_t> b(mesh.num_vertices());
  for (std::size_t v = 0; v < b.size(); ++v)
    b[v] = static_cast<int>(g.row(static_cast<int>(v)).size()) != tri_count[v];
  return b;
}


// ---- one local fit ------------------------------------------------------------------------
constexpr int kMaxRows = 256;
constexpr int kMaxCols = 15;  // dim P_4
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows, kMaxCols>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;
using Sol = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCols, 1>;

struct Node {
  double x, y, f;  // offset from the centre vertex, value minus the centre value
};

constexpr int dim_poly(int q) { return (q + 1) * (q + 2) / 2; }

class Fitter {
 public:
  // Fits a polynomial of degree q to the nodes and writes d^m f / dx^(m-i) dy^i (i = 0..m)
  // at the centre to out. Returns false when the rank test fails (out untouched), unless
  // `force`, in which case the basic least-squares solution is used.
  // value_scale: the largest |value| of the patch, for the rounding-noise floor.
  bool fit(const std::vector<Node>& nodes, double value_scale, int q, int m, const RecoveryOptions& opt, bool force,
           double* out) {
    const int n = std::min(static_cast<int>(nodes.size()), kMaxRows);
    const int p = dim_poly(q);
    if (n == 0) {
      if (!force) return false;
      std::fill(out, out + m + 1, 0.0);
      return true;
    }
    // whitening A = C^(-1/2), C the second moment of the offsets
    Sym2 c;
    for (int i = 0; i < n; ++i) {
      c.a += nodes[i].x * nodes[i].x;
      c.b += nodes[i].x * nodes[i].y;
      c.c += nodes[i].y * nodes[i].y;
    }
    c = (1.0 / n) * c;
    const Eigen2 e = eigen(c);
    if (!(e.l1 > 0) || !std::isfinite(e.l1)) {
      if (!force) return false;
      std::fill(out, out + m + 1, 0.0);
      return true;
    }
    // whitening stretches by at most 1e6 (patch aspect ratio): flatter patches are treated
    // as the collinear configurations they numerically are (the rank test then fails)
    const double l2 = std::max(e.l2, 1e-12 * e.l1);
    const Sym2 a = from_eigen(1 / std::sqrt(e.l1), 1 / std::sqrt(l2), e.cs, e.sn);

    mat_.resize(n, p);
    rhs_.resize(n);
    double pw[2][5];
    for (int i = 0; i < n; ++i) {
      const double zx = a.a * nodes[i].x + a.b * nodes[i].y, zy = a.b * nodes[i].x + a.c * nodes[i].y;
      const double w = opt.weighted ? 1.0 / (1.0 + 0.5 * (zx * zx + zy * zy)) : 1.0;
      pw[0][0] = w;
      pw[1][0] = 1.0;
      for (int d = 1; d <= q; ++d) {
        pw[0][d] = pw[0][d - 1] * zx;
        pw[1][d] = pw[1][d - 1] * zy;
      }
      int col = 0;
      for (int d = 0; d <= q; ++d)
        for (int j = 0; j <= d; ++j) mat_(i, col++) = pw[0][d - j] * pw[1][j];
      rhs_(i) = w * nodes[i].f;
    }
    qr_.setThreshold(opt.rank_tolerance);
    qr_.compute(mat_);
    const bool full_rank = qr_.rank() == p;
    if (!full_rank && !force) return false;
    sol_ = qr_.solve(rhs_);
    // m-th derivatives of g (g(zeta) = sum g_ij zx^i zy^j): D_j = (m-j)! j! g_{m-j, j}
    constexpr double fact[5] = {1, 1, 2, 6, 24};
    double dg[4] = {0, 0, 0, 0};
    if (m <= q)
      for (int j = 0; j <= m; ++j) dg[j] = fact[m - j] * fact[j] * sol_(dim_poly(m - 1) + j);
    // Rounding-noise floor: in whitened coordinates the patch has unit size, so dg is the
    // m-th variation of the data across the patch; below noise_floor * max|value| it is the
    // rounding of the nodal values (e.g. the third derivatives of a quadratic), not a signal
    // that a metric should be scaled from.
    double dg_max = 0;
    for (int j = 0; j <= m; ++j) dg_max = std::max(dg_max, std::fabs(dg[j]));
    if (dg_max <= opt.noise_floor * value_scale) std::fill(dg, dg + 4, 0.0);
    // pull back by A: d^m f(d)[u..] = d^m g(A d)[A u, ..]
    if (m == 2) {
      const Sym2 h = congruence(Sym2{dg[0], dg[1], dg[2]}, Mat2{a.a, a.b, a.b, a.c});
      out[0] = h.a;
      out[1] = h.b;
      out[2] = h.c;
    } else {
      const double am[2][2] = {{a.a, a.b}, {a.b, a.c}};
      for (int j = 0; j <= 3; ++j) {  // output index (a0,a1,a2) = (0..0, 1..1) with j ones
        const int idx[3] = {j >= 3 ? 1 : 0, j >= 2 ? 1 : 0, j >= 1 ? 1 : 0};
        double s = 0;
        for (int p0 = 0; p0 < 2; ++p0)
          for (int p1 = 0; p1 < 2; ++p1)
            for (int p2 = 0; p2 < 2; ++p2)
              s += am[p0][idx[0]] * am[p1][idx[1]] * am[p2][idx[2]] * dg[p0 + p1 + p2];
        out[j] = s;
      }
    }
    for (int j = 0; j <= m; ++j)
      if (!std::isfinite(out[j])) out[j] = 0.0;
    return full_rank;
  }

 private:
  Mat mat_;
  Vec rhs_;
  Sol sol_;
  Eigen::ColPivHouseholderQR<Mat> qr_;
};

// ---- patches --------------------------------------------------------------------------------
struct Data {
  const TriangleMesh& mesh;
  std::span<const double> vertex_values;
  const EdgeTable* edges = nullptr;  // P2 only
  const VertexEdges* vedges = nullptr;  // vertex -> edges (P2 only)
  std::span<const double> edge_values;
};

class PatchBuilder {
 public:
  PatchBuilder(const Data& data, const Csr& nbr) : data_(data), nbr_(nbr), mark_(data.mesh.num_vertices(), -1),
                                                   depth_(data.mesh.num_vertices(), 0) {}

  void start(int v) {
    centre_ = v;
    verts_.clear();
    ring_end_.clear();
    verts_.push_back(v);
    mark_[v] = v;
    depth_[v] = 0;
    ring_end_.push_back(1);
  }
  // Ensures rings up to k exist; returns false if ring k is empty (the patch cannot grow).
  bool grow_to(int k) {
    while (static_cast<int>(ring_end_.size()) <= k) {
      const int level = static_cast<int>(ring_end_.size());
      const int b = level >= 2 ? ring_end_[level - 2] : 0, e = ring_end_[level - 1];
      for (int i = b; i < e; ++i)
        for (int w : nbr_.row(verts_[i]))
          if (mark_[w] != centre_) {
            mark_[w] = centre_;
            depth_[w] = level;
            verts_.push_back(w);
          }
      ring_end_.push_back(static_cast<int>(verts_.size()));
      if (ring_end_[level] == ring_end_[level - 1]) return false;
    }
    return ring_end_[k] > ring_end_[k - 1];
  }
  // Nodes of the k-ring patch (vertices, and for P2 the midpoints of the edges inside).
  const std::vector<Node>& gather(int k) {
    nodes_.clear();
    const Vec2 c = data_.mesh.vertices[centre_];
    const double fc = data_.vertex_values[centre_];
    scale_ = std::fabs(fc);
    const int end = ring_end_[std::min<std::size_t>(k, ring_end_.size() - 1)];
    for (int i = 0; i < end; ++i) {
      const int u = verts_[i];
      const Vec2 p = data_.mesh.vertices[u];
      nodes_.push_back({p.x - c.x, p.y - c.y, data_.vertex_values[u] - fc});
      scale_ = std::max(scale_, std::fabs(data_.vertex_values[u]));
    }
    if (data_.edges)
      for (int i = 0; i < end; ++i) {
        const int u = verts_[i];
        for (int e : data_.vedges->row(u)) {
          const auto& ed = data_.edges->edges[e];
          const int w = ed[0] == u ? ed[1] : ed[0];
          if (w < u || mark_[w] != centre_ || depth_[w] > k) continue;  // each inside edge once
          const Vec2 p = data_.mesh.vertices[u], r = data_.mesh.vertices[w];
          nodes_.push_back({0.5 * (p.x + r.x) - c.x, 0.5 * (p.y + r.y) - c.y, data_.edge_values[e] - fc});
          scale_ = std::max(scale_, std::fabs(data_.edge_values[e]));
        }
      }
    return nodes_;
  }
  // Largest |value| among the nodes of the last gather().
  double value_scale() const { return scale_; }

 private:
  const Data& data_;
  const Csr& nbr_;
  std::vector<int> mark_, depth_;
  std::vector<int> verts_, ring_end_;
  std::vector<Node> nodes_;
  int centre_ = -1;
  double scale_ = 0;
};

DerivativeField recover(const Data& data, int order, const RecoveryOptions& opt, RecoveryReport* report) {
  if (opt.extra_degree < 0 || opt.extra_degree > 1)
    throw std::invalid_argument("recovery: extra_degree must be 0 or 1");
  if (opt.smoothing_sweeps < 0 || opt.smoothing_sweeps > 100)
    throw std::invalid_argument("recovery: smoothing_sweeps must be in 0..100");
  if (opt.max_rings < 1 || opt.max_rings > 8) throw std::invalid_argument("recovery: max_rings must be in 1..8");
  if (!(opt.points_ratio >= 1) || !(opt.boundary_points_ratio >= 1))
    throw std::invalid_argument("recovery: points ratios must be >= 1");
  const TriangleMesh& mesh = data.mesh;
  mesh.validate();
  const std::size_t nv = mesh.num_vertices();
  const Csr nbr = vertex_neighbours(mesh);
  const std::vector<std::uint8_t> on_boundary =
      data.edges && data.edges->vertex_on_boundary.size() == nv ? data.edges->vertex_on_boundary
                                                               : boundary_vertices(mesh, nbr);
  DerivativeField field = make_field(nv, order);
  RecoveryReport rep;
  rep.vertices = nv;
  PatchBuilder patch(data, nbr);
  Fitter fitter;
  for (std::size_t v = 0; v < nv; ++v) {
    const bool boundary = on_boundary[v] != 0;
    rep.boundary_vertices += boundary;
    const double ratio = boundary ? opt.boundary_points_ratio : opt.points_ratio;
    double* out = field.values.data() + v * static_cast<std::size_t>(order + 1);
    patch.start(static_cast<int>(v));
    bool done = false;
    int last_ring = 1;
    for (int q = order + opt.extra_degree; q >= order && !done; --q) {
      const int p = dim_poly(q);
      const auto need = static_cast<std::size_t>(std::ceil(ratio * p));
      for (int k = 1; k <= opt.max_rings && !done; ++k) {
        const bool grew = patch.grow_to(k);
        if (!grew && k > 1) break;  // the patch is the whole component
        last_ring = k;
        const std::vector<Node>& nodes = patch.gather(k);
        if (nodes.size() < need) {  // too few nodes: grow, unless this is the largest patch there is
          if (static_cast<int>(nodes.size()) < p) continue;
          if (k < opt.max_rings && patch.grow_to(k + 1)) continue;
        }
        if (fitter.fit(nodes, patch.value_scale(), q, order, opt, false, out)) {
          done = true;
          rep.rings[std::min<std::size_t>(k, rep.rings.size() - 1)]++;
          if (q < order + opt.extra_degree) rep.reduced_degree++;
        }
      }
    }
    if (!done) {  // rank-deficient even at the lowest degree: basic solution, finite
      const std::vector<Node>& nodes = patch.gather(last_ring);
      fitter.fit(nodes, patch.value_scale(), order, order, opt, true, out);
      rep.degenerate++;
      rep.rings[std::min<std::size_t>(last_ring, rep.rings.size() - 1)]++;
    }
  }
  // optional Jacobi smoothing over the vertex neighbourhoods
  if (opt.smoothing_sweeps > 0) {
    const int m1 = order + 1;
    std::vector<double> next(field.values.size());
    for (int sweep = 0; sweep < opt.smoothing_sweeps; ++sweep) {
      for (std::size_t v = 0; v < nv; ++v) {
        const auto row = nbr.row(static_cast<int>(v));
        for (int k = 0; k < m1; ++k) {
          double sum = field.values[v * m1 + k];
          for (int w : row) sum += field.values[static_cast<std::size_t>(w) * m1 + k];
          next[v * m1 + k] = sum / static_cast<double>(row.size() + 1);
        }
      }
      field.values.swap(next);
    }
  }
  if (report) *report = rep;
  return field;
}

void check_values(std::span<const double> values, std::size_t expected, const char* who, const char* what) {
  if (values.size() != expected)
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(values.size()) + " " + what + " values for " +
                                std::to_string(expected) + " nodes");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(std::string(who) + ": " + what + " value " + std::to_string(i) + " is not finite");
}

}  // namespace

DerivativeField sample_derivatives(const TriangleMesh& mesh, const SmoothFunction& f, int order) {
  check_order(order, "sample_derivatives");
  DerivativeField field = make_field(mesh.num_vertices(), order);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Vec2 z = mesh.vertices[v];
    const Taylor3 t = f.taylor(z.x, z.y, order);
    double* out = field.values.data() + v * static_cast<std::size_t>(order + 1);
    for (int i = 0; i <= order; ++i) {
      out[i] = order == 2 ? t.d2[i] : t.d3[i];
      if (!std::isfinite(out[i]))
        throw std::domain_error("sample_derivatives: derivative of order " + std::to_string(order) +
                                " is not finite at vertex " + std::to_string(v) + " (" + std::to_string(z.x) + ", " +
                                std::to_string(z.y) + ")");
    }
  }
  return field;
}

DerivativeField recover_derivatives_p1(const TriangleMesh& mesh, std::span<const double> vertex_values, int order,
                                       const RecoveryOptions& options, RecoveryReport* report) {
  check_order(order, "recover_derivatives_p1");
  check_values(vertex_values, mesh.num_vertices(), "recover_derivatives_p1", "vertex");
  const Data data{mesh, vertex_values, nullptr, nullptr, {}};
  return recover(data, order, options, report);
}

DerivativeField recover_derivatives_p2(const TriangleMesh& mesh, const EdgeTable& edges,
                                       std::span<const double> vertex_values, std::span<const double> edge_values,
                                       int order, const RecoveryOptions& options, RecoveryReport* report) {
  check_order(order, "recover_derivatives_p2");
  check_values(vertex_values, mesh.num_vertices(), "recover_derivatives_p2", "vertex");
  check_values(edge_values, edges.edges.size(), "recover_derivatives_p2", "edge");
  for (const auto& e : edges.edges)
    if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(e[0]) >= mesh.num_vertices() ||
        static_cast<std::size_t>(e[1]) >= mesh.num_vertices())
      throw std::invalid_argument("recover_derivatives_p2: the edge table does not belong to this mesh");
  const VertexEdges vedges = vertex_edges(edges, mesh.num_vertices());
  const Data data{mesh, vertex_values, &edges, &vedges, edge_values};
  return recover(data, order, options, report);
}

}  // namespace anisometric
