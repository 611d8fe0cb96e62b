#include "anisometric/adapt/remesh/domain.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "anisometric/adapt/remesh/gmsh_session.hpp"

namespace anisometric {

double signed_area(const Loop& loop) {
  double s = 0;
  for (std::size_t i = 0, n = loop.size(); i < n; ++i) {
    const Vec2 p = loop[i], q = loop[(i + 1) % n];
    s += p.x * q.y - q.x * p.y;
  }
  return 0.5 * s;
}

bool point_in_loop(const Loop& loop, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, n = loop.size(), j = n - 1; i < n; j = i++) {
    const Vec2 a = loop[i], b = loop[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

namespace {

// The point of the loop's boundary nearest to p, and its distance.
std::pair<Vec2, double> closest_on_loop(const Loop& loop, Vec2 p) {
  Vec2 best = p;
  double d = INFINITY;
  for (std::size_t i = 0, n = loop.size(); i < n; ++i) {
    const Vec2 a = loop[i], b = loop[(i + 1) % n];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q{a.x + t * ex, a.y + t * ey};
    if (const double dq = std::hypot(p.x - q.x, p.y - q.y); dq < d) d = dq, best = q;
  }
  return {best, d};
}

double distance_to_loop(const Loop& loop, Vec2 p) { return closest_on_loop(loop, p).second; }

}  // namespace

bool Domain::contains(Vec2 p) const {
  const BoundingBox& b = bounds_;
  const double tol = 1e-12 * std::max(b.width(), b.height());
  if (p.x < b.x0 - tol || p.x > b.x1 + tol || p.y < b.y0 - tol || p.y > b.y1 + tol) return false;
  if (kind_ == Kind::GeoFile) return true;
  for (std::size_t l = 0; l < loops_.size(); ++l)
    if (distance_to_loop(loops_[l], p) <= tol) return true;
  for (std::size_t l = 0; l < loops_.size(); ++l) {
    if (parent_[l] != -1 || !point_in_loop(loops_[l], p)) continue;
    bool in_hole = false;
    for (std::size_t h = 0; h < loops_.size(); ++h)
      if (parent_[h] == static_cast<int>(l) && point_in_loop(loops_[h], p)) in_hole = true;
    if (!in_hole) return true;
  }
  return false;
}

Vec2 Domain::closest_point(Vec2 p) const {
  if (contains(p)) return p;
  const BoundingBox& b = bounds_;
  if (kind_ == Kind::GeoFile) return {std::clamp(p.x, b.x0, b.x1), std::clamp(p.y, b.y0, b.y1)};
  Vec2 best = p;
  double d = INFINITY;
  for (const Loop& loop : loops_)  // outside: the nearest point is on the boundary
    if (const auto [q, dq] = closest_on_loop(loop, p); dq < d) d = dq, best = q;
  return best;
}

namespace {

double cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

BoundingBox box_of(const std::vector<Loop>& loops) {
  BoundingBox b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const Loop& l : loops)
    for (Vec2 p : l) {
      b.x0 = std::min(b.x0, p.x), b.x1 = std::max(b.x1, p.x);
      b.y0 = std::min(b.y0, p.y), b.y1 = std::max(b.y1, p.y);
    }
  return b;
}

// Drop repeated points and points where the boundary goes straight on.
Loop simplify(const Loop& in, double tol) {
  Loop l;
  for (Vec2 p : in)
    if (l.empty() || std::hypot(p.x - l.back().x, p.y - l.back().y) > tol) l.push_back(p);
  while (l.size() > 1 && std::hypot(l.front().x - l.back().x, l.front().y - l.back().y) <= tol) l.pop_back();
  bool changed = true;
  while (changed && l.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < l.size() && l.size() > 3; ++i) {
      const Vec2 a = l[(i + l.size() - 1) % l.size()], b = l[i], c = l[(i + 1) % l.size()];
      const double len = std::hypot(c.x - a.x, c.y - a.y);
      if (std::fabs(cross(a, b, c)) <= 1e-12 * len * len &&
          (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) > 0) {
        l.erase(l.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
  return l;
}

// A vertex of one loop on an edge it is not an end of (a loop touching itself or another).
void check_no_touching(const std::vector<Loop>& loops, double scale) {
  for (std::size_t a = 0; a < loops.size(); ++a)
    for (std::size_t i = 0; i < loops[a].size(); ++i) {
      const Vec2 p = loops[a][i];
      for (std::size_t b = 0; b < loops.size(); ++b)
        for (std::size_t j = 0, n = loops[b].size(); j < n; ++j) {
          if (a == b && (j == i || (j + 1) % n == i)) continue;
          const Vec2 q = loops[b][j], r = loops[b][(j + 1) % n];
          const double len2 = (r.x - q.x) * (r.x - q.x) + (r.y - q.y) * (r.y - q.y);
          const double t = ((p.x - q.x) * (r.x - q.x) + (p.y - q.y) * (r.y - q.y)) / len2;
          if (t >= 0 && t <= 1 && std::fabs(cross(q, r, p)) <= 1e-12 * scale * std::sqrt(len2))
            throw std::invalid_argument(fmt::format("polygon domain: the point ({},{}) lies on the edge ({},{})-({},{}): loops "
                                                    "must not touch themselves or each other",
                                                    p.x, p.y, q.x, q.y, r.x, r.y));
        }
    }
}

// The loops after the first of a typed polygon are holes: inside the first, outside each other.
void check_holes(const std::vector<Loop>& loops, const std::string& text) {
  for (std::size_t h = 1; h < loops.size(); ++h) {
    if (loops[h].empty()) continue;
    if (!point_in_loop(loops[0], loops[h][0]))
      throw std::invalid_argument(fmt::format("domain '{}': hole {} is not inside the outer loop", text, h));
    for (std::size_t k = 1; k < loops.size(); ++k)
      if (k != h && !loops[k].empty() && point_in_loop(loops[k], loops[h][0]))
        throw std::invalid_argument(fmt::format("domain '{}': hole {} lies inside hole {}", text, h, k));
  }
}

std::vector<double> parse_numbers(const std::string& text, const std::string& context) {
  std::vector<double> v;
  std::string item;
  std::stringstream ss(text);
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size() || item.empty() || !std::isfinite(x))
      throw std::invalid_argument(fmt::format("domain '{}': '{}' is not a number", context, item));
    v.push_back(x);
  }
  return v;
}

}  // namespace

Domain Domain::rectangle(double x0, double x1, double y0, double y1) {
  if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1)))
    throw std::invalid_argument("rectangle domain: coordinates must be finite");
  if (!(x0 < x1) || !(y0 < y1))
    throw std::invalid_argument(fmt::format(
        "rectangle domain [{},{}]x[{},{}] is empty or inverted (need x0 < x1 and y0 < y1)", x0, x1, y0, y1));
  Domain d = polygons({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}});
  d.description_ = fmt::format("rectangle [{},{}]x[{},{}]", x0, x1, y0, y1);
  return d;
}

