// Optional second backend: FreeFem's standalone BAMG (`ffbamg -b background.mesh -M metric.mtr
// -o out.mesh`), as a cross-check of gmsh's copy. ffbamg remeshes the
// domain of its background mesh, so the background must be a mesh of the domain: when it is
// not (the bounding-box grid of a first pass on a non-rectangular domain), a gmsh BAMG
// remeshing with the same metric provides one.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/stopwatch.hpp"

namespace anisometric {

namespace {

#ifdef ANISOMETRIC_FFBAMG
constexpr const char* kFfbamg = ANISOMETRIC_FFBAMG;
#else
constexpr const char* kFfbamg = "";
#endif


double mesh_area(const TriangleMesh& m) {
  double a = 0;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) a += m.area(t);
  return a;
}

// ffbamg's vertex capacity (-nbv): it allocates its arrays for that many vertices up front
// (~90 bytes each: 10^7 made a 200k-triangle pass peak at 919 MB). The metric's predicted
// count N (thesis section secOptAniso4p2, N = (4/sqrt3) int sqrt(det h)) gives ~N/2 vertices
// and BAMG's meshes land within a few percent of it: 2 N + 10^5 leaves room for 4x that.
long vertex_capacity(const TriangleMesh& background, std::span<const Sym2> metric) {
  const double n = predicted_triangle_count(background, metric);
  return static_cast<long>(std::clamp(2 * n + 1e5, 1e5, 1e9));
}

// Linear interpolation of the metric entries at the vertices of `to` (brute force over a
// bucket grid would be faster; the fallback only runs on a first pass).
std::vector<Sym2> metric_at(const TriangleMesh& from, std::span<const Sym2> metric, const TriangleMesh& to) {
  std::vector<Sym2> out(to.num_vertices());
  for (std::size_t v = 0; v < to.num_vertices(); ++v) {
    const Vec2 p = to.vertices[v];
    double best = -INFINITY;
    for (std::size_t t = 0; t < from.num_triangles(); ++t) {
      const auto& tri = from.triangles[t];
      const Vec2 a = from.vertices[static_cast<std::size_t>(tri[0])], b = from.vertices[static_cast<std::size_t>(tri[1])],
                 c = from.vertices[static_cast<std::size_t>(tri[2])];
      const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
      const double l1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
      const double l2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
      const double l0 = 1 - l1 - l2;
      const double worst = std::min({l0, l1, l2});
      if (worst > best) {
        best = worst;
        const double w0 = std::max(l0, 0.0), w1 = std::max(l1, 0.0), w2 = std::max(l2, 0.0), s = w0 + w1 + w2;
        out[v] = (w0 / s) * metric[static_cast<std::size_t>(tri[0])] + (w1 / s) * metric[static_cast<std::size_t>(tri[1])] +
                 (w2 / s) * metric[static_cast<std::size_t>(tri[2])];
        if (worst >= 0) break;
      }
    }
  }
  return out;
}

TriangleMesh read_bamg_mesh(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("ffbamg: no output mesh");
  TriangleMesh m;
  std::string word;
  while (in >> word) {
    if (word == "Vertices") {
      std::size_t n = 0;
      in >> n;
      m.vertices.resize(n);
      for (auto& v : m.vertices) {
        int ref;
        in >> v.x >> v.y >> ref;
      }
    } else if (word == "Triangles") {
      std::size_t n = 0;
      in >> n;
      m.triangles.resize(n);
      for (auto& t : m.triangles) {
        int ref;
        in >> t[0] >> t[1] >> t[2] >> ref;
        for (int& i : t) --i;
      }
    }
  }
  if (!in.eof() || m.triangles.empty()) throw std::runtime_error("ffbamg: unreadable output mesh");
  m.orient();
  m.validate();
  return m;
}

class FfbamgRemesher final : public Remesher {
 public:
  explicit FfbamgRemesher(const RemeshOptions& o) : options_(o), gmsh_(make_gmsh_bamg_remesher(o)) {}
  std::string name() const override { return "ffbamg"; }

