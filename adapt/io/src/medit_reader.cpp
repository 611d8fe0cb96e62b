// medit .mesh / .sol parser (mesh_readers.hpp): keyword sections of counted entities, as
// FreeFem++'s savemesh and savesol write them. Vertex references are 1-based.
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>

#include "anisometric/adapt/io/detail/text_scanner.hpp"
#include "anisometric/adapt/io/mesh_readers.hpp"

namespace anisometric {

namespace {

using detail::TextScanner;
using detail::to_double;
using detail::to_int;

constexpr std::int64_t kMaxCount = std::int64_t{1} << 40;

std::string lower(std::string_view s) {
  std::string out(s.substr(0, 64));
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::int64_t count_of(TextScanner& in, const char* what) {
  const std::int64_t n = to_int(in.token(what), in, what, 0, kMaxCount);
  if (static_cast<std::uint64_t>(n) > in.remaining()) in.fail(std::string(what) + " exceeds the file's size");
  return n;
}

// Tokens per entity of the sections that are skipped.
int skipped_width(const std::string& key, int dim) {
  if (key == "edges") return 3;
  if (key == "quadrilaterals" || key == "tetrahedra") return 5;
  if (key == "hexahedra") return 9;
  if (key == "corners" || key == "requiredvertices" || key == "requirededges" || key == "ridges") return 1;
  if (key == "normals" || key == "tangents") return dim;
  if (key == "normalatvertices" || key == "tangentatvertices") return 2;
  return -1;
}

}  // namespace

RawMeshData parse_medit(std::string_view mesh_text, std::string_view sol_text) {
  TextScanner in(mesh_text);
  RawMeshData raw;
  int dim = 0;
  bool seen_version = false;
  while (!in.at_end()) {
    std::string_view word;
    try {
      word = in.token("a keyword");
    } catch (const std::runtime_error&) {
      break;  // only blanks or comments left
    }
    const std::string key = lower(word);
    if (key == "end") break;
    if (key == "meshversionformatted") {
      (void)to_int(in.token("the version"), in, "version", 1, 4);
      seen_version = true;
    } else if (!seen_version) {
      in.fail("not a medit .mesh file (no MeshVersionFormatted)");
    } else if (key == "dimension") {
      dim = static_cast<int>(to_int(in.token("the dimension"), in, "dimension", 2, 3));
    } else if (dim == 0) {
      in.fail("keyword '" + key + "' before Dimension");
    } else if (key == "vertices") {
      const std::int64_t n = count_of(in, "the vertex count");
      for (std::int64_t i = 0; i < n; ++i) {
        const double x = to_double(in.token("a coordinate"), in, "coordinate");
        const double y = to_double(in.token("a coordinate"), in, "coordinate");
        if (dim == 3) (void)to_double(in.token("a coordinate"), in, "coordinate");
        (void)to_int(in.token("a reference"), in, "vertex reference", -kMaxCount, kMaxCount);
        raw.vertices.push_back({x, y});
      }
    } else if (key == "triangles") {
      const std::int64_t n = count_of(in, "the triangle count");
      const auto nv = static_cast<std::int64_t>(raw.vertices.size());
      for (std::int64_t i = 0; i < n; ++i) {
        std::array<int, 3> t{};
        for (int& v : t) v = static_cast<int>(to_int(in.token("a vertex number"), in, "triangle vertex", 1, nv) - 1);
        (void)to_int(in.token("a reference"), in, "triangle reference", -kMaxCount, kMaxCount);
        raw.triangles.push_back(t);
      }
    } else if (const int w = skipped_width(key, dim); w > 0) {
      const std::int64_t n = count_of(in, "an entity count");
      for (std::int64_t i = 0; i < n * w; ++i) (void)in.token("an entity");
    } else {
      in.fail("unsupported medit keyword '" + key + "'");
    }
  }
  if (!seen_version) throw std::runtime_error("not a medit .mesh file (no MeshVersionFormatted)");
  if (sol_text.empty()) return raw;
  // .sol: SolAtVertices n, then "types t1..": one scalar (type 1) per vertex -> field "sol"
  TextScanner sol(sol_text);
  for (;;) {
    const std::string key = lower(sol.token("SolAtVertices"));
    if (key == "meshversionformatted" || key == "dimension") {
      (void)sol.token("a number");
      continue;
    }
    if (key != "solatvertices") sol.fail("the .sol file has no SolAtVertices");
    const std::int64_t n = count_of(sol, "the value count");
    if (n != static_cast<std::int64_t>(raw.vertices.size()))
      sol.fail("the .sol file has " + std::to_string(n) + " values for " + std::to_string(raw.vertices.size()) + " vertices");
    const std::int64_t types = to_int(sol.token("the type count"), sol, "type count", 1, 1);
    (void)types;
    if (to_int(sol.token("a type"), sol, "solution type", 1, 3) != 1) sol.fail("only scalar solutions (type 1) are read");
    std::vector<double> values(static_cast<std::size_t>(n));
    for (double& v : values) v = to_double(sol.token("a value"), sol, "value");
    raw.point_fields["sol"] = std::move(values);
    return raw;
  }
}

}  // namespace anisometric
