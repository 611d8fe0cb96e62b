// FreeFem++ plugin "AnisoMetric": the thesis' optimal anisotropic metrics for adaptmesh.
//
//   load "AnisoMetric"
//   real[int] m = anisoMetric(Th, u, degree=2, norm="H1", p=2, alpha=100, target=2000,
//                             hmin=1e-5, hmax=0.5, threads=0, cache=1);
//   fespace Mh(Th, [P1, P1, P1]); Mh [m11, m12, m22]; m11[] = m;
//   Th = adaptmesh(Th, m11, m12, m22, IsMetric=1, nbvx=100000);
//
// The result has MetricPk's layout: [m11, m12, m22] per vertex, in the units adaptmesh
// expects with IsMetric=1 (an edge has length 1 in the metric). The metric is the thesis'
// optimal metric for the Lagrange interpolation of degree `degree` (1..3) measured in the
// norm `norm` (section secOptAniso4p2, eq. optMetric), scaled so that
// (4/sqrt 3) int sqrt(det m) = target (the predicted number of triangles), then clamped to
// [1/hmax^2, 1/hmin^2].
//
// threads= (0 = all cores), diameter= and patch= as the program's --threads, --diameter, --patch.
// cache=1 (default) keeps the core's copy of the last mesh and its prepared recoveries (the
// least-squares fits of every vertex patch, which depend on the geometry only) for the next
// call on the same mesh (the first call of a data layout and order recovers directly, the
// second prepares, the next ones reuse); cache=0 converts the mesh for this call only and
// recovers directly. Both recoveries are the same fits, rounded differently: results agree to
// ~1e-12 relative, and each is bitwise the same for any number of threads.
//
// MetricPk's named parameters are accepted too, with MetricPk's meaning (kDeg, rDeg, pExp,
// mass, Derivatives, ...; metricpk_names.hpp): a MetricPk script runs with only the name
// of the function changed.
//
// Data: `u` is any real expression (a func, a formula, an FE function).
//  - A scalar P1 FE function on Th: its vertex values (the dofs), P1 recovery.
//  - A scalar P2 FE function on Th: its dofs (vertices + edge midpoints), P2 recovery.
//  - Anything else: sampled at the P2 Lagrange nodes of Th (P3 nodes for degree 3),
//    recovery of the derivatives of order m = degree + 1 from those nodes.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ff++.hpp"

#include "anisometric/mesh.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/parallel.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/regularised_metric_field.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "metricpk_names.hpp"

using namespace Fem2D;

namespace {

namespace am = anisometric;
namespace amp = anisometric::plugin;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

am::Extent bounding_box(const am::TriangleMesh& mesh) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& z : mesh.vertices) {
    xmin = std::min(xmin, z.x), xmax = std::max(xmax, z.x);
    ymin = std::min(ymin, z.y), ymax = std::max(ymax, z.y);
  }
  double area = 0;  // the mesh's own: the diameter constraint counts edges of the uniform mesh on it
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) area += mesh.area(t);
  return {xmax - xmin, ymax - ymin, area};
}

// [m11, m12, m22] per vertex, freed by FreeFem with the stack. Never lets a NaN out.
AnyType metric_array(Stack stack, const std::vector<am::Sym2>& metric) {
  KN<double>* pm = new KN<double>(3 * static_cast<long>(metric.size()));
  KN<double>& m = *pm;
  for (std::size_t i = 0; i < metric.size(); ++i) {
    const am::Sym2& h = metric[i];
    if (!h.finite()) {
      delete pm;
      ExecError("anisoMetric: internal error, non-finite metric at vertex " + std::to_string(i));
    }
    const long j = 3 * static_cast<long>(i);
    m[j] = h.a, m[j + 1] = h.b, m[j + 2] = h.c;
  }
  Add2StackOfPtr2Free(stack, pm);
  return SetAny<KN<double>>(m);
}

// Where the values of u come from (see the file comment).
enum class Data { Sampled, P1Dofs, P2Dofs };

