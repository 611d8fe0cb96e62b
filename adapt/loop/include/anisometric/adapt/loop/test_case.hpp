#pragma once
// Named test cases for `anisometric adapt --case NAME`: a domain, the exact function (when
// known) and, for PDE cases, a `solve` callback that computes the discrete solution on a
// given mesh (the adaptation loop then recovers derivatives from it and measures the true
// error against `exact`).
// The PDE cases (pde_cases.hpp) register themselves through register_pde_test_cases, which
// the registry calls once.
// Inputs: a case name. Throws std::invalid_argument when a case has no name or is registered
// twice.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/smooth_function.hpp"

namespace anisometric {

// True errors of the discrete solution against the exact one (p = 2).
struct SolutionErrors {
  double l2 = 0;  // ||u - u_h||_L2
  double h1 = 0;  // |u - u_h|_H1
  // the same norms of u - I_h u (Lagrange interpolant of the same degree on the same mesh),
  // for comparison: the FE error is bounded below by the best approximation, not by these
  double interp_l2 = 0, interp_h1 = 0;
};

struct TestCase {
  std::string name;
  std::string description;
  std::function<Domain()> domain;                 // built on demand (may read files)
  std::shared_ptr<const SmoothFunction> exact;    // may be null when unknown
  // Optional: the discrete solution of degree `degree` on `mesh` (P1: vertex values; P2:
  // vertex then edge-midpoint values in build_edges(mesh) order). Empty for analytic cases.
  std::function<FeFunction(const TriangleMesh& mesh, int degree)> solve;
  // Optional (PDE cases): the true errors of the last `solve` when it was on `mesh` (same
  // vertex and triangle counts), else nullopt.
  std::function<std::optional<SolutionErrors>(const TriangleMesh& mesh, const QuadratureOptions& q)> solution_errors;
};

class TestCaseRegistry {
 public:
  void add(TestCase c);  // throws std::invalid_argument on a duplicate or empty name
  const TestCase* find(const std::string& name) const;
  const std::vector<TestCase>& all() const { return cases_; }

 private:
  std::vector<TestCase> cases_;
};

// The registry with the built-in analytic cases (and PDE cases when compiled in).
const TestCaseRegistry& test_cases();

// The thesis' reference function f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2.
std::shared_ptr<const SmoothFunction> reference_function();

void register_pde_test_cases(TestCaseRegistry& registry);  // provided by pde_cases.cpp, if built
// The gallery of analytic functions (gallery.cpp); each description ends "f = <expr> on <domain>".
void register_gallery_test_cases(TestCaseRegistry& registry);

}  // namespace anisometric
