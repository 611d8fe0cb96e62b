// FreeFem++ plugin "AnisoMetric": the thesis' optimal anisotropic metrics for adaptmesh.
//
//   load "AnisoMetric"
//   real[int] m = anisoMetric(Th, u, degree=2, norm="H1", p=2, alpha=100, target=2000,
//                             hmin=1e-5, hmax=0.5);
//   fespace Mh(Th, [P1, P1, P1]); Mh [m11, m12, m22]; m11[] = m;
//   Th = adaptmesh(Th, m11, m12, m22, IsMetric=1, nbvx=100000);
//
// The result has MetricPk's layout: [m11, m12, m22] per vertex, in the units adaptmesh
// expects with IsMetric=1 (an edge has length 1 in the metric). The metric is the thesis'
// optimal metric for the Lagrange interpolation of degree `degree` measured in the norm
// `norm` (spec "From shape matrix to metric"), scaled so that (4/sqrt 3) int sqrt(det m)
// = target (the predicted number of triangles), then clamped to [1/hmax^2, 1/hmin^2].
//
// Data: `u` is any real expression (a func, a formula, an FE function).
//  - A scalar P1 FE function on Th: its vertex values (the dofs), P1 recovery.
//  - A scalar P2 FE function on Th: its dofs (vertices + edge midpoints), P2 recovery.
//  - Anything else: sampled at the P2 Lagrange nodes of Th (vertices and edge midpoints),
//    P2 recovery (order 3 for degree 2, order 2 for degree 1).
#include <cmath>
#include <ctime>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "ff++.hpp"

#include "anisometric/mesh.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/regularisation.hpp"

using namespace Fem2D;

