// Derivative recovery by whitened local least-squares fits on growing vertex patches.
// See recovery.hpp for the method; recovery_fit.hpp for one fit.
#include "anisometric/recovery.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "anisometric/parallel.hpp"
#include "recovery_fit.hpp"

namespace anisometric {

namespace {

using detail::dim_poly;
using detail::kMaxPatchNodes;

void check_order(int order, int max_order, const char* who) {
  if (order < 2 || order > max_order)
    throw std::invalid_argument(std::string(who) + ": derivative order must be 2.." + std::to_string(max_order) +
                                ", got " + std::to_string(order));
}

DerivativeField make_field(std::size_t n, int order) {
  DerivativeField field;
  field.order = order;
  field.values.assign(n * static_cast<std::size_t>(order + 1), 0.0);
  return field;
}

// Compressed rows: row v is items[start[v] .. start[v+1]).
struct Csr {
  std::vector<int> start, items;
  std::span<const int> row(int v) const {
    return {items.data() + start[v], static_cast<std::size_t>(start[v + 1] - start[v])};
  }
};

// Vertex -> neighbours (sorted) or, with `triangles`, vertex -> incident triangles.
Csr vertex_rows(const TriangleMesh& mesh, bool triangles) {
  const int nv = static_cast<int>(mesh.num_vertices());
  Csr g;
  g.start.assign(nv + 1, 0);
  const int per = triangles ? 1 : 2;
  for (const auto& t : mesh.triangles)
    for (int k : t) g.start[k + 1] += per;
  for (int v = 0; v < nv; ++v) g.start[v + 1] += g.start[v];
  g.items.resize(g.start[nv]);
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k];
      if (triangles) {
        g.items[fill[a]++] = static_cast<int>(t);
      } else {
        g.items[fill[a]++] = mesh.triangles[t][(k + 1) % 3];
        g.items[fill[a]++] = mesh.triangles[t][(k + 2) % 3];
      }
    }
  if (triangles) return g;
  int out = 0;  // sort + unique each row, compacting in place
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
std::vector<std::uint8_t> boundary_vertices(const Csr& nbr, const Csr& tris) {
  std::vector<std::uint8_t> b(nbr.start.size() - 1);
  for (std::size_t v = 0; v < b.size(); ++v)
    b[v] = nbr.row(static_cast<int>(v)).size() != tris.row(static_cast<int>(v)).size();
  return b;
}

// ---- the mesh and its node layout ---------------------------------------------------------
struct Layout {
  const TriangleMesh& mesh;
  const EdgeTable* edges;  // data_degree > 1
  int data_degree;
  Csr nbr, tris;   // vertex -> neighbours, vertex -> triangles
  VertexEdges vedges;  // vertex -> edges (data_degree > 1)
  std::vector<Vec2> points;  // the edge and triangle nodes (data_degree > 1), from index num_vertices()

  Vec2 node_point(std::size_t id) const {
    return id < mesh.num_vertices() ? mesh.vertices[id] : points[id - mesh.num_vertices()];
  }

  std::size_t edge_node(int e, int j) const {
    return mesh.num_vertices() + static_cast<std::size_t>(e) * (data_degree - 1) + j;
  }
  std::size_t triangle_node(int t) const {
    return mesh.num_vertices() + edges->edges.size() * 2 + static_cast<std::size_t>(t);
  }
  // j-th node of edge e = (a, b): the midpoint (P2) or (2a + b)/3, (a + 2b)/3 (P3)
  Vec2 edge_point(std::size_t e, int j) const {
    const Vec2 a = mesh.vertices[edges->edges[e][0]], b = mesh.vertices[edges->edges[e][1]];
    const double s = data_degree == 2 ? 0.5 : (j == 0 ? 1.0 / 3 : 2.0 / 3);
    return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)};
  }
};