Domain Domain::l_shape() {
  Domain d = polygons({{{-1, -1}, {1, -1}, {1, 0}, {0, 0}, {0, 1}, {-1, 1}}});
  d.description_ = "L-shape [-1,1]^2 \\ (0,1]^2";
  return d;
}

Domain Domain::polygons(std::vector<Loop> loops) {
  if (loops.empty()) throw std::invalid_argument("polygon domain: no loop given");
  const BoundingBox box = box_of(loops);
  const double scale = std::max(box.width(), box.height());
  if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("polygon domain is empty");
  for (Loop& l : loops) {
    l = simplify(l, 1e-12 * scale);
    if (l.size() < 3) throw std::invalid_argument("polygon domain: a loop needs at least 3 distinct points");
    if (std::fabs(signed_area(l)) <= 1e-14 * scale * scale)
      throw std::invalid_argument("polygon domain: a loop has zero area");
  }
  // no two edges cross (within and between loops)
  for (std::size_t a = 0; a < loops.size(); ++a)
    for (std::size_t b = a; b < loops.size(); ++b)
      for (std::size_t i = 0; i < loops[a].size(); ++i)
        for (std::size_t j = (a == b ? i + 1 : 0); j < loops[b].size(); ++j) {
          const Vec2 p = loops[a][i], q = loops[a][(i + 1) % loops[a].size()];
          const Vec2 r = loops[b][j], s = loops[b][(j + 1) % loops[b].size()];
          if (segments_cross(p, q, r, s))
            throw std::invalid_argument(fmt::format(
                "polygon domain: edges ({},{})-({},{}) and ({},{})-({},{}) cross", p.x, p.y, q.x, q.y, r.x, r.y, s.x, s.y));
        }
  check_no_touching(loops, scale);
  // nesting depth decides outer (even) or hole (odd)
  Domain d;
  const std::size_t n = loops.size();
  std::vector<int> depth(n, 0), parent(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && point_in_loop(loops[j], loops[i][0])) {
        ++depth[i];
        const double a = std::fabs(signed_area(loops[j]));
        if (a < best) best = a, parent[i] = static_cast<int>(j);
      }
  }
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool outer = depth[i] % 2 == 0;
    if ((signed_area(loops[i]) > 0) != outer) std::reverse(loops[i].begin(), loops[i].end());
    if (outer) parent[i] = -1;
    area += signed_area(loops[i]);
  }
  d.kind_ = Kind::Polygons;
  d.loops_ = std::move(loops);
  d.parent_ = std::move(parent);
  d.bounds_ = box;
  d.area_ = area;
  d.description_ = fmt::format("polygon domain ({} loop(s), area {:.6g})", d.loops_.size(), area);
  return d;
}

