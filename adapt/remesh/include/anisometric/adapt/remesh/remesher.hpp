#pragma once
// Metric-driven remeshing of a domain: the metric is given at the vertices of a background
// mesh that covers the domain; the result is a triangulation whose edges have length about
// 1 in the metric. Primary backend: gmsh's BAMG (Mesh.Algorithm = 7) through a PostView
// background field; optional cross-check: the standalone ffbamg.
// Inputs: the domain, a background mesh and the metric at its vertices. Throws
// std::invalid_argument for a bad metric (size, non-finite, not SPD), GmshError /
// std::runtime_error when the mesher fails.
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

struct RemeshOptions {
  double hmin = 0;        // Mesh.MeshSizeMin (0: none; the metric already carries the clamps)
  double hmax = 0;        // Mesh.MeshSizeMax (0: none)
  double gradation = -1;  // BAMG gradation (Mesh.SmoothRatio; < 1.1 disables); -1: gmsh default
  int smoothing = -1;     // Mesh.Smoothing passes; -1: gmsh default
  double aniso_max = 0;   // Mesh.AnisoMax (0: gmsh default)
  int verbosity = 0;      // gmsh's General.Verbosity
};

struct RemeshTimings {
  double background = 0;  // building the background model, view and field
  double generate = 0;    // the mesher itself
  double extract = 0;     // reading the result back
};

class Remesher {
 public:
  virtual ~Remesher() = default;
  virtual std::string name() const = 0;
  // Throws GmshError / std::runtime_error on mesher failure, std::invalid_argument on bad
  // input (metric size mismatch, non-SPD or non-finite metric).
  virtual TriangleMesh remesh(const Domain& domain, const TriangleMesh& background,
                              std::span<const Sym2> metric) = 0;
  const RemeshTimings& last_timings() const { return timings_; }

 protected:
  RemeshTimings timings_;
};

std::unique_ptr<Remesher> make_gmsh_bamg_remesher(const RemeshOptions& options = {});
// The original BAMG shipped with FreeFem (`ffbamg`); polygon domains only. Throws
// std::runtime_error if the program is not available.
std::unique_ptr<Remesher> make_ffbamg_remesher(const RemeshOptions& options = {});
bool ffbamg_available();

// Checks shared by the backends: sizes match, every metric finite and SPD.
void check_metric_input(const TriangleMesh& background, std::span<const Sym2> metric);

}  // namespace anisometric