// ---- patches --------------------------------------------------------------------------------
// The k-ring patch of one vertex: its nodes (indices into the layout) and their offsets.
class PatchBuilder {
 public:
  explicit PatchBuilder(const Layout& layout)
      : lay_(layout), mark_(layout.mesh.num_vertices(), -1), depth_(layout.mesh.num_vertices(), 0) {}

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
        for (int w : lay_.nbr.row(verts_[i]))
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
  // Nodes of the k-ring patch: its vertices, the nodes of the edges with both ends in it and
  // (P3) of the triangles with all vertices in it. Returns the node count (<= kMaxPatchNodes).
  int gather(int k) {
    n_ = 0;
    c_ = lay_.mesh.vertices[centre_];
    const int end = ring_end_[std::min<std::size_t>(k, ring_end_.size() - 1)];
    for (int i = 0; i < end; ++i) push(static_cast<std::size_t>(verts_[i]), lay_.mesh.vertices[verts_[i]]);
    if (lay_.data_degree > 1)
      for (int i = 0; i < end; ++i) gather_edges(verts_[i], k);
    if (lay_.data_degree == 3)
      for (int i = 0; i < end; ++i) gather_triangles(verts_[i], k);
    return n_;
  }
  const int* node_ids() const { return ids_; }
  detail::FitOffsets offsets() const { return {dx_, dy_, n_}; }
  int size() const { return n_; }

 private:
  bool inside(int w, int k) const { return mark_[w] == centre_ && depth_[w] <= k; }
  void push(std::size_t id, Vec2 p) {
    if (n_ >= kMaxPatchNodes) return;
    ids_[n_] = static_cast<int>(id);
    dx_[n_] = p.x - c_.x;
    dy_[n_] = p.y - c_.y;
    ++n_;
  }
  void gather_edges(int u, int k) {
    for (int e : lay_.vedges.row(u)) {
      const auto& ed = lay_.edges->edges[e];
      const int w = ed[0] == u ? ed[1] : ed[0];
      if (w < u || !inside(w, k)) continue;  // each inside edge once
      for (int j = 0; j < lay_.data_degree - 1; ++j) {
        const std::size_t id = lay_.edge_node(e, j);
        push(id, lay_.node_point(id));
      }
    }
  }
  void gather_triangles(int u, int k) {
    for (int t : lay_.tris.row(u)) {
      const auto& tri = lay_.mesh.triangles[t];
      if (u != std::min({tri[0], tri[1], tri[2]})) continue;  // each inside triangle once
      if (!inside(tri[0], k) || !inside(tri[1], k) || !inside(tri[2], k)) continue;
      push(lay_.triangle_node(t), lay_.node_point(lay_.triangle_node(t)));
    }
  }

  const Layout& lay_;
  std::vector<int> mark_, depth_;
  std::vector<int> verts_, ring_end_;
  int ids_[kMaxPatchNodes];
  double dx_[kMaxPatchNodes], dy_[kMaxPatchNodes];
  int n_ = 0;
  int centre_ = -1;
  Vec2 c_;
};

// ---- one vertex -----------------------------------------------------------------------------
detail::FitResult fit_of_degree(int q, const detail::FitOffsets& d, const double* f, int m, const RecoveryOptions& o,
                                bool force, double* rows, double* b, double* dg, double* op) {
  switch (q) {
    case 2: return detail::fit<2>(d, f, m, o.weighted, o.rank_tolerance, force, rows, b, dg, op);
    case 3: return detail::fit<3>(d, f, m, o.weighted, o.rank_tolerance, force, rows, b, dg, op);
    case 4: return detail::fit<4>(d, f, m, o.weighted, o.rank_tolerance, force, rows, b, dg, op);
    default: return detail::fit<5>(d, f, m, o.weighted, o.rank_tolerance, force, rows, b, dg, op);
  }
}

struct VertexFit {
  int ring = 1;
  bool reduced = false, degenerate = false;
};

// Per-thread scratch of the fits.
struct Scratch {
  std::vector<double> rows = std::vector<double>(kMaxPatchNodes * detail::kMaxCoefficients);
  std::vector<double> b = std::vector<double>(kMaxPatchNodes);
  std::vector<double> f = std::vector<double>(kMaxPatchNodes);
  std::vector<double> op = std::vector<double>((detail::kMaxOrder + 1) * kMaxPatchNodes);
};

