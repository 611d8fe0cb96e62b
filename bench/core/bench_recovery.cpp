// Derivative recovery and expression evaluation: convergence orders, accuracy, throughput.
//   bench_recovery [max_cells_per_side=256]
//   bench_recovery N throughput                    the throughput table only
//   bench_recovery N once <data degree 1|2|3> <order>  one direct recovery, for instruction
//     counts: valgrind --tool=callgrind bench_recovery 100 once 1 2, then callgrind_annotate
//     --inclusive=yes and the line of recover_derivatives_p1 / _p2
//   bench_recovery N dump FILE / N compare FILE  every direct and prepared recovery (P1, P2, P3
//     data, orders 2..4) written to FILE, or compared with FILE: the largest difference per
//     case relative to the case's max |d^m f| (to check that a change of the fits' arithmetic
//     keeps their results)
#include <ctime>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <random>
#include <algorithm>
#include <string>
#include <vector>

#include "anisometric/perturbed_mesh.hpp"
#include "anisometric/expression.hpp"
#include "anisometric/jet.hpp"
#include "anisometric/recovery.hpp"

using namespace anisometric;

namespace {

// Process CPU time: the numbers stay meaningful on a loaded machine (single-threaded code).
double now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

auto smooth = [](auto x, auto y) {
  using std::cos;
  using std::exp;
  using std::sin;
  return exp(0.7 * x - 0.4 * y) * sin(1.3 * x + 2.0 * y + 0.5) + cos(1.5 * x * y);
};
auto reference = [](auto x, auto y) {
  using std::sin;
  using std::tanh;
  return tanh((2.0 * x - sin(5.0 * y)) / 0.1) + x * x * x + x * y * y;
};

struct Errors {
  double interior = 0, boundary = 0;          // max
  double rms_interior = 0, rms_boundary = 0;  // root mean square
};

// |recovered - exact| / max |exact| (max over the components at a vertex); max and rms over
// the interior and the boundary vertices.
Errors compare(const DerivativeField& rec, const DerivativeField& ex, const EdgeTable& edges) {
  double scale = 0;
  for (double v : ex.values) scale = std::fmax(scale, std::fabs(v));
  Errors e;
  std::size_t ni = 0, nb = 0;
  for (std::size_t v = 0; v < ex.size(); ++v) {
    double d = 0;
    for (int i = 0; i <= ex.order; ++i) d = std::fmax(d, std::fabs(rec.at(v)[i] - ex.at(v)[i]) / scale);
    if (edges.vertex_on_boundary[v]) {
      e.boundary = std::fmax(e.boundary, d);
      e.rms_boundary += d * d;
      ++nb;
    } else {
      e.interior = std::fmax(e.interior, d);
      e.rms_interior += d * d;
      ++ni;
    }
  }
  e.rms_interior = std::sqrt(e.rms_interior / double(std::max<std::size_t>(ni, 1)));
  e.rms_boundary = std::sqrt(e.rms_boundary / double(std::max<std::size_t>(nb, 1)));
  return e;
}

// ---- comparison: Green-formula recovery + Jacobi smoothing, the scheme of FreeFem's MetricPk
// (written here from its description, for measurement only). On each triangle the (m-1)-th
// derivatives of the P_k interpolant are constant; at an interior vertex s,
//   d^m f(s) ~ -(3 / |patch|) sum_T |T| d^(m-1) u_T (x) grad lambda_s|_T   (symmetrised),
// boundary vertices take the mean of their neighbours closer to the interior, then
// `iters` Jacobi sweeps average each vertex over its triangles.
// The Green formula on every triangle, divided by the patch areas.
void green_formula(const TriangleMesh& mesh, const EdgeTable& edges, const std::vector<double>& vv,
                   const std::vector<double>& ev, DerivativeField& d) {
  const std::size_t nv = mesh.num_vertices();
  const int order = d.order, m1 = order + 1;
  std::vector<double> area(nv, 0.0);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec2 p[3] = {mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]};
    const double a = mesh.signed_area(t);
    double g[3][2];
    for (int j = 0; j < 3; ++j) {
      const Vec2 e{p[(j + 2) % 3].x - p[(j + 1) % 3].x, p[(j + 2) % 3].y - p[(j + 1) % 3].y};
      g[j][0] = -e.y / (2 * a);
      g[j][1] = e.x / (2 * a);
    }
    double du[3] = {0, 0, 0};  // gradient (P1) or Hessian (P2) of the interpolant on T
    if (order == 2) {
      for (int j = 0; j < 3; ++j) {
        du[0] += vv[tri[j]] * g[j][0];
        du[1] += vv[tri[j]] * g[j][1];
      }
    } else {
      // P2: u = sum_j u_j l_j (2 l_j - 1) + sum_k 4 u_mid(k) l_(k+1) l_(k+2); Hessian constant
      //   = sum_j 4 u_j g_j g_j^T + sum_k 4 u_k (g_a g_b^T + g_b g_a^T)
      for (int j = 0; j < 3; ++j) {
        const double u = vv[tri[j]];
        du[0] += 4 * u * g[j][0] * g[j][0];
        du[1] += 4 * u * g[j][0] * g[j][1];
        du[2] += 4 * u * g[j][1] * g[j][1];
      }
      for (int k = 0; k < 3; ++k) {
        const double u = ev[edges.triangle_edges[t][k]];
        const int a1 = (k + 1) % 3, b1 = (k + 2) % 3;
        du[0] += 4 * u * 2 * g[a1][0] * g[b1][0];
        du[1] += 4 * u * (g[a1][0] * g[b1][1] + g[a1][1] * g[b1][0]);
        du[2] += 4 * u * 2 * g[a1][1] * g[b1][1];
      }
    }
    for (int j = 0; j < 3; ++j) {
      double* o = d.values.data() + tri[j] * m1;
      const double gx = g[j][0], gy = g[j][1];
      if (order == 2) {
        o[0] -= a * du[0] * gx;
        o[1] -= a * 0.5 * (du[0] * gy + du[1] * gx);
        o[2] -= a * du[1] * gy;
      } else {
        o[0] -= a * du[0] * gx;
        o[1] -= a * (du[0] * gy + 2 * du[1] * gx) / 3;
        o[2] -= a * (2 * du[1] * gy + du[2] * gx) / 3;
        o[3] -= a * du[2] * gy;
      }
      area[tri[j]] += a;
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < m1; ++k) d.values[v * m1 + k] *= 3 / area[v];
}

