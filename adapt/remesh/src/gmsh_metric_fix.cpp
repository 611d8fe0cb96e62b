// Symbol interposition of gmsh's `intersection(const SMetric3&, const SMetric3&)`; see
// gmsh_metric_fix.hpp and the README ("gmsh 4.8.4").
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"

#include <dlfcn.h>
#include <gmsh.h>

#include <Eigen/Dense>

#if GMSH_API_VERSION_MAJOR < 4 || (GMSH_API_VERSION_MAJOR == 4 && GMSH_API_VERSION_MINOR < 9)
#define ANISOMETRIC_GMSH_METRIC_FIX 1
#else
#define ANISOMETRIC_GMSH_METRIC_FIX 0
#endif

namespace anisometric::gmsh_fix {

namespace {
Eigen::Matrix3d full(const std::array<double, 6>& v) {
  Eigen::Matrix3d m;
  m << v[0], v[1], v[3], v[1], v[2], v[4], v[3], v[4], v[5];
  return m;
}
std::array<double, 6> packed(const Eigen::Matrix3d& m) {
  return {m(0, 0), 0.5 * (m(1, 0) + m(0, 1)), m(1, 1), 0.5 * (m(2, 0) + m(0, 2)),
          0.5 * (m(2, 1) + m(1, 2)), m(2, 2)};
}
// max(M1, M2) in the sense of quadratic forms' unit balls, with M1 SPD.
bool reduce(const Eigen::Matrix3d& m1, const Eigen::Matrix3d& m2, Eigen::Matrix3d& out) {
  Eigen::LLT<Eigen::Matrix3d> llt(m1);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix3d L = llt.matrixL();
  const Eigen::Matrix3d Linv = L.inverse();
  const Eigen::Matrix3d A = Linv * m2 * Linv.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (A + A.transpose()));
  if (es.info() != Eigen::Success) return false;
  const Eigen::Vector3d d = es.eigenvalues().cwiseMax(1.0);
  const Eigen::Matrix3d Q = es.eigenvectors();
  out = L * Q * d.asDiagonal() * Q.transpose() * L.transpose();
  return out.allFinite();
}
}  // namespace

std::array<double, 6> intersect(const std::array<double, 6>& m1, const std::array<double, 6>& m2) {
  const Eigen::Matrix3d a = full(m1), b = full(m2);
  Eigen::Matrix3d out;
  if (reduce(a, b, out) || reduce(b, a, out)) return packed(out);
  return m1;  // neither is SPD: nothing sensible to intersect
}

bool compiled_in() { return ANISOMETRIC_GMSH_METRIC_FIX != 0; }

}  // namespace anisometric::gmsh_fix

#if ANISOMETRIC_GMSH_METRIC_FIX
// gmsh's STensor3.h: `class SMetric3 { protected: double _val[6]; ... }` with a user-provided
// copy constructor (so it is returned through a hidden pointer, like this one).
class SMetric3 {
 public:
  double _val[6];
  SMetric3(const SMetric3& m) {
    for (int i = 0; i < 6; ++i) _val[i] = m._val[i];
  }
  explicit SMetric3(const std::array<double, 6>& v) {
    for (int i = 0; i < 6; ++i) _val[i] = v[i];
  }
  std::array<double, 6> values() const { return {_val[0], _val[1], _val[2], _val[3], _val[4], _val[5]}; }
};

SMetric3 intersection(const SMetric3& m1, const SMetric3& m2);
SMetric3 intersection(const SMetric3& m1, const SMetric3& m2) {
  return SMetric3(anisometric::gmsh_fix::intersect(m1.values(), m2.values()));
}

namespace anisometric::gmsh_fix {
bool active() {
  void* self = dlsym(RTLD_DEFAULT, "_Z12intersectionRK8SMetric3S1_");
  using Fn = SMetric3 (*)(const SMetric3&, const SMetric3&);
  return self == reinterpret_cast<void*>(static_cast<Fn>(&::intersection));
}
}  // namespace anisometric::gmsh_fix
#else
namespace anisometric::gmsh_fix {
bool active() { return false; }
}  // namespace anisometric::gmsh_fix
#endif