// Values minus the centre value at the n patch nodes `ids`; returns max |value| (noise floor scale).
// The nodal values in node order (vertices, edge nodes, triangle nodes) without copying them.
struct NodeValues {
  std::span<const double> vertex, edge, triangle;
  double operator[](std::size_t id) const {
    if (id < vertex.size()) return vertex[id];
    id -= vertex.size();
    return id < edge.size() ? edge[id] : triangle[id - edge.size()];
  }
};

template <class Values>  // std::span<const double> or NodeValues
double patch_values(const int* ids, int n, const Values& node_values, std::size_t v, double* f) {
  const double fc = node_values[v];
  double scale = std::fabs(fc);
  for (int i = 0; i < n; ++i) {
    const double fi = node_values[static_cast<std::size_t>(ids[i])];
    scale = std::max(scale, std::fabs(fi));
    f[i] = fi - fc;
  }
  return scale;
}

// d^m f(v): the pull-back of dg, set to 0 below the rounding-noise floor: in whitened
// coordinates the patch has unit size, so dg is the m-th variation of the data across the
// patch; below noise_floor * max|value| it is the rounding of the nodal values (e.g. the third
// derivatives of a quadratic), not a signal a metric should be scaled from.
void finish(double* dg, const Sym2& whitening, int m, double noise_floor, double scale, double* out) {
  double dg_max = 0;
  for (int s = 0; s <= m; ++s) dg_max = std::max(dg_max, std::fabs(dg[s]));
  if (dg_max <= noise_floor * scale) std::fill(dg, dg + m + 1, 0.0);
  detail::pull_back(whitening, m, dg, out);
}

// Where the fit of a vertex goes: without `values`, the operator (`op`, (order + 1) rows of
// `nodes` entries on the patch nodes `ids`, and `whitening`), else the derivatives to `out`.
struct FitSink {
  const std::vector<double>* values = nullptr;
  double* out = nullptr;
  int nodes = 0;
  Sym2 whitening;
};

// One fit of degree q on the current patch; true if full rank (or forced).
bool fit_patch(int v, int q, int order, const RecoveryOptions& opt, bool force, const PatchBuilder& patch,
               Scratch& s, FitSink& sink) {
  double dg[detail::kMaxOrder + 1];
  if (!sink.values) {
    const detail::FitResult r = fit_of_degree(q, patch.offsets(), nullptr, order, opt, force, s.rows.data(),
                                              s.b.data(), dg, s.op.data());
    sink.nodes = patch.size();
    sink.whitening = r.whitening;
    return r.full_rank || force;
  }
  const double scale = patch_values(patch.node_ids(), patch.size(), std::span<const double>(*sink.values),
                                    static_cast<std::size_t>(v), s.f.data());
  const detail::FitResult r =
      fit_of_degree(q, patch.offsets(), s.f.data(), order, opt, force, s.rows.data(), s.b.data(), dg, nullptr);
  if (r.full_rank || force) finish(dg, r.whitening, order, opt.noise_floor, scale, sink.out);
  return r.full_rank || force;
}

// The growing-patch search of recovery.hpp step 4 for vertex v (it depends on the geometry
// only: the rank test is on the weighted Vandermonde matrix), then the fit into `sink`.
VertexFit fit_vertex(int v, bool boundary, int order, const RecoveryOptions& opt, PatchBuilder& patch, Scratch& s,
                     FitSink& sink) {
  const double ratio = boundary ? opt.boundary_points_ratio : opt.points_ratio;
  VertexFit fit;
  patch.start(v);
  int last_ring = 1;
  for (int q = order + opt.extra_degree; q >= order; --q) {
    const int p = dim_poly(q);
    const auto need = static_cast<int>(std::ceil(ratio * p));
    for (int k = 1; k <= opt.max_rings; ++k) {
      const bool grew = patch.grow_to(k);
      if (!grew && k > 1) break;  // the patch is the whole component
      last_ring = k;
      const int n = patch.gather(k);
      if (n < need) {  // too few nodes: grow, unless this is the largest patch there is
        if (n < p) continue;
        if (k < opt.max_rings && patch.grow_to(k + 1)) continue;
      }
      if (fit_patch(v, q, order, opt, false, patch, s, sink)) {
        fit.ring = k;
        fit.reduced = q < order + opt.extra_degree;
        return fit;
      }
    }
  }
  // rank-deficient even at the lowest degree: basic solution, finite
  patch.gather(last_ring);
  fit_patch(v, order, order, opt, true, patch, s, sink);
  fit.ring = last_ring;
  fit.degenerate = true;
  return fit;
}

