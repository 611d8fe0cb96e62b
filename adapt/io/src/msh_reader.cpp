// gmsh .msh 4.1 / 2.2 ASCII parser (mesh_readers.hpp). Node and element tags go through hash
// maps, never dense arrays sized by a tag; a tag given twice must repeat the same data.
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "anisometric/adapt/io/detail/text_scanner.hpp"
#include "anisometric/adapt/io/mesh_readers.hpp"

namespace anisometric {

namespace {

using detail::Fields;
using detail::TextScanner;
using detail::to_double;
using detail::to_int;

constexpr std::int64_t kMaxTag = std::int64_t{1} << 62;
constexpr std::int64_t kMaxCount = std::int64_t{1} << 40;

struct MshContent {
  int version = 0;  // 2 or 4
  std::vector<Vec2> vertices;
  std::unordered_map<std::int64_t, int> node_index;          // node tag -> vertex
  std::unordered_map<std::int64_t, std::array<std::int64_t, 3>> triangles;  // element tag -> node tags
  std::vector<std::int64_t> triangle_order;                  // element tags in file order
  std::map<std::string, std::unordered_map<std::int64_t, double>> fields;  // by name, node tag -> value
};

void add_node(MshContent& m, std::int64_t tag, double x, double y, const TextScanner& where) {
  const auto [it, fresh] = m.node_index.try_emplace(tag, static_cast<int>(m.vertices.size()));
  if (fresh) {
    m.vertices.push_back({x, y});
    return;
  }
  const Vec2 p = m.vertices[static_cast<std::size_t>(it->second)];
  if (!(p.x == x && p.y == y)) where.fail("node " + std::to_string(tag) + " is given twice with different coordinates");
}

void add_triangle(MshContent& m, std::int64_t tag, const std::array<std::int64_t, 3>& nodes, const TextScanner& where) {
  const auto [it, fresh] = m.triangles.try_emplace(tag, nodes);
  if (fresh) m.triangle_order.push_back(tag);
  else if (it->second != nodes) where.fail("element " + std::to_string(tag) + " is given twice with different nodes");
}

void read_format(TextScanner& in, MshContent& m) {
  Fields f(in.line("the format version"), in);
  const double version = to_double(f.next("version"), in, "version");
  const std::int64_t file_type = to_int(f.next("file type"), in, "file type", 0, 1);
  if (file_type == 1) in.fail("binary .msh files are not read: save the mesh as ASCII (gmsh option Mesh.Binary = 0)");
  const int v = version >= 4.1 && version < 4.2 ? 4 : (version >= 2 && version < 3 ? 2 : 0);
  if (v == 0) in.fail("msh format version " + std::to_string(version) + " is not supported (4.1 or 2.2)");
  if (m.version != 0 && m.version != v) in.fail("the file mixes msh versions 2 and 4");
  m.version = v;
}

// One element line "tag [type ntags tags... (v2)] nodes...": a 3- or 6-node triangle keeps its corners.
void read_element_nodes(Fields& f, MshContent& m, std::int64_t tag, std::int64_t type, const TextScanner& in) {
  if (type != 2 && type != 9) return;  // not a triangle: ignored
  const int count = type == 2 ? 3 : 6;
  std::array<std::int64_t, 3> nodes{};
  for (int k = 0; k < count; ++k) {
    const std::int64_t n = to_int(f.next("element node"), in, "element node tag", 1, kMaxTag);
    if (k < 3) nodes[static_cast<std::size_t>(k)] = n;
  }
  if (!f.empty()) in.fail("element " + std::to_string(tag) + " has more nodes than its type");
  add_triangle(m, tag, nodes, in);
}

void read_nodes_v4(TextScanner& in, MshContent& m) {
  Fields h(in.line("the $Nodes header"), in);
  const std::int64_t blocks = to_int(h.next("block count"), in, "block count", 0, kMaxCount);
  for (std::int64_t b = 0; b < blocks; ++b) {
    Fields bh(in.line("a node block"), in);
    const std::int64_t dim = to_int(bh.next("entity dimension"), in, "entity dimension", 0, 3);
    (void)to_int(bh.next("entity tag"), in, "entity tag", -kMaxTag, kMaxTag);
    const std::int64_t parametric = to_int(bh.next("parametric flag"), in, "parametric flag", 0, 1);
    const std::int64_t n = to_int(bh.next("node count"), in, "node count", 0, kMaxCount);
    if (static_cast<std::uint64_t>(n) > in.remaining()) in.fail("the node count exceeds the file's size");
    std::vector<std::int64_t> tags(static_cast<std::size_t>(n));
    for (auto& t : tags) t = to_int(Fields(in.line("a node tag"), in).next("node tag"), in, "node tag", 1, kMaxTag);
    const std::int64_t extra = parametric ? dim : 0;
    for (std::int64_t t : tags) {
      Fields c(in.line("node coordinates"), in);
      const double x = to_double(c.next("x"), in, "coordinate");
      const double y = to_double(c.next("y"), in, "coordinate");
      (void)to_double(c.next("z"), in, "coordinate");
      for (std::int64_t k = 0; k < extra; ++k) (void)to_double(c.next("parametric coordinate"), in, "coordinate");
      add_node(m, t, x, y, in);
    }
  }
}

void read_elements_v4(TextScanner& in, MshContent& m) {
  Fields h(in.line("the $Elements header"), in);
  const std::int64_t blocks = to_int(h.next("block count"), in, "block count", 0, kMaxCount);
  for (std::int64_t b = 0; b < blocks; ++b) {
    Fields bh(in.line("an element block"), in);
    (void)to_int(bh.next("entity dimension"), in, "entity dimension", 0, 3);
    (void)to_int(bh.next("entity tag"), in, "entity tag", -kMaxTag, kMaxTag);
    const std::int64_t type = to_int(bh.next("element type"), in, "element type", 1, 1000);
    const std::int64_t n = to_int(bh.next("element count"), in, "element count", 0, kMaxCount);
    if (static_cast<std::uint64_t>(n) > in.remaining()) in.fail("the element count exceeds the file's size");
    for (std::int64_t e = 0; e < n; ++e) {
      Fields f(in.line("an element"), in);
      const std::int64_t tag = to_int(f.next("element tag"), in, "element tag", 1, kMaxTag);
      read_element_nodes(f, m, tag, type, in);
    }
  }
}

void read_nodes_v2(TextScanner& in, MshContent& m) {
  const std::int64_t n = to_int(Fields(in.line("the node count"), in).next("node count"), in, "node count", 0, kMaxCount);
  for (std::int64_t i = 0; i < n; ++i) {
    Fields f(in.line("a node"), in);
    const std::int64_t tag = to_int(f.next("node tag"), in, "node tag", 1, kMaxTag);
    const double x = to_double(f.next("x"), in, "coordinate");
    const double y = to_double(f.next("y"), in, "coordinate");
    (void)to_double(f.next("z"), in, "coordinate");
    add_node(m, tag, x, y, in);
  }
}

void read_elements_v2(TextScanner& in, MshContent& m) {
  const std::int64_t n =
      to_int(Fields(in.line("the element count"), in).next("element count"), in, "element count", 0, kMaxCount);
  for (std::int64_t i = 0; i < n; ++i) {
    Fields f(in.line("an element"), in);
    const std::int64_t tag = to_int(f.next("element tag"), in, "element tag", 1, kMaxTag);
    const std::int64_t type = to_int(f.next("element type"), in, "element type", 1, 1000);
    const std::int64_t ntags = to_int(f.next("tag count"), in, "tag count", 0, 100);
    for (std::int64_t k = 0; k < ntags; ++k) (void)to_int(f.next("element tag"), in, "element tag", -kMaxTag, kMaxTag);
    read_element_nodes(f, m, tag, type, in);
  }
}

// $NodeData: string tags (the name first), real tags, integer tags (step, components, count).
void read_node_data(TextScanner& in, MshContent& m) {
  auto count = [&](const char* what, std::int64_t hi) {
    return to_int(Fields(in.line(what), in).next(what), in, what, 0, hi);
  };
  const std::int64_t strings = count("string tag count", 100);
  std::string name;
  for (std::int64_t k = 0; k < strings; ++k) {
    std::string_view s = in.line("a string tag");
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
    if (k == 0) name = std::string(s);
  }
  const std::int64_t reals = count("real tag count", 100);
  for (std::int64_t k = 0; k < reals; ++k) (void)to_double(Fields(in.line("a real tag"), in).next("real tag"), in, "real tag");
  const std::int64_t ints = count("integer tag count", 100);
  if (ints < 3) in.fail("$NodeData needs 3 integer tags (step, components, count)");
  std::array<std::int64_t, 3> it{};
  for (std::int64_t k = 0; k < ints; ++k) {
    const std::int64_t v = to_int(Fields(in.line("an integer tag"), in).next("integer tag"), in, "integer tag", -kMaxTag, kMaxTag);
    if (k < 3) it[static_cast<std::size_t>(k)] = v;
  }
  const std::int64_t comps = it[1], n = it[2];
  if (comps < 1 || comps > 9) in.fail("$NodeData with " + std::to_string(comps) + " components (1 to 9)");
  if (n < 0 || static_cast<std::uint64_t>(n) > in.remaining()) in.fail("$NodeData value count out of range");
  auto& field = m.fields[name];
  for (std::int64_t i = 0; i < n; ++i) {
    Fields f(in.line("a node value"), in);
    const std::int64_t tag = to_int(f.next("node tag"), in, "node tag", 1, kMaxTag);
    const double v = to_double(f.next("value"), in, "value");
    for (std::int64_t k = 1; k < comps; ++k) (void)to_double(f.next("value"), in, "value");
    if (comps == 1) field[tag] = v;
  }
  if (comps != 1) m.fields.erase(name);
}

void expect_end(TextScanner& in, std::string_view name) {
  const std::string_view l = in.line("the end of a section");
  if (l != "$End" + std::string(name)) in.fail("expected $End" + std::string(name) + ", got '" + std::string(l.substr(0, 40)) + "'");
}

RawMeshData assemble(MshContent& m) {
  RawMeshData raw;
  raw.vertices = std::move(m.vertices);
  for (std::int64_t tag : m.triangle_order) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const auto it = m.node_index.find(m.triangles[tag][static_cast<std::size_t>(k)]);
      if (it == m.node_index.end())
        throw std::runtime_error("element " + std::to_string(tag) + " refers to node " +
                                 std::to_string(m.triangles[tag][static_cast<std::size_t>(k)]) + ", which the file does not give");
      t[static_cast<std::size_t>(k)] = it->second;
    }
    raw.triangles.push_back(t);
  }
  for (auto& [name, values] : m.fields) {
    std::vector<double> v(raw.vertices.size(), std::nan(""));
    for (const auto& [tag, value] : values)
      if (const auto it = m.node_index.find(tag); it != m.node_index.end()) v[static_cast<std::size_t>(it->second)] = value;
    raw.point_fields[name] = std::move(v);
  }
  return raw;
}

}  // namespace