  TriangleMesh remesh(const Domain& domain, const TriangleMesh& background, std::span<const Sym2> metric) override {
    check_metric_input(background, metric);
    timings_ = {};
    auto t0 = Clock::now();
    const bool conforming = domain.kind() == Domain::Kind::Polygons &&
                            std::fabs(mesh_area(background) - domain.area()) <= 1e-6 * domain.area();
    TriangleMesh bg_storage;
    std::vector<Sym2> metric_storage;
    const TriangleMesh* bg = &background;
    std::span<const Sym2> met = metric;
    if (!conforming) {
      bg_storage = gmsh_->remesh(domain, background, metric);
      metric_storage = metric_at(background, metric, bg_storage);
      bg = &bg_storage;
      met = metric_storage;
    }
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / fmt::format("anisometric_ffbamg_{}", getpid());
    fs::create_directories(dir);
    {
      std::ofstream mesh(dir / "bg.mesh");
      mesh << "MeshVersionFormatted 0\nDimension 2\nVertices " << bg->num_vertices() << "\n";
      mesh.precision(17);
      for (Vec2 p : bg->vertices) mesh << p.x << " " << p.y << " 1\n";
      const EdgeTable e = build_edges(*bg);
      std::size_t nb = 0;
      for (auto b : e.on_boundary) nb += b;
      mesh << "Edges " << nb << "\n";
      for (std::size_t i = 0; i < e.edges.size(); ++i)
        if (e.on_boundary[i]) mesh << e.edges[i][0] + 1 << " " << e.edges[i][1] + 1 << " 1\n";
      mesh << "Triangles " << bg->num_triangles() << "\n";
      for (const auto& t : bg->triangles) mesh << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << " 0\n";
      mesh << "End\n";
      std::ofstream mtr(dir / "m.mtr");
      mtr.precision(17);
      mtr << met.size() << " 3\n";
      for (const Sym2& h : met) mtr << h.a << " " << h.b << " " << h.c << "\n";
    }
    timings_.background = since(t0);
    t0 = Clock::now();
    std::string cmd = fmt::format("'{}' -b '{}' -M '{}' -o '{}' -v 0 -nbv {}", kFfbamg, (dir / "bg.mesh").string(),
                                  (dir / "m.mtr").string(), (dir / "out.mesh").string(), vertex_capacity(*bg, met));
    cmd += fmt::format(" -ratio {}", options_.gradation >= 1.1 ? options_.gradation : 0.0);
    if (options_.hmax > 0) cmd += fmt::format(" -hmax {}", options_.hmax);
    cmd += fmt::format(" > '{}' 2>&1", (dir / "log.txt").string());
    const int status = std::system(cmd.c_str());
    timings_.generate = since(t0);
    t0 = Clock::now();
    TriangleMesh out;
    try {
      if (status != 0) throw std::runtime_error(fmt::format("ffbamg failed (status {}), see {}", status, (dir / "log.txt").string()));
      out = read_bamg_mesh(dir / "out.mesh");
    } catch (...) {
      throw;
    }
    timings_.extract = since(t0);
    std::error_code ec;
    fs::remove_all(dir, ec);
    return out;
  }

 private:
  RemeshOptions options_;
  std::unique_ptr<Remesher> gmsh_;
};

}  // namespace

bool ffbamg_available() { return kFfbamg[0] != 0 && std::filesystem::exists(kFfbamg); }

std::unique_ptr<Remesher> make_ffbamg_remesher(const RemeshOptions& options) {
  if (!ffbamg_available()) throw std::invalid_argument("the ffbamg remesher needs FreeFem's ffbamg program (not found at build time)");
  return std::make_unique<FfbamgRemesher>(options);
}

}  // namespace anisometric