// ---- all vertices ---------------------------------------------------------------------------
constexpr std::size_t kChunk = 1024;  // vertices per parallel chunk

void check_options(const RecoveryOptions& opt) {
  if (opt.extra_degree < 0 || opt.extra_degree > 1) throw std::invalid_argument("recovery: extra_degree must be 0 or 1");
  if (opt.smoothing_sweeps < 0 || opt.smoothing_sweeps > 100)
    throw std::invalid_argument("recovery: smoothing_sweeps must be in 0..100");
  if (opt.max_rings < 1 || opt.max_rings > 8) throw std::invalid_argument("recovery: max_rings must be in 1..8");
  if (!(opt.points_ratio >= 1) || !(opt.boundary_points_ratio >= 1))
    throw std::invalid_argument("recovery: points ratios must be >= 1");
}

void check_values(std::span<const double> values, std::size_t expected, const char* who, const char* what) {
  if (values.size() != expected)
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(values.size()) + " " + what + " values for " +
                                std::to_string(expected) + " nodes");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(std::string(who) + ": " + what + " value " + std::to_string(i) + " is not finite");
}

// Optional Jacobi smoothing over the vertex neighbourhoods.
void smooth(const Csr& nbr, int sweeps, DerivativeField& field) {
  if (sweeps == 0) return;
  const int m1 = field.order + 1;
  const auto nv = static_cast<std::ptrdiff_t>(nbr.start.size() - 1);
  std::vector<double> next(field.values.size());
  for (int sweep = 0; sweep < sweeps; ++sweep) {
#pragma omp parallel for schedule(static) if (nv > static_cast<std::ptrdiff_t>(kChunk))
    for (std::ptrdiff_t v = 0; v < nv; ++v) {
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

void summarise(const std::vector<VertexFit>& fits, const std::vector<std::uint8_t>& on_boundary, RecoveryReport& rep) {
  rep = RecoveryReport{};
  rep.vertices = fits.size();
  for (std::size_t v = 0; v < fits.size(); ++v) {
    rep.boundary_vertices += on_boundary[v];
    rep.rings[std::min<std::size_t>(static_cast<std::size_t>(fits[v].ring), rep.rings.size() - 1)]++;
    rep.reduced_degree += fits[v].reduced && !fits[v].degenerate;
    rep.degenerate += fits[v].degenerate;
  }
}

// The recovery of every vertex, in parallel over fixed chunks of vertices: each vertex's
// result depends on its patch only, so it does not depend on the number of threads.
DerivativeField recover(const Layout& lay, const std::vector<double>& node_values, int order,
                        const RecoveryOptions& opt, RecoveryReport* report) {
  const std::size_t nv = lay.mesh.num_vertices();
  const std::vector<std::uint8_t> on_boundary = boundary_vertices(lay.nbr, lay.tris);
  DerivativeField field = make_field(nv, order);
  std::vector<VertexFit> fits(nv);
  const auto nchunks = static_cast<std::ptrdiff_t>((nv + kChunk - 1) / kChunk);
#pragma omp parallel if (nchunks > 1)
  {
    PatchBuilder patch(lay);
    Scratch s;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t c = 0; c < nchunks; ++c) {
      const std::size_t b = static_cast<std::size_t>(c) * kChunk, e = std::min(nv, b + kChunk);
      for (std::size_t v = b; v < e; ++v) {
        FitSink sink;
        sink.values = &node_values;
        sink.out = field.values.data() + v * static_cast<std::size_t>(order + 1);
        fits[v] = fit_vertex(static_cast<int>(v), on_boundary[v] != 0, order, opt, patch, s, sink);
      }
    }
  }
  smooth(lay.nbr, opt.smoothing_sweeps, field);
  if (report) summarise(fits, on_boundary, *report);
  return field;
}

// The coordinates of the edge and triangle nodes, once per layout (the patches read them).
void node_points(Layout& lay) {
  if (lay.data_degree == 1) return;
  const std::size_t ne = lay.edges->edges.size();
  lay.points.reserve(ne * static_cast<std::size_t>(lay.data_degree - 1) + (lay.data_degree == 3 ? lay.mesh.num_triangles() : 0));
  for (std::size_t e = 0; e < ne; ++e)
    for (int j = 0; j < lay.data_degree - 1; ++j) lay.points.push_back(lay.edge_point(e, j));
  if (lay.data_degree == 3)
    for (std::size_t t = 0; t < lay.mesh.num_triangles(); ++t) lay.points.push_back(lay.mesh.barycentre(t));
}

// The checks of the mesh, the edge table and the options, then the layout of the data's
// nodes (vertices, edge nodes, triangle nodes).
Layout make_layout(const TriangleMesh& mesh, const EdgeTable* edges, int data_degree, int order,
                   const RecoveryOptions& options, const char* who) {
  check_order(order, detail::kMaxOrder, who);
  check_options(options);
  mesh.validate();
  const std::size_t nv = mesh.num_vertices();
  if (edges) {
    if (edges->triangle_edges.size() != mesh.num_triangles())
      throw std::invalid_argument(std::string(who) + ": the edge table does not belong to this mesh");
    for (const auto& e : edges->edges)
      if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(e[0]) >= nv || static_cast<std::size_t>(e[1]) >= nv)
        throw std::invalid_argument(std::string(who) + ": the edge table does not belong to this mesh");
  }
  Layout lay{mesh, edges, data_degree, vertex_rows(mesh, false), vertex_rows(mesh, true), {}, {}};
  if (edges) lay.vedges = vertex_edges(*edges, nv);
  node_points(lay);
  return lay;
}

// The nodal values in node order (vertices, edge nodes, triangle nodes), checked.
std::vector<double> node_values_of(std::size_t nv, std::size_t ne, std::size_t nt, int data_degree,
                                   std::span<const double> vertex_values, std::span<const double> edge_values,
                                   std::span<const double> triangle_values, const char* who) {
  check_values(vertex_values, nv, who, "vertex");
  if (data_degree > 1) check_values(edge_values, ne * static_cast<std::size_t>(data_degree - 1), who, "edge");
  if (data_degree == 3) check_values(triangle_values, nt, who, "triangle");
  std::vector<double> node_values;
  node_values.reserve(vertex_values.size() + edge_values.size() + triangle_values.size());
  node_values.insert(node_values.end(), vertex_values.begin(), vertex_values.end());
  node_values.insert(node_values.end(), edge_values.begin(), edge_values.end());
  node_values.insert(node_values.end(), triangle_values.begin(), triangle_values.end());
  return node_values;
}

// Checks, the layout of the data's nodes, then recover().
DerivativeField recover_from(const TriangleMesh& mesh, const EdgeTable* edges, int data_degree,
                             std::span<const double> vertex_values, std::span<const double> edge_values,
                             std::span<const double> triangle_values, int order, const RecoveryOptions& options,
                             RecoveryReport* report, const char* who) {
  const Layout lay = make_layout(mesh, edges, data_degree, order, options, who);
  const std::vector<double> node_values =
      node_values_of(mesh.num_vertices(), edges ? edges->edges.size() : 0, mesh.num_triangles(), data_degree,
                     vertex_values, edge_values, triangle_values, who);
  return recover(lay, node_values, order, options, report);
}

}  // namespace

