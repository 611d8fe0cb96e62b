// VTK XML UnstructuredGrid parser (mesh_readers.hpp). Every size read from the file is checked
// against the bytes actually present before anything is allocated; zlib output is bounded by
// zlib's largest compression ratio (1032:1) and by the block sizes the header declares.
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "anisometric/adapt/io/mesh_readers.hpp"

namespace anisometric {

namespace {

[[noreturn]] void fail(const std::string& why) { throw std::runtime_error(why); }

constexpr std::size_t kMaxEntries = std::size_t{1} << 28;  // points, cells or values of one array

// ---- a minimal XML tag reader: <Name attr="value" ...> ---------------------------------
struct Tag {
  std::string_view name;
  std::map<std::string, std::string, std::less<>> attributes;
  bool self_closing = false;
  std::size_t begin = 0, end = 0;  // [begin, end) of the tag text in the file
  std::optional<std::string_view> attribute(std::string_view key) const {
    const auto it = attributes.find(key);
    if (it == attributes.end()) return std::nullopt;
    return std::string_view(it->second);
  }
};

bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-'; }

// The next tag starting at or after `from` (comments and <? ?> skipped), or nullopt.
std::optional<Tag> next_tag(std::string_view s, std::size_t from) {
  for (std::size_t p = s.find('<', from); p != std::string_view::npos; p = s.find('<', p + 1)) {
    if (s.substr(p, 4) == "<!--") {
      const std::size_t e = s.find("-->", p);
      if (e == std::string_view::npos) return std::nullopt;
      p = e;
      continue;
    }
    if (p + 1 < s.size() && s[p + 1] == '?') continue;
    Tag t;
    t.begin = p;
    std::size_t i = p + 1;
    const std::size_t name_start = i;
    if (i < s.size() && s[i] == '/') ++i;
    while (i < s.size() && name_char(s[i])) ++i;
    t.name = s.substr(name_start, i - name_start);
    for (;;) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size()) fail("an XML tag is not closed");
      if (s[i] == '>') break;
      if (s[i] == '/' && i + 1 < s.size() && s[i + 1] == '>') {
        t.self_closing = true, ++i;
        break;
      }
      const std::size_t k = i;
      while (i < s.size() && name_char(s[i])) ++i;
      if (i == k || i + 1 >= s.size() || s[i] != '=' || (s[i + 1] != '"' && s[i + 1] != '\'')) fail("malformed XML attribute");
      const char quote = s[i + 1];
      const std::size_t v = i + 2, ve = s.find(quote, v);
      if (ve == std::string_view::npos) fail("an XML attribute value is not closed");
      t.attributes.emplace(std::string(s.substr(k, i - k)), std::string(s.substr(v, ve - v)));
      i = ve + 1;
    }
    t.end = i + 1;
    return t;
  }
  return std::nullopt;
}

std::size_t to_size(std::string_view text, const char* what, std::size_t hi) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v > hi)
    fail(std::string(what) + " \"" + std::string(text.substr(0, 40)) + "\" is not an integer in [0, " + std::to_string(hi) + "]");
  return static_cast<std::size_t>(v);
}

// ---- binary payloads -------------------------------------------------------------------
struct Encoding {
  std::size_t header_bytes = 4;  // UInt32 or UInt64
  bool zlib = false;
};

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Base64 text (blanks removed) -> bytes; '=' ends a group.
std::string decode_base64(std::string_view text) {
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') {
      acc = 0, bits = 0;  // padding: the group ends (VTK may concatenate padded blocks)
      continue;
    }
    const int v = base64_value(c);
    if (v < 0) fail("invalid base64 character in a DataArray");
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

std::string strip_blanks(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s)
    if (!std::isspace(static_cast<unsigned char>(c))) out.push_back(c);
  return out;
}

std::uint64_t read_word(std::string_view bytes, std::size_t at, std::size_t size) {
  if (at + size > bytes.size() || at + size < at) fail("a DataArray header runs past the end of the data");
  std::uint64_t v = 0;
  if (size == 4) {
    std::uint32_t w;
    std::memcpy(&w, bytes.data() + at, 4);
    v = w;
  } else {
    std::memcpy(&v, bytes.data() + at, 8);
  }
  return v;
}