// Boundary vertices: breadth-first from the interior, the mean of the closer neighbours.
void fill_boundary(const EdgeTable& edges, std::size_t nv, DerivativeField& d) {
  const int m1 = d.order + 1;
  std::vector<std::vector<int>> nb(nv);
  for (const auto& e : edges.edges) {
    nb[e[0]].push_back(e[1]);
    nb[e[1]].push_back(e[0]);
  }
  std::vector<int> dist(nv, -1), queue;
  for (std::size_t v = 0; v < nv; ++v)
    if (!edges.vertex_on_boundary[v]) {
      dist[v] = 0;
      queue.push_back(static_cast<int>(v));
    }
  for (std::size_t i = 0; i < queue.size(); ++i)
    for (int w : nb[queue[i]])
      if (dist[w] < 0) {
        dist[w] = dist[queue[i]] + 1;
        queue.push_back(w);
      }
  for (int v : queue) {
    if (dist[v] == 0) continue;
    int count = 0;
    std::vector<double> acc(m1, 0.0);
    for (int w : nb[v])
      if (dist[w] == dist[v] - 1) {
        ++count;
        for (int k = 0; k < m1; ++k) acc[k] += d.values[w * m1 + k];
      }
    for (int k = 0; k < m1; ++k) d.values[v * m1 + k] = acc[k] / count;
  }
}

// `iters` Jacobi sweeps: each vertex the mean over its triangles' vertices.
void jacobi_smoothing(const TriangleMesh& mesh, int iters, DerivativeField& d) {
  const std::size_t nv = mesh.num_vertices();
  const int m1 = d.order + 1;
  std::vector<int> card(nv, 0);
  for (const auto& t : mesh.triangles)
    for (int k : t) card[k] += 3;
  std::vector<double> next(d.values.size());
  for (int it = 0; it < iters; ++it) {
    std::fill(next.begin(), next.end(), 0.0);
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < m1; ++k) {
        const double sum = d.values[t[0] * m1 + k] + d.values[t[1] * m1 + k] + d.values[t[2] * m1 + k];
        for (int j : t) next[j * m1 + k] += sum;
      }
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < m1; ++k) d.values[v * m1 + k] = next[v * m1 + k] / card[v];
  }
}