class AnisoMetric : public E_F0mps {
 public:
  static basicAC_F0::name_and_type name_param[];
  typedef KN_<double> Result;
  static const int n_name_param = 24;
  // Our names, then MetricPk's (metricpk_names.hpp gives their meaning).
  enum Param {
    kDegree, kNorm, kP, kAlpha, kTarget, kHmin, kHmax, kDerivatives, kGrading, kLipschitz, kThreads, kDiameter, kPatch, kCache,
    kKDeg, kRDeg, kPExp, kMass, kDerivativesPk, kMetricType, kTriangulationType,
    kIterJacobiDeriv, kIterJacobiMetric, kRmax
  };
  Expression nargs[n_name_param];
  Expression expTh = nullptr;
  Expression expu = nullptr;   // u as a real expression (always)
  Expression expfe = nullptr;  // u as an FE function, when it is one

  explicit AnisoMetric(const basicAC_F0& args) {
    args.SetNameParam(n_name_param, name_param, nargs);
    expTh = to<pmesh>(args[0]);
    if (args[1].left() == atype<pfer>()) expfe = to<pfer>(args[1]);
    expu = to<double>(args[1]);
  }

  static ArrayOfaType typeargs() { return ArrayOfaType(atype<pmesh>(), atype<double>()); }
  static E_F0* f(const basicAC_F0& args) { return new AnisoMetric(args); }
  AnyType operator()(Stack stack) const;

 private:
  // The options of one call, resolved (both spellings) and validated.
  struct Call {
    am::MetricOptions metric;
    am::RegularisationOptions regularisation;  // graded / Lipschitz-size metrics (0 = off)
    KN<double>* derivatives_out = nullptr;
    bool derivatives_sized = false;  // MetricPk's Derivatives=: the array must have (m+1) nv entries
  };

  double arg(int i, Stack s, double a) const { return nargs[i] ? GetAny<double>((*nargs[i])(s)) : a; }
  long arg(int i, Stack s, long a) const { return nargs[i] ? GetAny<long>((*nargs[i])(s)) : a; }
  std::string arg(int i, Stack s, const std::string& a) const {
    return nargs[i] ? *GetAny<string*>((*nargs[i])(s)) : a;
  }
  KN<double>* arg(int i, Stack s, KN<double>* a) const {
    return nargs[i] ? GetAny<KN<double>*>((*nargs[i])(s)) : a;
  }
  template <class T>
  std::optional<T> given(int i, Stack s) const {
    if (!nargs[i]) return std::nullopt;
    return arg(i, s, T{});
  }

  amp::PluginNames read_names(Stack stack) const;
  Call read_options(Stack stack, const am::Extent& extent) const;
  AnyType compute(Stack stack) const;
};

basicAC_F0::name_and_type AnisoMetric::name_param[AnisoMetric::n_name_param] = {
    {"degree", &typeid(long)},   {"norm", &typeid(string*)},  {"p", &typeid(double)},
    {"alpha", &typeid(double)},  {"target", &typeid(double)}, {"hmin", &typeid(double)},
    {"hmax", &typeid(double)},   {"derivatives", &typeid(KN<double>*)},
    {"grading", &typeid(double)}, {"lipschitz", &typeid(double)}, {"threads", &typeid(long)},
    {"diameter", &typeid(double)}, {"patch", &typeid(long)}, {"cache", &typeid(long)},
    // MetricPk's names
    {"kDeg", &typeid(long)},     {"rDeg", &typeid(long)},     {"pExp", &typeid(double)},
    {"mass", &typeid(double)},   {"Derivatives", &typeid(KN<double>*)},
    {"MetricType", &typeid(long)}, {"TriangulationType", &typeid(long)},
    {"iterJacobiDeriv", &typeid(long)}, {"iterJacobiMetric", &typeid(long)}, {"rmax", &typeid(double)}};