// A block stream as VTK writes it: [size][data], or with zlib [n][block][last][n sizes][data].
// `base64`: header and data were encoded separately (inline binary, base64 appended data).
// Returns the raw bytes, which must be exactly `expected` long.
std::string decode_payload(std::string_view source, bool base64, const Encoding& enc, std::size_t expected) {
  const std::size_t hs = enc.header_bytes;
  std::string decoded;  // base64: the whole stream decoded (header groups are padded apart)
  if (base64) {
    decoded = decode_base64(strip_blanks(source));
    source = decoded;
  }
  if (!enc.zlib) {
    const std::uint64_t size = read_word(source, 0, hs);
    if (size != expected) fail("a DataArray holds " + std::to_string(size) + " bytes, " + std::to_string(expected) + " expected");
    if (hs + size > source.size()) fail("a DataArray runs past the end of the file");
    return std::string(source.substr(hs, static_cast<std::size_t>(size)));
  }
  const std::uint64_t blocks = read_word(source, 0, hs), block = read_word(source, hs, hs);
  std::uint64_t last = read_word(source, 2 * hs, hs);
  if (blocks > source.size() / hs) fail("a compressed DataArray declares more blocks than the file holds");
  if (last == 0) last = block;
  if ((blocks > 1 && block > expected) || last > block || (blocks == 0 ? expected != 0 : (blocks - 1) * block + last != expected))
    fail("a compressed DataArray's block sizes do not match its declared size");
  // every block within the file and within zlib's reach, before anything is allocated
  std::size_t at = (3 + static_cast<std::size_t>(blocks)) * hs;
  std::vector<std::uint64_t> csize(static_cast<std::size_t>(blocks));
  for (std::uint64_t b = 0, end = at; b < blocks; ++b) {
    csize[b] = read_word(source, (3 + b) * hs, hs);
    const std::uint64_t usize = b + 1 == blocks ? last : block;
    if (end > source.size() || csize[b] > source.size() - end) fail("a compressed block runs past the end of the file");
    if (usize > 1032 * csize[b] + 64) fail("a compressed block declares more data than zlib can produce from it");
    end += csize[b];
  }
  std::string out;
  out.resize(static_cast<std::size_t>(expected));
  std::size_t written = 0;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t usize = b + 1 == blocks ? last : block;
    uLongf got = static_cast<uLongf>(usize);
    const int rc = usize == 0 ? Z_OK
                              : ::uncompress(reinterpret_cast<Bytef*>(out.data() + written), &got,
                                             reinterpret_cast<const Bytef*>(source.data() + at), static_cast<uLong>(csize[b]));
    if (rc != Z_OK || got != usize) fail("a compressed block of a DataArray is corrupted (zlib)");
    written += static_cast<std::size_t>(usize), at += static_cast<std::size_t>(csize[b]);
  }
  return out;
}

// ---- typed values ----------------------------------------------------------------------
struct ArrayInfo {
  std::string type, name, format;
  std::size_t components = 1;
  std::size_t offset = 0;
  std::string_view body;  // text between <DataArray ...> and </DataArray>
};

std::size_t type_size(const std::string& t) {
  if (t == "Int8" || t == "UInt8") return 1;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64") return 8;
  fail("DataArray type \"" + t.substr(0, 40) + "\" is not supported");
}