RawMeshData parse_msh(std::string_view text) {
  TextScanner in(text);
  MshContent m;
  std::string_view line;
  while (in.next_line(line)) {
    if (line.empty()) continue;
    if (line.front() != '$') in.fail("expected a section ($MeshFormat, $Nodes, ...), got '" + std::string(line.substr(0, 40)) + "'");
    const std::string_view name = line.substr(1);
    if (name != "MeshFormat" && m.version == 0) in.fail("the file does not start with $MeshFormat");
    if (name == "MeshFormat") read_format(in, m);
    else if (name == "Nodes") m.version == 4 ? read_nodes_v4(in, m) : read_nodes_v2(in, m);
    else if (name == "Elements") m.version == 4 ? read_elements_v4(in, m) : read_elements_v2(in, m);
    else if (name == "NodeData") read_node_data(in, m);
    else {  // $Entities, $PhysicalNames, ...: skipped
      const std::string end = "$End" + std::string(name);
      std::string_view l;
      bool closed = false;
      while (!closed && in.next_line(l)) closed = l == end;
      if (!closed) in.fail("section $" + std::string(name.substr(0, 40)) + " is not closed");
      continue;
    }
    expect_end(in, name);
  }
  if (m.version == 0) throw std::runtime_error("not a gmsh .msh file (no $MeshFormat)");
  return assemble(m);
}

}  // namespace anisometric