namespace {

namespace am = anisometric;

constexpr double kDefaultAlphaLpP2 = 1000;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

class AnisoMetric : public E_F0mps {
 public:
  static basicAC_F0::name_and_type name_param[];
  typedef KN_<double> Result;
  static const int n_name_param = 10;
  enum Param { kDegree, kNorm, kP, kAlpha, kTarget, kHmin, kHmax, kDerivatives, kGrading, kLipschitz };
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
  double arg(int i, Stack s, double a) const { return nargs[i] ? GetAny<double>((*nargs[i])(s)) : a; }
  long arg(int i, Stack s, long a) const { return nargs[i] ? GetAny<long>((*nargs[i])(s)) : a; }
  std::string arg(int i, Stack s, const std::string& a) const {
    return nargs[i] ? *GetAny<string*>((*nargs[i])(s)) : a;
  }
  KN<double>* arg(int i, Stack s, KN<double>* a) const {
    return nargs[i] ? GetAny<KN<double>*>((*nargs[i])(s)) : a;
  }
  AnyType compute(Stack stack) const;
};

basicAC_F0::name_and_type AnisoMetric::name_param[AnisoMetric::n_name_param] = {
    {"degree", &typeid(long)},   {"norm", &typeid(string*)},  {"p", &typeid(double)},
    {"alpha", &typeid(double)},  {"target", &typeid(double)}, {"hmin", &typeid(double)},
    {"hmax", &typeid(double)},   {"derivatives", &typeid(KN<double>*)},
    {"grading", &typeid(double)}, {"lipschitz", &typeid(double)}};

// Where the values of u come from (see the file comment).
enum class Data { Sampled, P1Dofs, P2Dofs };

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

AnyType AnisoMetric::compute(Stack stack) const {
  const Mesh* pTh = GetAny<pmesh>((*expTh)(stack));
  if (!pTh) ExecError("anisoMetric: the mesh is empty");
  const Mesh& Th = *pTh;
  const int nv = Th.nv;

  // ---- options ----
  const long degree = arg(kDegree, stack, 1L);
  if (degree != 1 && degree != 2)
    ExecError("anisoMetric: degree must be 1 (P1) or 2 (P2), got " + num(degree));
  const std::string norm_name = arg(kNorm, stack, std::string("L2"));
  double p_fixed = NAN;
  am::MetricOptions options;
  try {
    options.spec.norm = am::parse_norm(norm_name, &p_fixed);
  } catch (const std::exception&) {
    ExecError("anisoMetric: unknown norm \"" + norm_name + "\" (use \"L2\", \"H1\", \"Lp\" or \"W1p\")");
  }
  if (nargs[kP]) {
    const double p = arg(kP, stack, 2.0);
    if (std::isfinite(p_fixed) && p != p_fixed)
      ExecError("anisoMetric: norm=\"" + norm_name + "\" means p=2; use norm=\"Lp\" or \"W1p\" for p=" +
                num(p));
    if (!(p >= 1)) ExecError("anisoMetric: p must be >= 1 (or 1e300 for infinity), got " + num(p));
    options.spec.p = p >= 1e300 ? std::numeric_limits<double>::infinity() : p;
  } else {
    options.spec.p = std::isfinite(p_fixed) ? p_fixed : 2.0;
  }
  options.spec.degree = static_cast<int>(degree);
  // The raw L^p-P2 shape (Proposition propEllipseMax) has no bounded optimum when disc(pi) = 0
  // (x^3, x^2 y: every cubic polynomial f with a double root); the default is then the
  // well-posed diameter-constrained family h_{pi,alpha} (Proposition family3) with a limit
  // far beyond what meshes realise. alpha=0 asks for the raw form explicitly.
  const double default_alpha = (degree == 2 && options.spec.norm == am::Norm::Lp) ? kDefaultAlphaLpP2 : 0.0;
  options.spec.alpha = arg(kAlpha, stack, default_alpha);
  if (!(options.spec.alpha == 0 || options.spec.alpha >= 1))
    ExecError("anisoMetric: alpha must be 0 (no anisotropy limit) or >= 1, got " +
              num(options.spec.alpha));
  options.target_triangles = arg(kTarget, stack, 1000.0);
  if (!(options.target_triangles > 0 && std::isfinite(options.target_triangles)))
    ExecError("anisoMetric: target (number of triangles) must be > 0, got " +
              num(options.target_triangles));

  // ---- the mesh ----
  std::clock_t clk = std::clock();
  std::ostringstream stages;  // CPU seconds per stage, printed with verbosity > 2
  auto stage = [&](const char* name) {
    const std::clock_t now = std::clock();
    stages << ' ' << name << ' ' << static_cast<double>(now - clk) / CLOCKS_PER_SEC;
    clk = now;
  };
  am::TriangleMesh mesh;
  mesh.vertices.resize(nv);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (int i = 0; i < nv; ++i) {
    mesh.vertices[i] = {Th(i).x, Th(i).y};
    xmin = std::min(xmin, Th(i).x), xmax = std::max(xmax, Th(i).x);
    ymin = std::min(ymin, Th(i).y), ymax = std::max(ymax, Th(i).y);
  }
  mesh.triangles.resize(Th.nt);
  for (int k = 0; k < Th.nt; ++k) mesh.triangles[k] = {int(Th(k, 0)), int(Th(k, 1)), int(Th(k, 2))};
  mesh.validate();
  const double diameter = std::hypot(xmax - xmin, ymax - ymin);
  options.hmax = arg(kHmax, stack, diameter);
  options.hmin = arg(kHmin, stack, 1e-6 * diameter);
  if (!(options.hmin > 0 && options.hmin < options.hmax && std::isfinite(options.hmax)))
    ExecError("anisoMetric: need 0 < hmin < hmax, got hmin=" + num(options.hmin) +
              " hmax=" + num(options.hmax));
  options.validate();
  const am::EdgeTable edges = am::build_edges(mesh);
  const std::size_t ne = edges.edges.size();
  stage("mesh");

  // ---- the values of u at the P2 Lagrange nodes (triangle-local evaluation) ----
  const Data data = classify(stack, expfe, Th, ne);
  const bool need_edges = data != Data::P1Dofs;
  std::vector<double> vertex_values(nv, NAN), edge_values(need_edges ? ne : 0, NAN);
  {
    MeshPoint* mp = MeshPointStack(stack);
    const MeshPoint saved = *mp;
    std::vector<char> vdone(nv, 0), edone(ne, 0);
    auto eval = [&](const Triangle& K, int k, const R2& Phat) {
      mp->set(Th, K(Phat), Phat, K, K.lab);
      const double v = GetAny<double>((*expu)(stack));
      if (!std::isfinite(v)) {
        const R2 P = K(Phat);
        *mp = saved;
        ExecError("anisoMetric: u is not finite at (" + num(P.x) + ", " + num(P.y) +
                  ") in triangle " + std::to_string(k));
      }
      return v;
    };
    for (int k = 0; k < Th.nt; ++k) {
      const Triangle& K = Th[k];
      for (int j = 0; j < 3; ++j) {
        const int v = Th(k, j);
        if (!vdone[v]) vertex_values[v] = eval(K, k, TriangleHat[j]), vdone[v] = 1;
        if (need_edges) {
          const int e = edges.triangle_edges[k][j];  // edge opposite local vertex j
          if (!edone[e])
            edge_values[e] = eval(K, k, (TriangleHat[(j + 1) % 3] + TriangleHat[(j + 2) % 3]) * 0.5), edone[e] = 1;
        }
      }
    }
    *mp = saved;
  }
  stage("values");

  // ---- derivatives (core recovery) and metric (core metric field) ----
  const int order = static_cast<int>(degree) + 1;
  const am::DerivativeField derivatives =
      data == Data::P1Dofs ? am::recover_derivatives_p1(mesh, vertex_values, order)
                           : am::recover_derivatives_p2(mesh, edges, vertex_values, edge_values, order);
  stage("recovery");
  am::MetricFieldResult field = am::build_metric_field(mesh, derivatives, options);
  stage("metric");

  // Optional thesis Part III regularisation (graded / Lipschitz-size metrics), then rescaled
  // to the same target: only ever refines, so the clamps and SPD-ness are kept.
  const double grading = arg(kGrading, stack, 0.0), lipschitz = arg(kLipschitz, stack, 0.0);
  if (!(grading >= 0 && std::isfinite(grading)) || !(lipschitz >= 0 && std::isfinite(lipschitz)))
    ExecError("anisoMetric: grading and lipschitz must be >= 0 (0 = off), got grading=" + num(grading) +
              " lipschitz=" + num(lipschitz));
  if (grading > 0 || lipschitz > 0) {
    am::RegularisationOptions reg;
    reg.grading = grading;
    reg.lipschitz = lipschitz;
    reg.target_triangles = options.target_triangles;
    reg.hmin = options.hmin;
    reg.hmax = options.hmax;
    am::regularise_metric(mesh, field.metric, reg);
    field.predicted_triangles = am::predicted_triangle_count(mesh, field.metric);
    stage("regularisation");
  }

  if (KN<double>* out = arg(kDerivatives, stack, static_cast<KN<double>*>(nullptr))) {
    out->resize(static_cast<long>(derivatives.values.size()));
    for (std::size_t i = 0; i < derivatives.values.size(); ++i) (*out)[static_cast<long>(i)] = derivatives.values[i];
  }
  if (verbosity > 1)
    cout << "  -- anisoMetric: " << am::norm_name(options.spec.norm, options.spec.p) << "-P" << degree
         << ", data " << (data == Data::P1Dofs ? "P1 dofs" : data == Data::P2Dofs ? "P2 dofs" : "sampled")
         << ", target " << options.target_triangles << ", predicted " << field.predicted_triangles
         << ", scale " << field.scale << endl;

  KN<double>* pm = new KN<double>(3 * nv);
  KN<double>& m = *pm;
  for (int i = 0; i < nv; ++i) {
    const am::Sym2& h = field.metric[i];
    if (!h.finite()) {
      delete pm;
      ExecError("anisoMetric: internal error, non-finite metric at vertex " + std::to_string(i));
    }
    m[3 * i] = h.a, m[3 * i + 1] = h.b, m[3 * i + 2] = h.c;
  }
  stage("output");
  if (verbosity > 2) cout << "  -- anisoMetric CPU seconds:" << stages.str() << endl;
  Add2StackOfPtr2Free(stack, pm);
  return SetAny<KN<double>>(m);
}

void Load_Init() {
  if (verbosity > 1) cout << "\n  -- load: init AnisoMetric (anisoMetric)\n";
  Global.Add("anisoMetric", "(", new OneOperatorCode<AnisoMetric>());
}

}  // namespace

LOADFUNC(Load_Init)