double value_at(const std::string& bytes, const std::string& t, std::size_t i) {
  auto get = [&](auto v) {
    std::memcpy(&v, bytes.data() + i * sizeof v, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "Int8") return get(std::int8_t{});
  if (t == "UInt8") return get(std::uint8_t{});
  if (t == "Int16") return get(std::int16_t{});
  if (t == "UInt16") return get(std::uint16_t{});
  if (t == "Int32") return get(std::int32_t{});
  if (t == "UInt32") return get(std::uint32_t{});
  if (t == "Int64") return get(std::int64_t{});
  if (t == "UInt64") return get(std::uint64_t{});
  if (t == "Float32") return get(float{});
  return get(double{});
}

struct VtuFile {
  std::string_view text;
  Encoding enc;
  std::optional<std::size_t> appended;  // first byte after '_'
  std::size_t appended_end = 0;         // base64: where </AppendedData> starts
  bool appended_base64 = false;
};

// The array's values as doubles (integers up to 2^53 exactly), `count` entries.
std::vector<double> read_values(const VtuFile& f, const ArrayInfo& a, std::size_t count) {
  if (count > kMaxEntries || a.components > 64) fail("DataArray \"" + a.name + "\" is too large");
  const std::size_t n = count * a.components, width = type_size(a.type);
  std::vector<double> v;
  if (a.format == "ascii") {
    v.reserve(std::min(n, a.body.size() / 2 + 1));
    const char *p = a.body.data(), *end = a.body.data() + a.body.size();
    while (v.size() < n) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p == end) fail("DataArray \"" + a.name + "\" has fewer values than its size");
      double x = 0;
      const auto [next, ec] = std::from_chars(p, end, x);
      if (ec != std::errc()) fail("DataArray \"" + a.name + "\" has a value that is not a number");
      v.push_back(x);
      p = next;
    }
    return v;
  }
  std::string bytes;
  if (a.format == "binary") {
    bytes = decode_payload(a.body, true, f.enc, n * width);
  } else if (a.format == "appended") {
    if (!f.appended) fail("DataArray \"" + a.name + "\" is appended but the file has no <AppendedData>");
    if (a.offset > f.text.size() - *f.appended) fail("DataArray \"" + a.name + "\" has an offset past the end of the file");
    const std::string_view from = f.text.substr(*f.appended + a.offset);
    bytes = decode_payload(f.appended_base64 ? from.substr(0, f.appended_end - std::min(f.appended_end, *f.appended + a.offset)) : from,
                           f.appended_base64, f.enc, n * width);
  } else {
    fail("DataArray format \"" + a.format.substr(0, 40) + "\" is not supported");
  }
  v.resize(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = value_at(bytes, a.type, i);
  return v;
}

ArrayInfo array_info(std::string_view s, const Tag& t) {
  ArrayInfo a;
  a.type = std::string(t.attribute("type").value_or(""));
  a.name = std::string(t.attribute("Name").value_or(""));
  a.format = std::string(t.attribute("format").value_or("ascii"));
  if (const auto c = t.attribute("NumberOfComponents")) a.components = to_size(*c, "NumberOfComponents", 64);
  if (a.components == 0) fail("DataArray \"" + a.name + "\" has 0 components");
  if (const auto o = t.attribute("offset")) a.offset = to_size(*o, "offset", std::numeric_limits<std::uint32_t>::max() * 16ull);
  if (!t.self_closing) {
    const std::size_t close = s.find("</DataArray>", t.end);
    if (close == std::string_view::npos) fail("a <DataArray> is not closed");
    a.body = s.substr(t.end, close - t.end);
  }
  return a;
}

void read_file_header(std::string_view s, VtuFile& f) {
  std::optional<Tag> t = next_tag(s, 0);
  if (!t || t->name != "VTKFile") fail("not a VTK XML file (no <VTKFile>)");
  if (t->attribute("type").value_or("") != "UnstructuredGrid") fail("not a VTK UnstructuredGrid file");
  if (t->attribute("byte_order").value_or("LittleEndian") != "LittleEndian") fail("big-endian .vtu files are not read");
  const std::string_view header = t->attribute("header_type").value_or("UInt32");
  if (header != "UInt32" && header != "UInt64") fail("header_type \"" + std::string(header.substr(0, 40)) + "\" is not supported");
  f.enc.header_bytes = header == "UInt64" ? 8 : 4;
  const std::string_view compressor = t->attribute("compressor").value_or("");
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    fail("compressor \"" + std::string(compressor.substr(0, 40)) + "\" is not supported (zlib or none)");
  f.enc.zlib = !compressor.empty();
  const std::size_t app = s.find("<AppendedData");
  if (app != std::string_view::npos) {
    const std::optional<Tag> at = next_tag(s, app);
    const std::string_view encoding = at->attribute("encoding").value_or("raw");
    if (encoding != "raw" && encoding != "base64") fail("AppendedData encoding \"" + std::string(encoding.substr(0, 40)) + "\" is not supported");
    f.appended_base64 = encoding == "base64";
    const std::size_t underscore = s.find('_', at->end);
    if (underscore == std::string_view::npos) fail("<AppendedData> has no '_' marker");
    f.appended = underscore + 1;
    f.appended_end = std::min(s.size(), s.find("</AppendedData>", underscore));
  }
}

