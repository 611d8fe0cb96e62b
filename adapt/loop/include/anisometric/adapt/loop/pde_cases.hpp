#pragma once
// The PDE cases of fem/ (interior layer, convection-diffusion boundary layer, L-shape corner
// singularity) as `anisometric adapt --case NAME` entries, and the pieces
// the study command shares with them: a solver object that remembers its last solution so
// that the true errors ||u - u_h||_L2, |u - u_h|_H1 are measured on the mesh of each pass
// without solving twice.
// Inputs: a PDE case of fem/cases.hpp, meshes to solve on. Throws std::invalid_argument for an
// unknown case or degree, std::runtime_error when a solve fails.
#include <memory>
#include <optional>
#include <string>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/fem/cases.hpp"
#include "anisometric/fem/solve.hpp"
#include "anisometric/interpolation_error.hpp"

namespace anisometric {

// The case's domain polygon as an adapt Domain.
Domain pde_domain(const fem::PdeCase& c);

class PdeCaseSolver {
 public:
  explicit PdeCaseSolver(fem::PdeCase c);

  // The discrete solution of degree 1 or 2 on `mesh`. A mesh that is not a mesh of the
  // domain (the adaptation loop's first background grid covers the bounding box) is solved
  // on its triangles whose barycentre lies in the domain; the nodes outside get the exact
  // solution's values (finite, and only used to seed the first metric).
  FeFunction solve(const TriangleMesh& mesh, int degree);

  struct Record {
    std::size_t vertices = 0, triangles = 0;  // of the mesh solved on
    bool whole_mesh = true;                   // false when triangles outside the domain were dropped
    FeFunction u;
    fem::SolveStats stats;
    double seconds = 0;                       // whole solve() call
  };
  // The last solution, if any.
  const std::optional<Record>& last() const { return last_; }

  // True errors of a solution on `mesh` (p = 2), and the interpolation errors.
  SolutionErrors errors(const TriangleMesh& mesh, const FeFunction& uh, const QuadratureOptions& q = {}) const;

  const fem::PdeCase& pde_case() const { return case_; }

 private:
  fem::PdeCase case_;
  Loop loop_;
  std::optional<Record> last_;
};

// The adaptation problem of the solver's case: its domain, exact solution and `solver` as the
// solve callback (shared, so the caller can read last()).
AdaptProblem make_pde_problem(std::shared_ptr<PdeCaseSolver> solver);

// A TestCase whose solve callback runs `solver` (shared, so the caller can read last()).
TestCase make_pde_test_case(std::shared_ptr<PdeCaseSolver> solver);

}  // namespace anisometric
