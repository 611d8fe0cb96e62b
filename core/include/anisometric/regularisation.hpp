#pragma once
// Metrics that meshers can realise (thesis Part III, chapter "Are riemannian metrics
// equivalent to simplicial meshes?"): graded metrics, log-Lipschitz in their own distance
// (eq. eqLipMult: d_x(H(z), H(z')) <= d_H(z, z')), and quasi-acute metrics, which in addition
// have a Lipschitz size tensor (eq. eqLipAdd: ||H(z)^(-1/2) - H(z')^(-1/2)|| <= |z - z'|).
// The discrete operators below enforce these bounds on the edges of a mesh carrying the
// metric at its vertices, with a strength parameter (remark remHomog: lambda^2 H in H_g iff
// d_x <= lambda d_H), and only ever refine: the output is >= the input in the Loewner order.
// Inputs: a mesh, the metric at its vertices, the strengths and an optional count to rescale to.
// Throws std::invalid_argument on a non-finite or non-SPD metric or a bad strength.
#include <span>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

struct RegularisationReport {
  int sweeps = 0;             // passes over the work list until the fixed point
  std::size_t updates = 0;    // vertex metrics that were refined
  int evaluations = 0;        // regularise_metric: its rounds (regularisations)
  bool converged = true;
};

// Grading: for every edge ij, d_x(H_i, H_j) <= grading * max(l_i, l_j), with l_i the edge's
// length in H_i. Enforced by H_j <- H_j cap exp(-2 grading l_i) H_i (the constraint
// exp(-2t) H_i <= H_j is half of d_x <= t), propagated with a work list to the fixed point.
RegularisationReport grade_metric(const TriangleMesh& mesh, const EdgeTable& edges, std::vector<Sym2>& metric,
                                  double grading, int max_sweeps = 200);

// Quasi-acute size bound: for every edge ij, ||H_i^(-1/2) - H_j^(-1/2)|| <= lipschitz |z_i - z_j|.
// Enforced by H_j <- H_j cap (H_i^(-1/2) + lipschitz |e| Id)^(-2), to the fixed point.
RegularisationReport bound_size_variation(const TriangleMesh& mesh, const EdgeTable& edges,
                                          std::vector<Sym2>& metric, double lipschitz, int max_sweeps = 200);

// The largest violation ratio of each bound over the edges (<= 1 + tol when satisfied):
// max_ij d_x(H_i, H_j) / (grading max(l_i, l_j)) and max_ij d_+(H_i, H_j) / (lipschitz |e|).
double grading_violation(const TriangleMesh& mesh, const EdgeTable& edges, std::span<const Sym2> metric,
                         double grading);
double size_variation_violation(const TriangleMesh& mesh, const EdgeTable& edges, std::span<const Sym2> metric,
                                double lipschitz);

// Isolated peaks of a metric's density sqrt(det H) on a mesh: the vertices whose density
// exceeds `ratio` times the largest density of their edge neighbours (a vertex within a few
// hundredths of its own size of a point singularity, e.g. the re-entrant corner of the
// L-shape for r^(2/3), whose |d^2 f| ~ r^(-4/3) there is far above every neighbour's). No two
// peaks share an edge (ratio >= 1). Throws std::invalid_argument on a size mismatch or ratio < 1.
std::vector<int> isolated_peaks(const EdgeTable& edges, std::span<const double> density, double ratio);

// Such a peak cannot be realised (BAMG aborts when one vertex asks for edges 6x shorter than
// all its neighbours) and dominates the predicted count (sqrt(det H) interpolated linearly over
// the vertex's star): each is scaled down to `ratio` times its neighbours' largest density
// (one sweep on the input values; no other vertex changes). Returns the number limited.
std::size_t limit_isolated_peaks(const EdgeTable& edges, std::vector<Sym2>& metric, double ratio);

struct RegularisationOptions {
  double grading = 0;    // 0: off; else the grading strength (lambda of remark remHomog)
  double lipschitz = 0;  // 0: off; else the Lipschitz constant of H^(-1/2)
  int rounds = 8;        // at most this many regularise-then-rescale rounds
  bool enabled() const { return grading > 0 || lipschitz > 0; }
};

// The count a regularised metric is brought back to (triangles > 0; 0: no rescaling), with
// its eigenvalues clamped to [1/hmax^2, 1/hmin^2].
struct RescaleTarget {
  double triangles = 0;
  double hmin = 1e-6, hmax = 1;
};

// Without a target: grade_metric then bound_size_variation (each where enabled). With one:
// rounds of regularise-then-rescale (the bounds are not scale invariant, R_L(c H) =
// c R_(L sqrt c)(H), so each rescaling breaks them again), the first rescaling the plain
// one, the next ones secant steps on the scale towards count(R(c X)) = target, until the
// count is within 1e-3 (3 rounds where plain rescaling took 5-8), then rescaled exactly:
// the result meets the target count and the bounds (up to that last factor).
// Throws std::invalid_argument on a non-finite or non-SPD input metric.
RegularisationReport regularise_metric(const TriangleMesh& mesh, std::vector<Sym2>& metric,
                                       const RegularisationOptions& options, const RescaleTarget& target = {});

}  // namespace anisometric