// ---- the prepared recovery ------------------------------------------------------------------
// The fits of the vertices of one chunk [b, b + kChunk): the patch of vertex b + j is
// nodes[start[j] .. start[j+1]), its (order + 1) rows (of that length) from (order + 1) start[j].
struct OperatorChunk {
  std::vector<int> start, nodes;
  std::vector<double> rows;
};

struct RecoveryOperator::Impl {
  int data_degree = 1, order = 2;
  RecoveryOptions options;
  std::size_t num_vertices = 0, num_edges = 0, num_triangles = 0;
  std::vector<OperatorChunk> chunks;  // written once each, by one thread: no copy, no regrowth
  std::vector<Sym2> whitening;
  std::vector<VertexFit> fits;
  std::vector<std::uint8_t> on_boundary;
  Csr nbr;  // the smoothing sweeps
};

namespace {

// The fits of the vertices [b, e) into `scratch` (per thread, reused: no regrowth), then
// copied once into their chunk at its exact size.
void build_chunk(RecoveryOperator::Impl& op, std::size_t b, std::size_t e, PatchBuilder& patch, Scratch& s,
                 OperatorChunk& scratch, OperatorChunk& chunk) {
  const int m1 = op.order + 1;
  scratch.start.assign(1, 0);
  scratch.nodes.clear();
  scratch.rows.clear();
  for (std::size_t v = b; v < e; ++v) {
    FitSink sink;
    op.fits[v] = fit_vertex(static_cast<int>(v), op.on_boundary[v] != 0, op.order, op.options, patch, s, sink);
    op.whitening[v] = sink.whitening;
    scratch.nodes.insert(scratch.nodes.end(), patch.node_ids(), patch.node_ids() + sink.nodes);
    scratch.rows.insert(scratch.rows.end(), s.op.data(), s.op.data() + m1 * sink.nodes);
    scratch.start.push_back(static_cast<int>(scratch.nodes.size()));
  }
  chunk.start.assign(scratch.start.begin(), scratch.start.end());
  chunk.nodes.assign(scratch.nodes.begin(), scratch.nodes.end());
  chunk.rows.assign(scratch.rows.begin(), scratch.rows.end());
}

}  // namespace

