// PDE cases as `anisometric adapt --case` entries.
#include "anisometric/adapt/loop/pde_cases.hpp"

#include <chrono>
#include <map>
#include <stdexcept>
#include <utility>

#include "anisometric/fem/lagrange.hpp"

namespace anisometric {

Domain pde_domain(const fem::PdeCase& c) { return Domain::polygons({Loop(c.domain.begin(), c.domain.end())}); }

PdeCaseSolver::PdeCaseSolver(fem::PdeCase c) : case_(std::move(c)), loop_(case_.domain.begin(), case_.domain.end()) {
  if (loop_.size() < 3) throw std::invalid_argument("PDE case '" + case_.name + "' has no domain polygon");
}

namespace {

// P2/P3 values of the solution on the sub-mesh of kept triangles, carried to the whole mesh
// (edge values re-oriented: P3 stores two per edge from edges[e][0]); nodes outside the
// domain get the exact solution.
void lift_edge_and_cell_values(const TriangleMesh& mesh, const std::vector<std::uint8_t>& keep,
                               const std::vector<int>& to_old, const EdgeTable& sub_edges, const FeFunction& sub_u,
                               const SmoothFunction& exact, FeFunction& out) {
  const int per_edge = out.degree - 1;
  std::map<std::pair<int, int>, int> sub_index;
  for (std::size_t e = 0; e < sub_edges.edges.size(); ++e)
    sub_index[{to_old[sub_edges.edges[e][0]], to_old[sub_edges.edges[e][1]]}] = static_cast<int>(e);
  const EdgeTable edges = build_edges(mesh);
  out.edge_values.resize(edges.edges.size() * static_cast<std::size_t>(per_edge));
  for (std::size_t e = 0; e < edges.edges.size(); ++e) {
    const int a = edges.edges[e][0], b = edges.edges[e][1];
    auto it = sub_index.find({a, b});
    const bool reversed = it == sub_index.end();
    if (reversed) it = sub_index.find({b, a});
    for (int k = 0; k < per_edge; ++k) {
      const std::size_t i = e * static_cast<std::size_t>(per_edge) + static_cast<std::size_t>(k);
      if (it != sub_index.end()) {
        const int j = reversed ? per_edge - 1 - k : k;
        out.edge_values[i] = sub_u.edge_values[static_cast<std::size_t>(it->second * per_edge + j)];
      } else {
        const Vec2 p = mesh.vertices[a], q = mesh.vertices[b];
        const double s = static_cast<double>(k + 1) / out.degree;
        out.edge_values[i] = exact.value(p.x + s * (q.x - p.x), p.y + s * (q.y - p.y));
      }
    }
  }
  if (out.degree != 3) return;
  out.cell_values.resize(mesh.num_triangles());
  std::size_t next = 0;  // the sub-mesh keeps the kept triangles in order
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const Vec2 c = mesh.barycentre(t);
    out.cell_values[t] = keep[t] ? sub_u.cell_values[next++] : exact.value(c.x, c.y);
  }
}

}  // namespace

FeFunction PdeCaseSolver::solve(const TriangleMesh& mesh, int degree) {
  const auto t0 = std::chrono::steady_clock::now();
  Record rec;
  rec.vertices = mesh.num_vertices();
  rec.triangles = mesh.num_triangles();
  std::vector<std::uint8_t> keep(mesh.num_triangles());
  std::size_t kept = 0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) kept += keep[t] = point_in_loop(loop_, mesh.barycentre(t));
  if (kept == mesh.num_triangles()) {
    const EdgeTable edges = build_edges(mesh);
    fem::SolveResult r = fem::solve(mesh, edges, case_.problem, degree);
    rec.u = std::move(r.u);
    rec.stats = r.stats;
  } else {
    if (kept == 0) throw std::invalid_argument("PDE case '" + case_.name + "': the mesh does not cover the domain");
    rec.whole_mesh = false;
    // sub-mesh of the kept triangles, vertex numbers new <-> old
    TriangleMesh sub;
    std::vector<int> to_new(mesh.num_vertices(), -1);
    std::vector<int> to_old;
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      if (!keep[t]) continue;
      std::array<int, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[t][k];
        if (to_new[v] < 0) {
          to_new[v] = static_cast<int>(to_old.size());
          to_old.push_back(v);
          sub.vertices.push_back(mesh.vertices[v]);
        }
        tri[k] = to_new[v];
      }
      sub.triangles.push_back(tri);
    }
    const EdgeTable sub_edges = build_edges(sub);
    fem::SolveResult r = fem::solve(sub, sub_edges, case_.problem, degree);
    rec.stats = r.stats;
    const SmoothFunction& u = *case_.exact;
    rec.u.degree = degree;
    rec.u.vertex_values.resize(mesh.num_vertices());
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      rec.u.vertex_values[v] = to_new[v] >= 0 ? r.u.vertex_values[to_new[v]] : u.value(mesh.vertices[v].x, mesh.vertices[v].y);
    if (degree >= 2) lift_edge_and_cell_values(mesh, keep, to_old, sub_edges, r.u, u, rec.u);
    for (double v : rec.u.vertex_values)
      if (!std::isfinite(v)) throw std::runtime_error("PDE case '" + case_.name + "': exact solution not finite outside the domain");
  }
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  last_ = rec;
  return std::move(rec.u);
}

SolutionErrors PdeCaseSolver::errors(const TriangleMesh& mesh, const FeFunction& uh, const QuadratureOptions& q) const {
  const EdgeTable edges = build_edges(mesh);
  const FeFunction iu = interpolate(mesh, edges, *case_.exact, uh.degree);
  const ErrorRequest requests[] = {{&uh, Norm::Lp}, {&uh, Norm::W1p}, {&iu, Norm::Lp}, {&iu, Norm::W1p}};
  const std::vector<ErrorResult> r = fe_errors(mesh, edges, requests, *case_.exact, 2, q);
  return {r[0].total, r[1].total, r[2].total, r[3].total};
}

AdaptProblem make_pde_problem(std::shared_ptr<PdeCaseSolver> solver) {
  AdaptProblem problem;
  problem.domain = pde_domain(solver->pde_case());
  problem.exact = solver->pde_case().exact;
  problem.solve = [solver](const TriangleMesh& mesh, int degree) { return solver->solve(mesh, degree); };
  return problem;
}

TestCase make_pde_test_case(std::shared_ptr<PdeCaseSolver> solver) {
  const fem::PdeCase& c = solver->pde_case();
  TestCase t;
  t.name = c.name;
  t.description = c.description;
  t.domain = [domain = c.domain] { return Domain::polygons({Loop(domain.begin(), domain.end())}); };
  t.exact = c.exact;
  t.solve = [solver](const TriangleMesh& mesh, int degree) { return solver->solve(mesh, degree); };
  t.solution_errors = [solver](const TriangleMesh& mesh, const QuadratureOptions& q) -> std::optional<SolutionErrors> {
    const auto& rec = solver->last();
    if (!rec || rec->vertices != mesh.num_vertices() || rec->triangles != mesh.num_triangles()) return std::nullopt;
    return solver->errors(mesh, rec->u, q);
  };
  return t;
}

void register_pde_test_cases(TestCaseRegistry& registry) {
  for (fem::PdeCase& c : fem::pde_cases()) registry.add(make_pde_test_case(std::make_shared<PdeCaseSolver>(std::move(c))));
}

}  // namespace anisometric