DerivativeField green_jacobi(const TriangleMesh& mesh, const EdgeTable& edges, const std::vector<double>& vv,
                             const std::vector<double>& ev, int order, int iters = 3) {
  DerivativeField d;
  d.order = order;
  d.values.assign(mesh.num_vertices() * static_cast<std::size_t>(order + 1), 0.0);
  green_formula(mesh, edges, vv, ev, d);
  fill_boundary(edges, mesh.num_vertices(), d);
  jacobi_smoothing(mesh, iters, d);
  return d;
}

struct Case {
  const char* name;
  bool p2;
  int order;
  int extra;  // -1: Green formula + 3 Jacobi sweeps (MetricPk-style), -2: Green formula alone
};

template <class F>
void convergence(const char* fname, F f, int max_n, bool structured = false) {
  const AnalyticFunction<F> fun(f);
  const Case cases[] = {{"P1 Hessian, quadratic fit (q=2)", false, 2, 0}, {"P1 Hessian, cubic fit (q=3, default)", false, 2, 1},
                        {"P2 Hessian, cubic fit (q=3, default)", true, 2, 1}, {"P2 d3f, cubic fit (q=3)", true, 3, 0},
                        {"P2 d3f, quartic fit (q=4, default)", true, 3, 1}, {"P1 d3f, quartic fit (q=4, default)", false, 3, 1},
                        {"P1 Hessian, Green formula + 3 Jacobi (MetricPk-style)", false, 2, -1},
                        {"P1 Hessian, Green formula, no smoothing", false, 2, -2},
                        {"P2 d3f, Green formula + 3 Jacobi (MetricPk-style)", true, 3, -1}};
  if (structured)
    std::printf("\n== convergence on [-1,1]^2, STRUCTURED meshes (structured_rectangle, uniform diagonals), f = %s\n", fname);
  else
    std::printf("\n== convergence on [-1,1]^2, perturbed unstructured meshes (amplitude 0.25 h, random diagonals), f = %s\n",
                fname);
  std::printf("   error at a vertex = max over components |rec - exact| / max over the mesh |exact|;\n"
              "   max and rms over interior (int) and boundary (bdy) vertices; ord = log2(e(h)/e(h/2)), h = 2/n\n");
  for (const Case& c : cases) {
    if (structured && !(c.extra == -1 || (c.extra == 1 && (c.p2 == (c.order == 3))))) continue;
    std::printf("-- %s\n   %5s %8s | %9s %5s %9s %5s | %9s %5s %9s %5s\n", c.name, "n", "vertices", "int max", "ord",
                "int rms", "ord", "bdy max", "ord", "bdy rms", "ord");
    Errors prev;
    for (int n = 8; n <= max_n; n *= 2) {
      const TriangleMesh mesh = structured ? structured_rectangle(-1, 1, -1, 1, n, n)
                                           : testing::perturbed_rectangle(-1, 1, -1, 1, n, n, 0.25, 1234u + n);
      const EdgeTable edges = build_edges(mesh);
      std::vector<double> vv(mesh.num_vertices()), ev(edges.edges.size());
      for (std::size_t v = 0; v < vv.size(); ++v) vv[v] = fun.value(mesh.vertices[v].x, mesh.vertices[v].y);
      for (std::size_t e = 0; e < ev.size(); ++e) {
        const Vec2 a = mesh.vertices[edges.edges[e][0]], b = mesh.vertices[edges.edges[e][1]];
        ev[e] = fun.value(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
      }
      RecoveryOptions opt;
      opt.extra_degree = std::max(c.extra, 0);
      const DerivativeField rec = c.extra < 0 ? green_jacobi(mesh, edges, vv, ev, c.order, c.extra == -1 ? 3 : 0)
                                  : c.p2      ? recover_derivatives_p2(mesh, edges, vv, ev, c.order, opt)
                                              : recover_derivatives_p1(mesh, vv, c.order, opt);
      const Errors e = compare(rec, sample_derivatives(mesh, fun, c.order), edges);
      auto rate = [n](double a, double b) { return n == 8 ? 0.0 : std::log2(a / b); };
      std::printf("   %5d %8zu | %9.2e %5.2f %9.2e %5.2f | %9.2e %5.2f %9.2e %5.2f\n", n, mesh.num_vertices(), e.interior,
                  rate(prev.interior, e.interior), e.rms_interior, rate(prev.rms_interior, e.rms_interior), e.boundary,
                  rate(prev.boundary, e.boundary), e.rms_boundary, rate(prev.rms_boundary, e.rms_boundary));
      prev = e;
    }
  }
}

// Rough data, like a P1 solution of a PDE: nodal values + noise of amplitude
// 0.1 h^2 max|d^2 f| (the size of the P1 interpolation error). No method converges then;
// this measures how much each amplifies the noise (rms over all vertices).
void noisy(int max_n) {
  const AnalyticFunction fun(smooth);
  std::printf("\n== P1 Hessian from noisy nodal values (noise 0.1 h^2 max|H|, uniform), smooth f, perturbed meshes\n");
  std::printf("   rms error / max|H| over all vertices\n   %5s %10s %10s %12s %12s %12s\n", "n", "q=2", "q=3", "q=2+2 sweeps",
              "q=3+2 sweeps", "Green+3Jac");
  for (int n = 16; n <= max_n; n *= 2) {
    const TriangleMesh mesh = testing::perturbed_rectangle(-1, 1, -1, 1, n, n, 0.25, 4321u + n);
    const EdgeTable edges = build_edges(mesh);
    const DerivativeField exact = sample_derivatives(mesh, fun, 2);
    double hmax = 0;
    for (double v : exact.values) hmax = std::fmax(hmax, std::fabs(v));
    const double h = 2.0 / n;
    std::mt19937 rng(n);
    std::vector<double> vv(mesh.num_vertices());
    for (std::size_t v = 0; v < vv.size(); ++v)
      vv[v] = fun.value(mesh.vertices[v].x, mesh.vertices[v].y) +
              0.1 * h * h * hmax * (2.0 * (rng() >> 5) / double(1u << 27) - 1.0);
    RecoveryOptions o[4];
    o[0].extra_degree = 0;
    o[2].extra_degree = 0;
    o[2].smoothing_sweeps = o[3].smoothing_sweeps = 2;
    double e[5];
    for (int k = 0; k < 4; ++k) {
      const Errors er = compare(recover_derivatives_p1(mesh, vv, 2, o[k]), exact, edges);
      e[k] = std::hypot(er.rms_interior, er.rms_boundary);
    }
    const Errors er = compare(green_jacobi(mesh, edges, vv, {}, 2), exact, edges);
    e[4] = std::hypot(er.rms_interior, er.rms_boundary);
    std::printf("   %5d %10.2e %10.2e %12.2e %12.2e %12.2e\n", n, e[0], e[1], e[2], e[3], e[4]);
  }
  std::printf("   (hypot of the interior and boundary rms)\n");
}

// The reference function on the perturbed N x N mesh: its values at the vertices and at the
// edge midpoints (the P2 nodes).
struct SampledMesh {
  TriangleMesh mesh;
  EdgeTable edges;
  std::vector<double> vv, ev;
  std::vector<double> thirds, centres;  // P3 nodes: (2a + b)/3, (a + 2b)/3 per edge, barycentres
};
SampledMesh sampled_mesh(int n) {
  const AnalyticFunction fun(reference);
  SampledMesh s;
  s.mesh = testing::perturbed_rectangle(-1, 1, -1, 1, n, n, 0.25, 77u);
  s.edges = build_edges(s.mesh);
  s.vv.resize(s.mesh.num_vertices()), s.ev.resize(s.edges.edges.size());
  for (std::size_t v = 0; v < s.vv.size(); ++v) s.vv[v] = fun.value(s.mesh.vertices[v].x, s.mesh.vertices[v].y);
  for (std::size_t e = 0; e < s.ev.size(); ++e) {
    const Vec2 a = s.mesh.vertices[s.edges.edges[e][0]], b = s.mesh.vertices[s.edges.edges[e][1]];
    s.ev[e] = fun.value(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
    for (const double t : {1.0 / 3, 2.0 / 3}) s.thirds.push_back(fun.value(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)));
  }
  for (std::size_t t = 0; t < s.mesh.num_triangles(); ++t) {
    const Vec2 c = s.mesh.barycentre(t);
    s.centres.push_back(fun.value(c.x, c.y));
  }
  return s;
}

// Every recovery of the reference data: P1, P2, P3 data, orders 2..4, direct then prepared.
std::vector<std::vector<double>> all_recoveries(const SampledMesh& s) {
  std::vector<std::vector<double>> out;
  for (int degree = 1; degree <= 3; ++degree)
    for (int order = 2; order <= 4; ++order) {
      const std::vector<double> none;
      const std::vector<double>& ev = degree == 2 ? s.ev : degree == 3 ? s.thirds : none;
      const std::vector<double>& tv = degree == 3 ? s.centres : none;
      out.push_back(degree == 1   ? recover_derivatives_p1(s.mesh, s.vv, order).values
                    : degree == 2 ? recover_derivatives_p2(s.mesh, s.edges, s.vv, ev, order).values
                                  : recover_derivatives_p3(s.mesh, s.edges, s.vv, ev, tv, order).values);
      const RecoveryOperator op = degree == 1   ? RecoveryOperator::p1(s.mesh, order)
                                  : degree == 2 ? RecoveryOperator::p2(s.mesh, s.edges, order)
                                                : RecoveryOperator::p3(s.mesh, s.edges, order);
      out.push_back(op.apply(s.vv, ev, tv).values);
    }
  return out;
}

// bench_recovery N dump|compare FILE
int dump_or_compare(int n, bool dump, const char* path) {
  const std::vector<std::vector<double>> now_fields = all_recoveries(sampled_mesh(n));
  if (dump) {
    std::ofstream out(path, std::ios::binary);
    for (const auto& f : now_fields) out.write(reinterpret_cast<const char*>(f.data()), std::streamsize(f.size() * sizeof(double)));
    return out ? 0 : 1;
  }
  std::ifstream in(path, std::ios::binary);
  double worst = 0;
  for (std::size_t c = 0; c < now_fields.size(); ++c) {
    const auto& f = now_fields[c];
    std::vector<double> ref(f.size());
    in.read(reinterpret_cast<char*>(ref.data()), std::streamsize(ref.size() * sizeof(double)));
    if (!in) return std::printf("%s: too short\n", path), 1;
    double scale = 0, diff = 0;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      scale = std::fmax(scale, std::fabs(ref[i]));
      diff = std::fmax(diff, std::fabs(f[i] - ref[i]));
      differ += f[i] != ref[i];
    }
    const int degree = int(c / 6) + 1, order = int(c % 6 / 2) + 2;
    std::printf("P%d data, order %d, %-8s: max |d - ref| / max |ref| = %.3e (%zu of %zu values differ)\n", degree, order,
                c % 2 ? "prepared" : "direct", diff / scale, differ, f.size());
    worst = std::fmax(worst, diff / scale);
  }
  std::printf("worst %.3e\n", worst);
  return 0;
}