amp::PluginNames AnisoMetric::read_names(Stack s) const {
  amp::PluginNames n;
  n.degree = given<long>(kDegree, s);
  if (nargs[kNorm]) n.norm = arg(kNorm, s, std::string());
  n.p = given<double>(kP, s);
  n.target = given<double>(kTarget, s);
  n.derivatives = nargs[kDerivatives] != nullptr;
  n.kDeg = given<long>(kKDeg, s);
  n.rDeg = given<long>(kRDeg, s);
  n.pExp = given<double>(kPExp, s);
  n.mass = given<double>(kMass, s);
  n.Derivatives = nargs[kDerivativesPk] != nullptr;
  n.MetricType = given<long>(kMetricType, s);
  n.TriangulationType = given<long>(kTriangulationType, s);
  n.iterJacobiDeriv = given<long>(kIterJacobiDeriv, s);
  n.iterJacobiMetric = given<long>(kIterJacobiMetric, s);
  n.rmax = given<double>(kRmax, s);
  return n;
}

// Both spellings resolved (metricpk_names.hpp), then our defaults and the validation of every
// value in the run settings (run_settings.hpp); a refused value is an execution error.
AnisoMetric::Call AnisoMetric::read_options(Stack stack, const am::Extent& extent) const {
  amp::ResolvedNames names;
  am::RunSettings settings;
  try {
    names = amp::resolve_names(read_names(stack));
    am::RunRequest request;
    request.program = am::Program::Plugin;
    request.extent = extent;
    request.degree = static_cast<int>(names.degree.value_or(1L));
    request.norm = names.norm.value_or("L2");
    request.p = names.p;
    request.target = names.target;
    request.alpha = given<double>(kAlpha, stack);
    request.hmin = given<double>(kHmin, stack);
    request.hmax = given<double>(kHmax, stack);
    request.grading = given<double>(kGrading, stack);
    request.lipschitz = given<double>(kLipschitz, stack);
    request.diameter = given<double>(kDiameter, stack);
    if (const auto patch = given<long>(kPatch, stack)) request.patch = *patch != 0;
    settings = am::resolve_settings(request);
  } catch (const std::exception& e) {
    ExecError(std::string("anisoMetric: ") + e.what());
  }
  for (const std::string& note : names.notes) cout << "  -- anisoMetric note: " << note << endl;
  Call call;
  call.metric = settings.metric;
  call.regularisation = settings.regularisation;
  KN<double>* none = nullptr;
  call.derivatives_out = names.derivatives == amp::DerivativesArray::MetricPk ? arg(kDerivativesPk, stack, none)
                                                                              : arg(kDerivatives, stack, none);
  call.derivatives_sized = names.derivatives == amp::DerivativesArray::MetricPk;
  return call;
}

Data classify(Stack stack, Expression expfe, const Mesh& Th, std::size_t num_edges) {
  if (!expfe) return Data::Sampled;
  const pfer fe = GetAny<pfer>((*expfe)(stack));
  if (!fe.first || !fe.first->x() || !fe.first->Vh) ExecError("anisoMetric: the FE function u is not initialised");
  const auto& Vh = *fe.first->Vh;
  if (&Vh.Th != &Th || Vh.N != 1) return Data::Sampled;
  if (Vh.NbOfDF == Th.nv && Vh.MaximalNbOfDF() == 3) return Data::P1Dofs;
  if (Vh.NbOfDF == Th.nv + static_cast<long>(num_edges) && Vh.MaximalNbOfDF() == 6) return Data::P2Dofs;
  return Data::Sampled;
}

am::TriangleMesh to_core_mesh(const Mesh& Th) {
  am::TriangleMesh mesh;
  mesh.vertices.resize(Th.nv);
  for (int i = 0; i < Th.nv; ++i) mesh.vertices[i] = {Th(i).x, Th(i).y};
  mesh.triangles.resize(Th.nt);
  for (int k = 0; k < Th.nt; ++k) mesh.triangles[k] = {int(Th(k, 0)), int(Th(k, 1)), int(Th(k, 2))};
  mesh.validate();
  return mesh;
}

