// gmsh BAMG backend: the metric becomes a 9-component NodeData
// view on a separate background model, a PostView field on the model being meshed is set
// as background mesh, and Mesh.Algorithm = 7 (BAMG) meshes the domain, boundary included.
#include <gmsh.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/remesh/gmsh_session.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/stopwatch.hpp"
#include "anisometric/adapt/remesh/isolated_call.hpp"

namespace anisometric {

namespace {


void add_domain_geometry(const Domain& domain) {
  if (domain.kind() == Domain::Kind::GeoFile) {
    gmsh::merge(domain.geo_path());
    gmsh::model::geo::synchronize();
    return;
  }
  const auto& loops = domain.loops();
  std::vector<int> curve_loop(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) {
    std::vector<int> pts, lines;
    for (Vec2 p : loops[l]) pts.push_back(gmsh::model::geo::addPoint(p.x, p.y, 0, 0));
    for (std::size_t i = 0; i < pts.size(); ++i)
      lines.push_back(gmsh::model::geo::addLine(pts[i], pts[(i + 1) % pts.size()]));
    curve_loop[l] = gmsh::model::geo::addCurveLoop(lines);
  }
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (domain.parent()[l] != -1) continue;
    std::vector<int> wires{curve_loop[l]};
    for (std::size_t h = 0; h < loops.size(); ++h)
      if (domain.parent()[h] == static_cast<int>(l)) wires.push_back(curve_loop[h]);
    gmsh::model::geo::addPlaneSurface(wires);
  }
  gmsh::model::geo::synchronize();
}

class GmshBamgRemesher final : public Remesher {
 public:
  explicit GmshBamgRemesher(const RemeshOptions& o) : options_(o) {}
  std::string name() const override { return "gmsh-bamg"; }

  // BAMG runs in a child process (isolated_call.hpp): its fatal errors abort or crash.
  TriangleMesh remesh(const Domain& domain, const TriangleMesh& background, std::span<const Sym2> metric) override {
    check_metric_input(background, metric);
    timings_ = {};
    gmsh_session::set_verbosity(options_.verbosity);
    std::string bytes;
    try {
      bytes = run_isolated("gmsh BAMG remeshing", [&] {
        RemeshTimings t;
        const TriangleMesh m = remesh_here(domain, background, metric, t);
        return serialise(m, t);
      });
    } catch (const IsolatedFailure& e) {
      throw GmshError(e.what());
    }
    TriangleMesh out = deserialise(bytes, timings_);
    if (out.triangles.empty()) throw GmshError("gmsh: remeshing produced no triangle");
    return out;
  }

 private:
  TriangleMesh remesh_here(const Domain& domain, const TriangleMesh& background, std::span<const Sym2> metric,
                           RemeshTimings& timings) const {
    TriangleMesh out;
    gmsh_session::guarded("remeshing", [&] {
      gmsh::clear();
      set_options();
      auto t0 = Clock::now();
      // background model with the metric view
      gmsh::model::add("anisometric_background");
      const int bg = gmsh::model::addDiscreteEntity(2);
      const std::size_t nv = background.num_vertices();
      std::vector<std::size_t> tags(nv);
      std::vector<double> xyz(3 * nv), data(9 * nv);
      for (std::size_t i = 0; i < nv; ++i) {
        tags[i] = i + 1;
        xyz[3 * i] = background.vertices[i].x;
        xyz[3 * i + 1] = background.vertices[i].y;
        xyz[3 * i + 2] = 0;
        const Sym2& m = metric[i];
        double* d = &data[9 * i];
        d[0] = m.a, d[1] = m.b, d[2] = 0, d[3] = m.b, d[4] = m.c, d[5] = 0, d[6] = 0, d[7] = 0, d[8] = 1;
      }
      gmsh::model::mesh::addNodes(2, bg, tags, xyz);
      std::vector<std::size_t> conn(3 * background.num_triangles());
      for (std::size_t t = 0; t < background.num_triangles(); ++t)
        for (int k = 0; k < 3; ++k) conn[3 * t + static_cast<std::size_t>(k)] = static_cast<std::size_t>(background.triangles[t][static_cast<std::size_t>(k)]) + 1;
      gmsh::model::mesh::addElementsByType(bg, 2, {}, conn);
      const int view = gmsh::view::add("anisometric_metric");
      gmsh::view::addHomogeneousModelData(view, 0, "anisometric_background", "NodeData", tags, data, 0, 9);
      // the model to mesh, with the PostView background field
      gmsh::model::add("anisometric_domain");
      add_domain_geometry(domain);
      const int field = gmsh::model::mesh::field::add("PostView");
      gmsh::model::mesh::field::setNumber(field, "ViewTag", view);
      gmsh::model::mesh::field::setAsBackgroundMesh(field);
      timings.background = since(t0);
      t0 = Clock::now();
      gmsh::model::mesh::generate(2);
      timings.generate = since(t0);
      t0 = Clock::now();
      out = extract();
      timings.extract = since(t0);
      gmsh::clear();
    });
    return out;
  }

