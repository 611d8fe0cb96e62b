#pragma once
// Work-around for the rotated-metric bug of gmsh < 4.9 (gmsh 4.8.4 is Debian 12's): in those
// builds SMetric3::eig() returns transposed eigenvectors, so gmsh's exported
// `intersection(const SMetric3&, const SMetric3&)`, applied by BGM_MeshMetric to every
// background metric, scrambles any metric whose axes are not at 0, 45 or 90 degrees.
// gmsh_metric_fix.cpp defines a correct function with the same signature; linked into an
// executable built with -rdynamic (ENABLE_EXPORTS) it interposes libgmsh's copy.
// Inputs: none (a link-time fix). Throws nothing.
#include <array>

namespace anisometric::gmsh_fix {

// True when this gmsh version needs the fix (GMSH_API_VERSION < 4.9) and it is compiled in.
bool compiled_in();
// True when libgmsh's calls actually reach our definition (dynamic lookup of the symbol
// returns our function): the executable was linked with -rdynamic.
bool active();

// The corrected intersection of two symmetric 3x3 metrics (lower-triangular storage
// 00 10 11 20 21 22): simultaneous reduction M1 = L L^T, eigenvalues of L^-1 M2 L^-T
// replaced by max(lambda, 1), mapped back. Exposed for tests.
std::array<double, 6> intersect(const std::array<double, 6>& m1, const std::array<double, 6>& m2);

}  // namespace anisometric::gmsh_fix