// Turns VTK cells (connectivity, end offsets, types) into triangles (types 5 and 22).
void add_cells(RawMeshData& raw, const std::vector<double>& conn, const std::vector<double>& offsets,
               const std::vector<double>& types, std::size_t points) {
  std::size_t begin = 0;
  for (std::size_t c = 0; c < types.size(); ++c) {
    const double e = offsets[c];
    if (!(e >= static_cast<double>(begin)) || !(e <= static_cast<double>(conn.size()))) fail("the cell offsets are not increasing within the connectivity");
    const auto end = static_cast<std::size_t>(e);
    const double type = types[c];
    if (type == 5 || type == 22) {
      if (end - begin != (type == 5 ? 3u : 6u)) fail("cell " + std::to_string(c) + " has the wrong number of points for its type");
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        const double id = conn[begin + static_cast<std::size_t>(k)];
        if (!(id >= 0) || !(id < static_cast<double>(points)) || id != std::floor(id))
          fail("cell " + std::to_string(c) + " refers to point " + std::to_string(id) + " (the file has " + std::to_string(points) + ")");
        t[static_cast<std::size_t>(k)] = static_cast<int>(id);
      }
      raw.triangles.push_back(t);
    }
    begin = end;
  }
}

}  // namespace

RawMeshData parse_vtu(std::string_view s) {
  VtuFile f{s, {}, std::nullopt, false};
  read_file_header(s, f);
  const std::size_t piece_at = s.find("<Piece");
  if (piece_at == std::string_view::npos) fail("no <Piece> in the file");
  const Tag piece = *next_tag(s, piece_at);
  const std::size_t np = to_size(piece.attribute("NumberOfPoints").value_or(""), "NumberOfPoints", kMaxEntries);
  const std::size_t nc = to_size(piece.attribute("NumberOfCells").value_or(""), "NumberOfCells", kMaxEntries);
  RawMeshData raw;
  std::optional<ArrayInfo> conn_info, offsets_info, types_info;
  std::string section;  // Points, Cells, PointData, CellData, ...
  bool have_points = false;
  for (std::optional<Tag> t = next_tag(s, piece.end); t && t->name != "/Piece"; t = next_tag(s, t->end)) {
    if (t->name == "Points" || t->name == "Cells" || t->name == "PointData" || t->name == "CellData") section = t->name;
    if (t->name != "DataArray") continue;
    const ArrayInfo a = array_info(s, *t);
    if (section == "Points") {
      if (a.components != 3) fail("the points have " + std::to_string(a.components) + " components, 3 expected");
      const std::vector<double> xyz = read_values(f, a, np);
      raw.vertices.resize(np);
      for (std::size_t i = 0; i < np; ++i) raw.vertices[i] = {xyz[3 * i], xyz[3 * i + 1]};
      have_points = true;
    } else if (section == "Cells") {
      if (a.name == "types") types_info = a;
      else if (a.name == "offsets") offsets_info = a;
      else if (a.name == "connectivity") conn_info = a;
    } else if (section == "PointData" && a.components == 1 && !a.name.empty()) {
      raw.point_fields[a.name] = read_values(f, a, np);
    }
    if (t->self_closing) continue;
    t->end = static_cast<std::size_t>(a.body.data() - s.data()) + a.body.size();
  }
  if (!have_points) fail("no <Points> in the file");
  if (!types_info || !offsets_info || !conn_info) fail("the <Cells> need connectivity, offsets and types arrays");
  const std::vector<double> types = read_values(f, *types_info, nc), offsets = read_values(f, *offsets_info, nc);
  // the connectivity's length is the last end offset
  const double length = nc == 0 ? 0 : offsets.back();
  if (!(length >= 0) || !(length <= static_cast<double>(kMaxEntries))) fail("the last cell offset is out of range");
  add_cells(raw, read_values(f, *conn_info, static_cast<std::size_t>(length)), offsets, types, np);
  return raw;
}

}  // namespace anisometric