RecoveryOperator::RecoveryOperator(const TriangleMesh& mesh, const EdgeTable* edges, int data_degree, int order,
                                   const RecoveryOptions& options, const char* who) {
  const Layout lay = make_layout(mesh, edges, data_degree, order, options, who);
  auto op = std::make_shared<Impl>();
  const std::size_t nv = mesh.num_vertices();
  op->data_degree = data_degree, op->order = order, op->options = options;
  op->num_vertices = nv, op->num_edges = edges ? edges->edges.size() : 0, op->num_triangles = mesh.num_triangles();
  op->whitening.resize(nv);
  op->fits.resize(nv);
  op->on_boundary = boundary_vertices(lay.nbr, lay.tris);
  op->chunks.resize((nv + kChunk - 1) / kChunk);
  const auto nchunks = static_cast<std::ptrdiff_t>(op->chunks.size());
#pragma omp parallel if (nchunks > 1)
  {
    PatchBuilder patch(lay);
    Scratch s;
    OperatorChunk scratch;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t c = 0; c < nchunks; ++c) {
      const std::size_t b = static_cast<std::size_t>(c) * kChunk;
      build_chunk(*op, b, std::min(nv, b + kChunk), patch, s, scratch, op->chunks[c]);
    }
  }
  if (options.smoothing_sweeps > 0) op->nbr = lay.nbr;
  impl_ = std::move(op);
}

RecoveryOperator RecoveryOperator::p1(const TriangleMesh& mesh, int order, const RecoveryOptions& options) {
  return RecoveryOperator(mesh, nullptr, 1, order, options, "RecoveryOperator::p1");
}
RecoveryOperator RecoveryOperator::p2(const TriangleMesh& mesh, const EdgeTable& edges, int order,
                                      const RecoveryOptions& options) {
  return RecoveryOperator(mesh, &edges, 2, order, options, "RecoveryOperator::p2");
}
RecoveryOperator RecoveryOperator::p3(const TriangleMesh& mesh, const EdgeTable& edges, int order,
                                      const RecoveryOptions& options) {
  return RecoveryOperator(mesh, &edges, 3, order, options, "RecoveryOperator::p3");
}