Domain Domain::geo_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::invalid_argument(fmt::format("domain file '{}' does not exist", path));
  Domain d;
  d.kind_ = Kind::GeoFile;
  d.geo_path_ = path;
  gmsh_session::guarded("reading '" + path + "'", [&] {
    gmsh::model::add("anisometric_domain_probe");
    gmsh::merge(path);
    gmsh::model::geo::synchronize();
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    if (surfaces.empty()) {
      gmsh::model::remove();
      throw std::string("no surface in '" + path + "'");
    }
    double z0, z1;
    gmsh::model::getBoundingBox(-1, -1, d.bounds_.x0, d.bounds_.y0, z0, d.bounds_.x1, d.bounds_.y1, z1);
    gmsh::model::remove();
  });
  if (!(d.bounds_.width() > 0 && d.bounds_.height() > 0))
    throw std::invalid_argument(fmt::format("domain file '{}' has an empty planar extent", path));
  d.description_ = fmt::format("geometry file {}", path);
  return d;
}

Domain Domain::mesh_boundary(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("mesh boundary domain: the mesh has no triangles");
  // directed boundary edges (interior on the left for counter-clockwise triangles)
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::map<int, int> next;
  for (std::size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    auto t = mesh.triangles[ti];
    if (mesh.signed_area(ti) < 0) std::swap(t[1], t[2]);
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (count[{std::min(a, b), std::max(a, b)}] == 1) {
        if (next.count(a)) throw std::invalid_argument("mesh boundary domain: the boundary is not a set of simple loops");
        next[a] = b;
      }
    }
  }
  std::vector<Loop> loops;
  while (!next.empty()) {
    const int start = next.begin()->first;
    Loop l;
    int v = start;
    do {
      l.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
      auto it = next.find(v);
      if (it == next.end()) throw std::invalid_argument("mesh boundary domain: an open boundary chain");
      v = it->second;
      next.erase(it);
    } while (v != start);
    loops.push_back(std::move(l));
  }
  Domain d = polygons(std::move(loops));
  d.description_ = fmt::format("boundary of the input mesh ({} loop(s))", d.loops_.size());
  return d;
}

Domain Domain::parse(const std::string& text) {
  auto lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.empty()) throw std::invalid_argument("empty domain");
  if (lower == "square" || lower == "reference") return rectangle(-1, 1, -1, 1);
  if (lower == "unit") return rectangle(0, 1, 0, 1);
  if (lower == "lshape" || lower == "l-shape") return l_shape();
  for (const char* ext : {".geo", ".brep", ".step", ".stp", ".geo_unrolled"})
    if (lower.size() > std::string(ext).size() && lower.ends_with(ext)) return geo_file(text);
  if (lower.starts_with("rect:")) {
    const auto v = parse_numbers(text.substr(5), text);
    if (v.size() != 4) throw std::invalid_argument(fmt::format("domain '{}': rect needs 4 numbers x0,x1,y0,y1", text));
    return rectangle(v[0], v[1], v[2], v[3]);
  }
  if (lower.starts_with("polygon:")) {
    std::vector<Loop> loops;
    std::stringstream ls(text.substr(8));
    std::string loop_text;
    while (std::getline(ls, loop_text, '|')) {
      Loop l;
      std::stringstream ps(loop_text);
      std::string point;
      while (std::getline(ps, point, ';')) {
        const auto v = parse_numbers(point, text);
        if (v.size() != 2) throw std::invalid_argument(fmt::format("domain '{}': point '{}' needs x,y", text, point));
        l.push_back({v[0], v[1]});
      }
      loops.push_back(std::move(l));
    }
    Domain d = polygons(loops);  // first: the loops' own checks (points, crossings)
    check_holes(loops, text);
    return d;
  }
  throw std::invalid_argument(fmt::format(
      "unknown domain '{}' (expected rect:x0,x1,y0,y1, square, lshape, polygon:x,y;x,y;..., or a .geo file)", text));
}

std::string Domain::describe() const { return description_; }

}  // namespace anisometric