// Values of u at the Lagrange nodes of degree `degree` (1: vertices; 2: + edge midpoints;
// 3: + two nodes per edge at 1/3, 2/3 from edges[e][0] and the centroids: the core's
// FeFunction layout), evaluated triangle-locally. Non-finite values are an execution error.
am::FeFunction sample_nodes(Stack stack, Expression expu, const Mesh& Th, const am::EdgeTable& edges, int degree) {
  const std::size_t ne = edges.edges.size();
  am::FeFunction u;
  u.degree = degree;
  u.vertex_values.assign(Th.nv, NAN);
  u.edge_values.assign((degree - 1) * ne, NAN);
  u.cell_values.assign(degree == 3 ? Th.nt : 0, NAN);
  MeshPoint* mp = MeshPointStack(stack);
  const MeshPoint saved = *mp;
  std::vector<char> vdone(Th.nv, 0), edone(ne, 0);
  auto eval = [&](const Triangle& K, int k, const R2& Phat) {
    mp->set(Th, K(Phat), Phat, K, K.lab);
    const double v = GetAny<double>((*expu)(stack));
    if (!std::isfinite(v)) {
      const R2 P = K(Phat);
      *mp = saved;
      ExecError("anisoMetric: u is not finite at (" + num(P.x) + ", " + num(P.y) + ") in triangle " + std::to_string(k));
    }
    return v;
  };
  for (int k = 0; k < Th.nt; ++k) {
    const Triangle& K = Th[k];
    for (int j = 0; j < 3; ++j) {
      const int v = Th(k, j);
      if (!vdone[v]) u.vertex_values[v] = eval(K, k, TriangleHat[j]), vdone[v] = 1;
      const int e = edges.triangle_edges[k][j];  // edge opposite local vertex j
      if (degree == 1 || edone[e]) continue;
      // local vertex of edges[e][0] and of edges[e][1]
      const int a = (j + 1) % 3, b = (j + 2) % 3;
      const bool forward = Th(k, a) == edges.edges[e][0];
      const R2 first = TriangleHat[forward ? a : b], second = TriangleHat[forward ? b : a];
      for (int i = 1; i < degree; ++i) {
        const double t = static_cast<double>(i) / degree;
        u.edge_values[(degree - 1) * e + (i - 1)] = eval(K, k, first * (1 - t) + second * t);
      }
      edone[e] = 1;
    }
    if (degree == 3) u.cell_values[k] = eval(K, k, R2(1. / 3, 1. / 3));
  }
  *mp = saved;
  return u;
}

// The dofs of a scalar P1 or P2 FE function on Th, copied without evaluation (the core's
// FeFunction layout): node j < 3 of triangle k is its vertex j, node 3 + j (P2) the midpoint
// of the edge opposite vertex j. Non-finite values are an execution error.
am::FeFunction read_dofs(Stack stack, Expression expfe, const Mesh& Th, const am::EdgeTable& edges, Data data) {
  const pfer fe = GetAny<pfer>((*expfe)(stack));
  const FESpace& Vh = *fe.first->Vh;
  const KN<double>& x = *fe.first->x();
  am::FeFunction u;
  u.degree = data == Data::P2Dofs ? 2 : 1;
  u.vertex_values.assign(Th.nv, NAN);
  u.edge_values.assign(data == Data::P2Dofs ? edges.edges.size() : 0, NAN);
  // Vh(k, i) falls back to Th(k, i) (3 vertices) without a node table, which P2 has: GCC's
  // array-bounds analysis of that branch is a false positive here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
  for (int k = 0; k < Th.nt; ++k)
    for (int j = 0; j < 3; ++j) {
      u.vertex_values[Th(k, j)] = x[Vh(k, j)];
      if (data == Data::P2Dofs) u.edge_values[edges.triangle_edges[k][j]] = x[Vh(k, 3 + j)];
    }
#pragma GCC diagnostic pop
  for (double v : u.vertex_values)
    if (!std::isfinite(v)) ExecError("anisoMetric: the FE function u has a non-finite value");
  for (double v : u.edge_values)
    if (!std::isfinite(v)) ExecError("anisoMetric: the FE function u has a non-finite value");
  return u;
}