int RecoveryOperator::data_degree() const { return impl_->data_degree; }
int RecoveryOperator::order() const { return impl_->order; }
const RecoveryOptions& RecoveryOperator::options() const { return impl_->options; }

std::size_t RecoveryOperator::memory_bytes() const {
  const Impl& op = *impl_;
  std::size_t bytes = op.whitening.size() * sizeof(Sym2) + op.fits.size() * sizeof(VertexFit) +
                      op.on_boundary.size() + (op.nbr.start.size() + op.nbr.items.size()) * sizeof(int);
  for (const OperatorChunk& c : op.chunks)
    bytes += (c.start.capacity() + c.nodes.capacity()) * sizeof(int) + c.rows.capacity() * sizeof(double);
  return bytes;
}

// Step 5 of recovery.hpp with the stored fit: dg = rows (f - f_v), the noise floor, the pull-back.
DerivativeField RecoveryOperator::apply(std::span<const double> vertex_values, std::span<const double> edge_values,
                                        std::span<const double> triangle_values, RecoveryReport* report) const {
  const Impl& op = *impl_;
  const char* who = "RecoveryOperator::apply";
  check_values(vertex_values, op.num_vertices, who, "vertex");
  if (op.data_degree > 1) check_values(edge_values, op.num_edges * static_cast<std::size_t>(op.data_degree - 1), who, "edge");
  if (op.data_degree == 3) check_values(triangle_values, op.num_triangles, who, "triangle");
  const NodeValues values{vertex_values, op.data_degree > 1 ? edge_values : std::span<const double>{},
                          op.data_degree == 3 ? triangle_values : std::span<const double>{}};
  const int m1 = op.order + 1;
  DerivativeField field = make_field(op.num_vertices, op.order);
  for_each_chunk(
      op.num_vertices,
      [&](std::size_t b, std::size_t e) {
        const OperatorChunk& chunk = op.chunks[b / kChunk];
        double f[kMaxPatchNodes], dg[detail::kMaxOrder + 1];
        for (std::size_t v = b; v < e; ++v) {
          const int j = static_cast<int>(v - b), n = chunk.start[j + 1] - chunk.start[j];
          const double scale = patch_values(chunk.nodes.data() + chunk.start[j], n, values, v, f);
          const double* row = chunk.rows.data() + static_cast<std::size_t>(chunk.start[j]) * m1;
          for (int s = 0; s < m1; ++s, row += n) {
            double sum = 0;
            for (int i = 0; i < n; ++i) sum += row[i] * f[i];
            dg[s] = sum;
          }
          finish(dg, op.whitening[v], op.order, op.options.noise_floor, scale, field.values.data() + v * m1);
        }
      },
      true, kChunk);
  smooth(op.nbr, op.options.smoothing_sweeps, field);
  if (report) summarise(op.fits, op.on_boundary, *report);
  return field;
}

DerivativeField sample_derivatives(const TriangleMesh& mesh, const SmoothFunction& f, int order) {
  check_order(order, 3, "sample_derivatives");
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
  return recover_from(mesh, nullptr, 1, vertex_values, {}, {}, order, options, report, "recover_derivatives_p1");
}

DerivativeField recover_derivatives_p2(const TriangleMesh& mesh, const EdgeTable& edges,
                                       std::span<const double> vertex_values, std::span<const double> edge_values,
                                       int order, const RecoveryOptions& options, RecoveryReport* report) {
  return recover_from(mesh, &edges, 2, vertex_values, edge_values, {}, order, options, report,
                      "recover_derivatives_p2");
}

DerivativeField recover_derivatives_p3(const TriangleMesh& mesh, const EdgeTable& edges,
                                       std::span<const double> vertex_values, std::span<const double> edge_values,
                                       std::span<const double> triangle_values, int order,
                                       const RecoveryOptions& options, RecoveryReport* report) {
  return recover_from(mesh, &edges, 3, vertex_values, edge_values, triangle_values, order, options, report,
                      "recover_derivatives_p3");
}

}  // namespace anisometric