  void set_options() const {
    // one thread: the child process must not use libgomp's pool of the parent (it would
    // wait for threads that fork did not copy); one thread is also deterministic
    gmsh::option::setNumber("General.NumThreads", 1);
    gmsh::option::setNumber("Mesh.MaxNumThreads2D", 1);
    gmsh::option::setNumber("Mesh.Algorithm", 7);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.MeshSizeMin", options_.hmin > 0 ? options_.hmin : 0);
    gmsh::option::setNumber("Mesh.MeshSizeMax", options_.hmax > 0 ? options_.hmax : 1e22);
    gmsh::option::setNumber("Mesh.SmoothRatio", options_.gradation >= 0 ? options_.gradation : 1.8);
    gmsh::option::setNumber("Mesh.Smoothing", options_.smoothing >= 0 ? options_.smoothing : 1);
    gmsh::option::setNumber("Mesh.AnisoMax", options_.aniso_max > 0 ? options_.aniso_max : 1e33);
  }

  static TriangleMesh extract() {
    std::vector<std::size_t> node_tags, elem_tags, elem_nodes;
    std::vector<double> coords, param;
    gmsh::model::mesh::getNodes(node_tags, coords, param, -1, -1, false, false);
    gmsh::model::mesh::getElementsByType(2, elem_tags, elem_nodes, -1);
    std::size_t max_tag = 0;
    for (std::size_t t : node_tags) max_tag = std::max(max_tag, t);
    std::vector<int> index(max_tag + 1, -1);
    TriangleMesh mesh;
    std::vector<Vec2> all(max_tag + 1);
    for (std::size_t i = 0; i < node_tags.size(); ++i) all[node_tags[i]] = {coords[3 * i], coords[3 * i + 1]};
    mesh.triangles.resize(elem_nodes.size() / 3);
    for (std::size_t e = 0; e < elem_nodes.size(); ++e) {
      const std::size_t tag = elem_nodes[e];
      if (tag > max_tag) throw std::string("triangle node without coordinates");
      if (index[tag] < 0) {
        index[tag] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(all[tag]);
      }
      mesh.triangles[e / 3][e % 3] = index[tag];
    }
    mesh.orient();
    return mesh;
  }

  // the child's result: counts, timings, coordinates, corner indices
  static std::string serialise(const TriangleMesh& m, const RemeshTimings& t) {
    const std::uint64_t nv = m.num_vertices(), nt = m.num_triangles();
    std::string b;
    auto put = [&b](const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); };
    put(&nv, sizeof nv), put(&nt, sizeof nt), put(&t, sizeof t);
    put(m.vertices.data(), nv * sizeof(Vec2)), put(m.triangles.data(), nt * sizeof(m.triangles[0]));
    return b;
  }
  static TriangleMesh deserialise(const std::string& b, RemeshTimings& t) {
    std::uint64_t nv = 0, nt = 0;
    const std::size_t head = sizeof nv + sizeof nt + sizeof t;
    if (b.size() >= head) {
      std::memcpy(&nv, b.data(), sizeof nv), std::memcpy(&nt, b.data() + sizeof nv, sizeof nt);
      std::memcpy(&t, b.data() + 2 * sizeof nv, sizeof t);
    }
    TriangleMesh m;
    if (b.size() < head || b.size() != head + nv * sizeof(Vec2) + nt * sizeof(m.triangles[0]))
      throw GmshError("gmsh: remeshing returned a truncated mesh");
    m.vertices.resize(nv), m.triangles.resize(nt);
    std::memcpy(m.vertices.data(), b.data() + head, nv * sizeof(Vec2));
    std::memcpy(m.triangles.data(), b.data() + head + nv * sizeof(Vec2), nt * sizeof(m.triangles[0]));
    return m;
  }

  RemeshOptions options_;
};

}  // namespace

std::unique_ptr<Remesher> make_gmsh_bamg_remesher(const RemeshOptions& options) {
  // Referencing the fix here links its object file (and so the interposed intersection) into
  // every program that remeshes with gmsh, not only into those that ask whether it is active.
  if (gmsh_fix::compiled_in() && !gmsh_fix::active())
    std::fprintf(stderr, "anisometric: warning: gmsh < 4.9 and the rotated-metric fix is not active "
                         "(link the program with -rdynamic / ENABLE_EXPORTS)\n");
  return std::make_unique<GmshBamgRemesher>(options);
}

}  // namespace anisometric