void throughput(int n) {
  const SampledMesh sampled = sampled_mesh(n);
  const TriangleMesh& mesh = sampled.mesh;
  const EdgeTable& edges = sampled.edges;
  const std::vector<double>&vv = sampled.vv, &ev = sampled.ev;
  std::printf("\n== throughput, single thread (CPU time), %zu vertices (%dx%d perturbed mesh)\n", mesh.num_vertices(), n, n);
  auto run = [&](const char* name, auto&& job) {
    job();  // warm-up
    int reps = 0;
    const double t0 = now();
    double t1 = t0;
    do {
      job();
      ++reps;
      t1 = now();
    } while (t1 - t0 < 1.0);
    std::printf("   %-44s %12.0f vertices/s\n", name, reps * double(mesh.num_vertices()) / (t1 - t0));
  };
  RecoveryOptions q2;
  q2.extra_degree = 0;
  RecoveryReport rep;
  run("P1 Hessian, q=3 (default)", [&] { return recover_derivatives_p1(mesh, vv, 2, {}, &rep); });
  run("P1 Hessian, q=2", [&] { return recover_derivatives_p1(mesh, vv, 2, q2); });
  run("P1 d3f, q=4 (default)", [&] { return recover_derivatives_p1(mesh, vv, 3); });
  run("P2 Hessian, q=3 (default)", [&] { return recover_derivatives_p2(mesh, edges, vv, ev, 2); });
  run("P2 d3f, q=4 (default)", [&] { return recover_derivatives_p2(mesh, edges, vv, ev, 3); });
  run("P2 d3f, q=3", [&] { return recover_derivatives_p2(mesh, edges, vv, ev, 3, q2); });
  // the prepared recovery (RecoveryOperator): cold = building it, warm = applying it to data
  run("P1 Hessian, prepared: build (cold)", [&] { return RecoveryOperator::p1(mesh, 2); });
  const RecoveryOperator p1h = RecoveryOperator::p1(mesh, 2);
  run("P1 Hessian, prepared: apply (warm)", [&] { return p1h.apply(vv); });
  run("P2 d3f, prepared: build (cold)", [&] { return RecoveryOperator::p2(mesh, edges, 3); });
  const RecoveryOperator p2t = RecoveryOperator::p2(mesh, edges, 3);
  run("P2 d3f, prepared: apply (warm)", [&] { return p2t.apply(vv, ev); });
  std::printf("   prepared memory: P1 Hessian %.0f B/vertex, P2 d3f %.0f B/vertex\n",
              double(p1h.memory_bytes()) / double(mesh.num_vertices()), double(p2t.memory_bytes()) / double(mesh.num_vertices()));
  run("P1 Hessian, Green + 3 Jacobi (MetricPk-style)", [&] { return green_jacobi(mesh, edges, vv, ev, 2); });
  run("P2 d3f, Green + 3 Jacobi (MetricPk-style)", [&] { return green_jacobi(mesh, edges, vv, ev, 3); });
  const AnalyticFunction fun(reference);
  run("sample_derivatives, AnalyticFunction, order 3", [&] { return sample_derivatives(mesh, fun, 3); });
  const auto parsed = parse_expression("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2");
  run("sample_derivatives, parsed expression, ord 3", [&] { return sample_derivatives(mesh, *parsed, 3); });
  std::printf("   P1 Hessian patches by ring:");
  for (std::size_t k = 1; k < rep.rings.size(); ++k)
    if (rep.rings[k]) std::printf(" %zu-ring %zu", k, rep.rings[k]);
  std::printf("; degenerate %zu\n", rep.degenerate);
}

