// Diagnostics of FE vs interpolation errors on adapted meshes of a PDE case:
// where (inside / outside the layer) the L2 error of u_h lives.
//   bench_pde_diagnose [case] [norm L2|H1] [degree] [target] [hmax]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/loop/pde_cases.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"

using namespace anisometric;

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "interior_layer";
  const std::string norm = argc > 2 ? argv[2] : "L2";
  const int degree = argc > 3 ? std::atoi(argv[3]) : 1;
  const double target = argc > 4 ? std::atof(argv[4]) : 4000;
  const double hmax = argc > 5 ? std::atof(argv[5]) : 2;
  try {
    const fem::PdeCase pde = fem::pde_case(name);
    auto solver = std::make_shared<PdeCaseSolver>(pde);
    const AdaptProblem problem = make_pde_problem(solver);
    auto remesher = make_gmsh_bamg_remesher();
    std::printf("gmsh fix compiled %d active %d\n", gmsh_fix::compiled_in(), gmsh_fix::active());
    AdaptOptions ao;
    ao.metric.spec.norm = norm == "L2" ? Norm::Lp : Norm::W1p;
    ao.metric.spec.degree = degree;
    ao.metric.target_triangles = target;
    ao.metric.hmax = hmax;
    ao.loop.iterations = 3;
    ao.loop.compute_errors = false;
    ao.optimiser = {.swap_edges = false, .relocate_vertices = false};
    AdaptResult res = run_adaptation(problem, ao, *remesher, [&](PassResult& p) {
      const SolutionErrors e = solver->errors(p.mesh, solver->last()->u);
      std::printf("pass %d: %zu triangles  FE L2 %.4e H1 %.4e  I L2 %.4e H1 %.4e\n", p.index, p.triangles, e.l2, e.h1, e.interp_l2, e.interp_h1);
    });
    const TriangleMesh& mesh = res.passes.back().mesh;
    const EdgeTable edges = build_edges(mesh);
    const FeFunction uh = solver->solve(mesh, degree);
    const FeFunction iu = interpolate(mesh, edges, *pde.exact, degree);
    const ErrorRequest rq[] = {{&uh, Norm::Lp}, {&iu, Norm::Lp}, {&uh, Norm::W1p}, {&iu, Norm::W1p}};
    const auto r = fe_errors(mesh, edges, rq, *pde.exact, 2);
    double in[4] = {}, out[4] = {};
    std::size_t nin = 0;
    double maxlen_out = 0, area_out = 0;
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const Vec2 b = mesh.barycentre(t);
      const bool layer = std::fabs(2 * b.x - std::sin(5 * b.y)) / 0.1 < 3;
      nin += layer;
      for (int k = 0; k < 4; ++k) (layer ? in : out)[k] += r[k].per_triangle[t] * r[k].per_triangle[t];
      if (!layer) {
        area_out += mesh.area(t);
        for (int k = 0; k < 3; ++k) {
          const Vec2 p = mesh.vertices[mesh.triangles[t][k]], q = mesh.vertices[mesh.triangles[t][(k + 1) % 3]];
          maxlen_out = std::max(maxlen_out, std::hypot(p.x - q.x, p.y - q.y));
        }
      }
    }
    std::printf("%zu triangles (%zu in the layer |s|<3), longest edge outside %.3f, area outside %.3f\n", mesh.num_triangles(), nin,
                maxlen_out, area_out);
    std::printf("            total       layer      outside\n");
    const char* lab[4] = {"FE L2", "I  L2", "FE H1", "I  H1"};
    for (int k = 0; k < 4; ++k)
      std::printf("%s  %.4e  %.4e  %.4e\n", lab[k], r[k].total, std::sqrt(in[k]), std::sqrt(out[k]));
    // FE error at the vertices (nodal error) -- superconvergence check
    double nodal = 0;
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      nodal = std::max(nodal, std::fabs(uh.vertex_values[v] - pde.exact->value(mesh.vertices[v].x, mesh.vertices[v].y)));
    std::printf("max nodal error %.4e\n", nodal);
    for (int q : {2, 6, 12, 20}) {
      fem::SolveOptions so;
      so.source_quadrature_degree = q;
      const FeFunction u2 = fem::solve(mesh, edges, pde.problem, degree, so).u;
      const auto e2 = solver->errors(mesh, u2);
      std::printf("source quadrature degree %2d: FE L2 %.4e H1 %.4e\n", q, e2.l2, e2.h1);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pde_diagnose: %s\n", e.what());
    return 1;
  }
  return 0;
}