// The core's view of a FreeFem mesh, kept between calls (cache=1): the mesh, its edges, its
// extent and the prepared recoveries (RecoveryOperator: the fits of every vertex patch as
// pseudo-inverse rows, 0.5-1.5 kB per vertex each) of the last mesh seen. A call on a mesh with
// the same vertices and triangles (compared exactly, not by a checksum) reuses them; any other
// mesh replaces them, so a changed mesh is never served stale. Preparing a recovery costs
// 2-3x a direct one, so the first call of a (data layout, order) on a mesh recovers
// directly (an adaptation loop, a new mesh per call, pays nothing more) and the second one
// prepares it for the next.
struct PreparedMesh {
  am::TriangleMesh mesh;
  am::EdgeTable edges;
  am::Extent extent;
  std::vector<am::RecoveryOperator> recoveries;  // at most kMaxRecoveries, the newest last
  std::vector<std::pair<int, int>> seen;         // (data degree, order) recovered once directly
  static constexpr std::size_t kMaxRecoveries = 4;

  const am::RecoveryOperator* recovery(int data_degree, int order) {
    for (const am::RecoveryOperator& r : recoveries)
      if (r.data_degree() == data_degree && r.order() == order) return &r;
    const std::pair<int, int> key{data_degree, order};
    if (std::find(seen.begin(), seen.end(), key) == seen.end()) {
      seen.push_back(key);
      return nullptr;
    }
    if (recoveries.size() == kMaxRecoveries) recoveries.erase(recoveries.begin());
    recoveries.push_back(data_degree == 1   ? am::RecoveryOperator::p1(mesh, order)
                         : data_degree == 2 ? am::RecoveryOperator::p2(mesh, edges, order)
                                            : am::RecoveryOperator::p3(mesh, edges, order));
    return &recoveries.back();
  }
};

bool same_mesh(const Mesh& Th, const am::TriangleMesh& mesh) {
  if (static_cast<std::size_t>(Th.nv) != mesh.num_vertices() || static_cast<std::size_t>(Th.nt) != mesh.num_triangles())
    return false;
  for (int i = 0; i < Th.nv; ++i)
    if (Th(i).x != mesh.vertices[i].x || Th(i).y != mesh.vertices[i].y) return false;
  for (int k = 0; k < Th.nt; ++k)
    for (int j = 0; j < 3; ++j)
      if (Th(k, j) != mesh.triangles[k][j]) return false;
  return true;
}

PreparedMesh prepare(const Mesh& Th) {
  PreparedMesh p;
  p.mesh = to_core_mesh(Th);
  p.edges = am::build_edges(p.mesh);
  p.extent = bounding_box(p.mesh);
  return p;
}

PreparedMesh& cached_mesh(const Mesh& Th) {
  static PreparedMesh last;
  if (!same_mesh(Th, last.mesh)) {
    last = PreparedMesh{};  // free the old one first
    last = prepare(Th);
  }
  return last;
}

// Derivatives of order m from nodal values of degree 1..3 (core recovery; with the cache, by
// the mesh's prepared recovery).
am::DerivativeField recover(PreparedMesh& prep, const am::FeFunction& u, int order, bool cache) {
  if (const am::RecoveryOperator* op = cache ? prep.recovery(u.degree, order) : nullptr)
    return op->apply(u.vertex_values, u.edge_values, u.cell_values);
  const am::TriangleMesh& mesh = prep.mesh;
  if (u.degree == 1) return am::recover_derivatives_p1(mesh, u.vertex_values, order);
  if (u.degree == 2) return am::recover_derivatives_p2(mesh, prep.edges, u.vertex_values, u.edge_values, order);
  return am::recover_derivatives_p3(mesh, prep.edges, u.vertex_values, u.edge_values, u.cell_values, order);
}

AnyType AnisoMetric::operator()(Stack stack) const {
  // Core errors (std::invalid_argument, ...) become FreeFem execution errors.
  try {
    return compute(stack);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    ExecError(std::string("anisoMetric: ") + e.what());
  }
  return AnyType();
}