// One direct recovery (P1, P2 or P3 data of the reference function on the perturbed N x N mesh).
void once(int n, int data_degree, int order) {
  const SampledMesh sampled = sampled_mesh(n);
  const TriangleMesh& mesh = sampled.mesh;
  const EdgeTable& edges = sampled.edges;
  const std::vector<double>&vv = sampled.vv, &ev = sampled.ev;
  const DerivativeField d =
      data_degree == 1   ? recover_derivatives_p1(mesh, vv, order)
      : data_degree == 2 ? recover_derivatives_p2(mesh, edges, vv, ev, order)
                         : recover_derivatives_p3(mesh, edges, vv, sampled.thirds, sampled.centres, order);
  double sum = 0;
  for (double x : d.values) sum += std::fabs(x);
  std::printf("P%d data, order %d, %zu vertices: sum |d^m f| = %.15g\n", data_degree, order, mesh.num_vertices(), sum);
}

void expression_speed() {
  const auto parsed = parse_expression("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2");
  const AnalyticFunction native(reference);
  std::printf("\n== evaluations/s (CPU time) of the reference function tanh((2x - sin 5y)/0.1) + x^3 + x y^2\n");
  for (int order : {0, 2, 3}) {
    for (int which = 0; which < 2; ++which) {
      const SmoothFunction& f = which ? static_cast<const SmoothFunction&>(native) : *parsed;
      const int n = 2000000;
      double sink = 0;
      const double t0 = now();
      for (int i = 0; i < n; ++i) {
        const double x = -1 + 2.0 * (i % 1000) / 999, y = -1 + 2.0 * (i / 1000 % 1000) / 999;
        const Taylor3 t = f.taylor(x, y, order);
        sink += t.f + t.d2[0] + t.d3[3];
      }
      const double dt = now() - t0;
      std::printf("   %-28s order %d: %10.3e evaluations/s (checksum %.3g)\n", which ? "C++ AnalyticFunction" : "parsed expression",
                  order, n / dt, sink);
    }
  }
}

