#include "anisometric/fem/solve.hpp"

#include <chrono>
#include <stdexcept>

#include "anisometric/fem/assembly.hpp"
#include "anisometric/fem/boundary_conditions.hpp"
#include "anisometric/fem/lagrange.hpp"
#include "anisometric/fem/solvers.hpp"

namespace anisometric::fem {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

SolveResult solve(const TriangleMesh& mesh, const EdgeTable& edges, const PdeProblem& problem, int degree,
                  const SolveOptions& options) {
  if (mesh.triangles.empty()) throw std::invalid_argument("fem: the mesh has no triangles");
  SolveResult result;
  auto t0 = std::chrono::steady_clock::now();
  const DofMap dofs = build_dof_map(mesh, edges, degree);
  const int qdeg = options.source_quadrature_degree >= 0 ? options.source_quadrature_degree : 2 * degree + 4;
  const std::vector<BoundaryEdge> boundary = boundary_edges(mesh, edges, problem.bc);
  const DirichletConstraints constraints = dirichlet_constraints(mesh, dofs, boundary, problem.bc);
  std::vector<double> boundary_load(dofs.num_dofs, 0.0);
  add_neumann_load(mesh, dofs, boundary, problem.bc, problem.pde.eps, qdeg, boundary_load);
  result.stats.setup_seconds = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const LinearSystem sys = assemble(mesh, dofs, problem, constraints, boundary_load, qdeg);
  result.stats.assembly_seconds = seconds_since(t0);

  SolverTimings timings;
  Eigen::VectorXd x;
  if (sys.symmetric_positive) {
    result.stats.solver = "cholmod";
    x = solve_spd_cholmod(sys.matrix, sys.rhs, &timings);
  } else {
    result.stats.solver = "umfpack";
    x = solve_umfpack(sys.matrix, sys.rhs, &timings);
  }
  result.stats.factorise_seconds = timings.analyse_seconds + timings.factorise_seconds;
  result.stats.solve_seconds = timings.solve_seconds;

  std::vector<double> coefficients(constraints.values);
  for (int d = 0; d < dofs.num_dofs; ++d)
    if (sys.free_index[d] >= 0) coefficients[d] = x[sys.free_index[d]];
  result.u = to_fe_function(dofs, coefficients);
  result.stats.num_dofs = dofs.num_dofs;
  result.stats.num_unknowns = static_cast<int>(sys.rhs.size());
  result.stats.num_nonzeros = sys.matrix.nonZeros();
  return result;
}

}  // namespace anisometric::fem