// The recovered derivatives into the script's array: derivatives= is resized; MetricPk's
// Derivatives= must already have (m+1) entries per vertex (an FE function's array, D1[]).
void export_derivatives(KN<double>* out, bool sized, const am::DerivativeField& d) {
  if (!out) return;
  const long n = static_cast<long>(d.values.size());
  if (sized && out->N() != n)
    ExecError("anisoMetric: Derivatives= needs an array of " + std::to_string(n) + " = " +
              std::to_string(d.order + 1) + " x nv values (derivatives of order " + std::to_string(d.order) +
              "), got " + std::to_string(out->N()));
  if (!sized) out->resize(n);
  for (long i = 0; i < n; ++i) (*out)[i] = d.values[static_cast<std::size_t>(i)];
}

AnyType AnisoMetric::compute(Stack stack) const {
  const Mesh* pTh = GetAny<pmesh>((*expTh)(stack));
  if (!pTh) ExecError("anisoMetric: the mesh is empty");
  const Mesh& Th = *pTh;

  // threads of the core's per-vertex stages (0 = all cores); the result does not depend on it
  const long threads = arg(kThreads, stack, 0L);
  if (threads < 0 || threads > 4096) ExecError("anisoMetric: threads must be 0 (all cores) .. 4096, got " + num(threads));
  am::set_thread_count(static_cast<int>(threads));

  std::clock_t clk = std::clock();
  std::ostringstream stages;  // CPU seconds per stage, printed with verbosity > 2
  auto stage = [&](const char* name) {
    const std::clock_t now = std::clock();
    stages << ' ' << name << ' ' << static_cast<double>(now - clk) / CLOCKS_PER_SEC;
    clk = now;
  };
  const long cache = arg(kCache, stack, 1L);
  if (cache != 0 && cache != 1) ExecError("anisoMetric: cache must be 0 or 1, got " + num(cache));
  std::optional<PreparedMesh> once;
  PreparedMesh& prep = cache == 1 ? cached_mesh(Th) : once.emplace(prepare(Th));
  const am::TriangleMesh& mesh = prep.mesh;
  const am::EdgeTable& edges = prep.edges;
  const Call call = read_options(stack, prep.extent);
  const am::MetricOptions& options = call.metric;
  stage("mesh");

  // ---- derivatives (core recovery) and metric (core metric field) ----
  const Data data = classify(stack, expfe, Th, edges.edges.size());
  // P1/P2 dofs are used as they are; other data is sampled at the P2 nodes (P3 for degree 3)
  const int nodes = data == Data::P1Dofs ? 1 : data == Data::P2Dofs ? 2 : std::max(2, options.spec.degree);
  const am::FeFunction values =
      data == Data::Sampled ? sample_nodes(stack, expu, Th, edges, nodes) : read_dofs(stack, expfe, Th, edges, data);
  stage("values");
  const am::DerivativeField derivatives = recover(prep, values, options.spec.order(), cache == 1);
  stage("recovery");
  am::MetricFieldResult field = am::build_metric_field(mesh, derivatives, options);
  stage("metric");

  // Optional thesis Part III regularisation (graded / Lipschitz-size metrics), rescaled to the
  // same target: only ever refines, so the clamps and SPD-ness are kept.
  if (call.regularisation.enabled()) {
    am::regularise_metric_field(mesh, field, options, call.regularisation);
    stage("regularisation");
  }
  export_derivatives(call.derivatives_out, call.derivatives_sized, derivatives);
  if (verbosity > 1)
    cout << "  -- anisoMetric: " << am::norm_name(options.spec.norm, options.spec.p) << "-P" << options.spec.degree
         << ", data " << (data == Data::P1Dofs ? "P1 dofs" : data == Data::P2Dofs ? "P2 dofs" : "sampled")
         << ", target " << options.target_triangles << ", predicted " << field.predicted_triangles
         << ", scale " << field.scale << endl;
  const AnyType result = metric_array(stack, field.metric);
  stage("output");
  if (verbosity > 2) cout << "  -- anisoMetric CPU seconds:" << stages.str() << endl;
  return result;
}

void Load_Init() {
  if (verbosity > 1) cout << "\n  -- load: init AnisoMetric (anisoMetric)\n";
  Global.Add("anisoMetric", "(", new OneOperatorCode<AnisoMetric>());
}

}  // namespace

LOADFUNC(Load_Init)