// Accuracy of the parsed expression's derivatives against closed forms in long double.
void expression_accuracy() {
  std::printf("\n== parsed-expression derivatives vs closed form (long double), 201x201 grid on [-1,1]^2\n");
  std::printf("   error = max over grid |d - exact| / max over grid |exact|, per derivative order\n");
  {
    const auto f = parse_expression("exp(x)*sin(y)");
    double err[4] = {0, 0, 0, 0}, sc[4] = {0, 0, 0, 0};
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 200; ++j) {
        const long double x = -1 + i / 100.0L, y = -1 + j / 100.0L;
        const Taylor3 t = f->taylor(double(x), double(y), 3);
        const long double X = double(x), Y = double(y);
        const long double e = expl(X), s = sinl(Y), c = cosl(Y);
        const long double ex[4][4] = {{e * s}, {e * s, e * c}, {e * s, e * c, -e * s}, {e * s, e * c, -e * s, -e * c}};
        const double got[4][4] = {{t.f}, {t.d1[0], t.d1[1]}, {t.d2[0], t.d2[1], t.d2[2]}, {t.d3[0], t.d3[1], t.d3[2], t.d3[3]}};
        for (int m = 0; m <= 3; ++m)
          for (int k = 0; k <= m; ++k) {
            err[m] = std::fmax(err[m], double(fabsl(got[m][k] - ex[m][k])));
            sc[m] = std::fmax(sc[m], double(fabsl(ex[m][k])));
          }
      }
    std::printf("   smooth exp(x) sin(y):    order0 %.2e  order1 %.2e  order2 %.2e  order3 %.2e\n", err[0] / sc[0],
                err[1] / sc[1], err[2] / sc[2], err[3] / sc[3]);
  }
  {
    const auto f = parse_expression("tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2");
    double err[4] = {0, 0, 0, 0}, sc[4] = {0, 0, 0, 0};
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 200; ++j) {
        const double xd = -1 + i / 100.0, yd = -1 + j / 100.0;
        const Taylor3 t = f->taylor(xd, yd, 3);
        const long double x = xd, y = yd;
        const long double u = (2 * x - sinl(5 * y)) / 0.1L, T = tanhl(u), T1 = 1 - T * T, T2 = -2 * T * T1,
                          T3 = (6 * T * T - 2) * T1;
        const long double ux = 20, uy = -50 * cosl(5 * y), uyy = 250 * sinl(5 * y), uyyy = 1250 * cosl(5 * y);
        const long double ex[4][4] = {{T + x * x * x + x * y * y},
                                      {T1 * ux + 3 * x * x + y * y, T1 * uy + 2 * x * y},
                                      {T2 * ux * ux + 6 * x, T2 * ux * uy + 2 * y, T2 * uy * uy + T1 * uyy + 2 * x},
                                      {T3 * ux * ux * ux + 6, T3 * ux * ux * uy, T3 * ux * uy * uy + T2 * ux * uyy + 2,
                                       T3 * uy * uy * uy + 3 * T2 * uy * uyy + T1 * uyyy}};
        const double got[4][4] = {{t.f}, {t.d1[0], t.d1[1]}, {t.d2[0], t.d2[1], t.d2[2]}, {t.d3[0], t.d3[1], t.d3[2], t.d3[3]}};
        for (int m = 0; m <= 3; ++m)
          for (int k = 0; k <= m; ++k) {
            err[m] = std::fmax(err[m], double(fabsl(got[m][k] - ex[m][k])));
            sc[m] = std::fmax(sc[m], double(fabsl(ex[m][k])));
          }
      }
    std::printf("   steep reference:         order0 %.2e  order1 %.2e  order2 %.2e  order3 %.2e\n", err[0] / sc[0],
                err[1] / sc[1], err[2] / sc[2], err[3] / sc[3]);
    std::printf("   (residual: the double rounding of the argument u = 20x - 10 sin 5y, amplified by tanh's steepness)\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int max_n = argc > 1 ? std::atoi(argv[1]) : 256;
  if (argc > 2 && std::string(argv[2]) == "throughput") {  // bench_recovery N throughput: that table only
    throughput(max_n);
    return 0;
  }
  if (argc > 3 && (std::string(argv[2]) == "dump" || std::string(argv[2]) == "compare"))
    return dump_or_compare(max_n, std::string(argv[2]) == "dump", argv[3]);
  if (argc > 4 && std::string(argv[2]) == "once") {
    once(max_n, std::atoi(argv[3]), std::atoi(argv[4]));
    return 0;
  }
  expression_accuracy();
  expression_speed();
  throughput(max_n);
  convergence("exp(0.7x - 0.4y) sin(1.3x + 2y + 0.5) + cos(1.5xy)", smooth, max_n);
  convergence("exp(0.7x - 0.4y) sin(1.3x + 2y + 0.5) + cos(1.5xy)", smooth, max_n, true);
  noisy(max_n);
  convergence("tanh((2x - sin 5y)/0.1) + x^3 + x y^2 (steep reference)", reference, max_n);
  return 0;
}
