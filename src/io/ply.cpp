// PLY reader: the header becomes a list of typed elements, then one template walks the data
// through an ASCII or a binary cursor, so both encodings share every check.
#include "io/ply.h"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include "core/error.h"
#include "io/gzip.h"
#include "io/scene_json.h"

namespace tray {
namespace {

constexpr size_t kMaxFileBytes = size_t(4) << 30;
constexpr uint64_t kMaxVertices = uint64_t(1) << 31;  // indices are uint32; stay well inside
constexpr uint64_t kMaxIndices = uint64_t(1) << 31;
constexpr int64_t kMaxFaceVertices = 1000000;
constexpr long kMaxHeaderLines = 10000;
// A header line is split into words; a longer line would cost memory out of proportion.
constexpr size_t kMaxHeaderLineBytes = size_t(1) << 20;

enum class Type : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };
constexpr size_t kTypeSize[] = {1, 1, 2, 2, 4, 4, 4, 8};
constexpr int64_t kTypeMin[] = {INT8_MIN, 0, INT16_MIN, 0, INT32_MIN, 0, 0, 0};
constexpr int64_t kTypeMax[] = {INT8_MAX, UINT8_MAX, INT16_MAX, UINT16_MAX, INT32_MAX, UINT32_MAX, 0, 0};
constexpr const char* kTypeName[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double"};
size_t size_of(Type t) { return kTypeSize[int(t)]; }
bool is_integer(Type t) { return t < Type::f32; }

bool type_named(std::string_view s, Type& out) {
  static constexpr std::pair<std::string_view, Type> names[] = {
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
  for (auto [name, type] : names)
    if (s == name) { out = type; return true; }
  return false;
}

// What a property means to us; everything else is read over.
enum class Role : uint8_t { x, y, z, nx, ny, nz, u, v, skip, face_indices };

struct Property {
  std::string name;
  Type type = Type::f32;        // the value type, or the item type of a list
  Type count_type = Type::u8;   // lists only
  bool is_list = false;
  Role role = Role::skip;
  long line = 0;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  long line = 0;
  std::vector<Property> props;
};

enum class Format { ascii, binary_le, binary_be };

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  size_t data_begin = 0;
  long data_line = 0;  // the line of the first data byte (ASCII)
};

[[noreturn]] void fail_at_line(const std::string& file, long line, const std::string& msg) {
  throw InputError(located(file, line, msg));
}

std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

Header parse_header(std::string_view bytes, const std::string& file) {
  Header h;
  size_t pos = 0;
  long line = 0;
  auto next_line = [&](std::string_view& out) {
    if (pos >= bytes.size()) return false;
    size_t nl = bytes.find('\n', pos);
    size_t stop = nl == std::string_view::npos ? bytes.size() : nl;
    out = bytes.substr(pos, stop - pos);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    pos = nl == std::string_view::npos ? bytes.size() : nl + 1;
    ++line;
    if (out.size() > kMaxHeaderLineBytes) fail_at_line(file, line, fmt::format("the header line is longer than {} bytes", kMaxHeaderLineBytes));
    return true;
  };
  std::string_view text;
  if (!next_line(text) || words_of(text) != std::vector<std::string_view>{"ply"}) fail_at_line(file, 1, "not a PLY file: the first line must be 'ply'");
  bool have_format = false;
  for (;;) {
    if (!next_line(text)) fail_at_line(file, line, "the file ends before 'end_header'");
    // Bounds the quadratic duplicate checks below on a hostile header.
    if (line > kMaxHeaderLines) fail_at_line(file, line, fmt::format("the header is longer than {} lines", kMaxHeaderLines));
    std::vector<std::string_view> w = words_of(text);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header" && w.size() == 1) break;
    if (w[0] == "format") {
      if (w.size() != 3) fail_at_line(file, line, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (w[1] == "ascii") h.format = Format::ascii;
      else if (w[1] == "binary_little_endian") h.format = Format::binary_le;
      else if (w[1] == "binary_big_endian") h.format = Format::binary_be;
      else fail_at_line(file, line, fmt::format("unknown format '{}'", w[1]));
      if (w[2] != "1.0" && w[2] != "1") fail_at_line(file, line, fmt::format("unsupported PLY version '{}' (only 1.0 is known)", w[2]));
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) fail_at_line(file, line, "expected 'element <name> <count>'");
      for (const Element& e : h.elements)
        if (e.name == w[1]) fail_at_line(file, line, fmt::format("element '{}' is declared twice", w[1]));
      Element e{std::string(w[1]), 0, line, {}};
      if (w[2].starts_with('-')) fail_at_line(file, line, fmt::format("element '{}' has a negative count {}", w[1], w[2]));
      auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec == std::errc::result_out_of_range) fail_at_line(file, line, fmt::format("element count {} is too large", w[2]));
      if (ec != std::errc() || end != w[2].data() + w[2].size())
        fail_at_line(file, line, fmt::format("'{}' is not an element count", w[2]));
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) fail_at_line(file, line, "a property before any element");
      Property p;
      p.line = line;
      bool ok;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) fail_at_line(file, line, "expected 'property list <count type> <item type> <name>'");
        ok = type_named(w[2], p.count_type) && type_named(w[3], p.type);
        if (ok && !is_integer(p.count_type)) fail_at_line(file, line, fmt::format("a list count cannot have type '{}'", w[2]));
        p.is_list = true;
        p.name = w[4];
      } else {
        if (w.size() != 3) fail_at_line(file, line, "expected 'property <type> <name>'");
        ok = type_named(w[1], p.type);
        p.name = w[2];
      }
      if (!ok) fail_at_line(file, line, fmt::format("unknown property type in '{}'", text));
      for (const Property& q : h.elements.back().props)
        if (q.name == p.name) fail_at_line(file, line, fmt::format("property '{}' is declared twice", p.name));
      h.elements.back().props.push_back(std::move(p));
    } else {
      fail_at_line(file, line, fmt::format("'{}' is not a header keyword (is 'end_header' missing?)", w[0]));
    }
  }
  if (!have_format) fail_at_line(file, line, "the header has no 'format' line");
  h.data_begin = pos;
  h.data_line = line + 1;
  return h;
}

Element* find_element(Header& h, std::string_view name) {
  for (Element& e : h.elements)
    if (e.name == name) return &e;
  return nullptr;
}

Property* find_property(Element& e, std::string_view name) {
  for (Property& p : e.props)
    if (p.name == name) return &p;
  return nullptr;
}

// Marks the properties we read and checks the header describes a triangle mesh we can hold.
void assign_roles(Header& h, const std::string& file, long end_line, bool& has_normals, bool& has_uvs) {
  Element* vertex = find_element(h, "vertex");
  if (!vertex) fail_at_line(file, end_line, "the header has no 'vertex' element");
  if (vertex->count > kMaxVertices) fail_at_line(file, vertex->line, fmt::format("{} vertices are more than the {} supported", vertex->count, kMaxVertices));
  auto scalar = [&](std::string_view name) {
    Property* p = find_property(*vertex, name);
    if (p && p->is_list) fail_at_line(file, p->line, fmt::format("vertex property '{}' must be a scalar, not a list", name));
    return p;
  };
  const char* xyz[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    Property* p = scalar(xyz[k]);
    if (!p) fail_at_line(file, vertex->line, fmt::format("element 'vertex' has no property '{}'", xyz[k]));
    p->role = Role(int(Role::x) + k);
  }
  Property* n[] = {scalar("nx"), scalar("ny"), scalar("nz")};
  has_normals = n[0] && n[1] && n[2];
  if (has_normals)
    for (int k = 0; k < 3; ++k) n[k]->role = Role(int(Role::nx) + k);
  else if (n[0] || n[1] || n[2])
    warn(file, vertex->line, "only some of nx, ny, nz are given; the normals are ignored");
  static constexpr std::pair<const char*, const char*> uv_names[] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  has_uvs = false;
  for (auto [un, vn] : uv_names) {
    Property *u = scalar(un), *v = scalar(vn);
    if (!u || !v) continue;
    u->role = Role::u;
    v->role = Role::v;
    has_uvs = true;
    break;
  }

  Element* face = find_element(h, "face");
  if (!face) fail_at_line(file, end_line, "the header has no 'face' element, so there are no triangles");
  Property* list = find_property(*face, "vertex_indices");
  if (!list) list = find_property(*face, "vertex_index");
  if (!list) fail_at_line(file, face->line, "element 'face' has no list 'vertex_indices'");
  if (!list->is_list) fail_at_line(file, list->line, fmt::format("face property '{}' must be a list", list->name));
  if (!is_integer(list->type)) fail_at_line(file, list->line, fmt::format("vertex indices cannot have type '{}'", kTypeName[int(list->type)]));
  if (face->count > kMaxIndices / 3) fail_at_line(file, face->line, fmt::format("{} faces are more than the {} supported", face->count, kMaxIndices / 3));
  list->role = Role::face_indices;
}

// Refuses a header whose elements cannot fit in the bytes that follow it, before allocating.
void check_size(const Header& h, size_t available, const std::string& file) {
  bool ascii = h.format == Format::ascii;
  if (ascii) ++available;  // the last line may lack its newline
  uint64_t need = 0;
  for (const Element& e : h.elements) {
    uint64_t per_item = 0;
    for (const Property& p : e.props) {
      uint64_t items = p.role == Role::face_indices ? 3 : 0;
      // In ASCII every value takes at least one character and one separator.
      if (ascii) per_item += 2 * (p.is_list ? 1 + items : 1);
      else per_item += p.is_list ? size_of(p.count_type) + items * size_of(p.type) : size_of(p.type);
    }
    if (per_item == 0) continue;
    bool overflow = e.count > (std::numeric_limits<uint64_t>::max() - need) / per_item;
    if (overflow || need + e.count * per_item > available)
      fail_at_line(file, e.line, fmt::format("element '{}' declares {} items, more than the {} bytes after the header can hold", e.name, e.count, available - ascii));
    need += e.count * per_item;
  }
}

// Reads ASCII data: one element item per line, values separated by spaces.
class AsciiCursor {
 public:
  AsciiCursor(std::string_view bytes, const Header& h, const std::string& file)
      : m_begin(bytes.data()), m_p(bytes.data() + h.data_begin), m_end(bytes.data() + bytes.size()), m_line(h.data_line), m_file(file) {}

  void enter(const Element& e) { m_element = &e; }
  void begin_item(uint64_t index) {
    m_index = index;
    for (; m_p < m_end && is_space(*m_p); ++m_p)
      if (*m_p == '\n') ++m_line;
  }
  void end_item() {
    skip_blanks();
    if (m_p < m_end && *m_p != '\n') fail(fmt::format("unexpected '{}' after the last property of element '{}'", token(), m_element->name));
  }
  double real(Type t) {
    std::string_view s = token();
    if (is_integer(t)) return double(integer_of(s, t));
    double v = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) fail(fmt::format("'{}' is out of range", s));
    if (ec != std::errc() || end != s.data() + s.size()) fail(fmt::format("'{}' is not a number", s));
    return v;
  }
  int64_t integer(Type t) { return integer_of(token(), t); }
  void skip_list(const Property& p) {
    int64_t n = integer(p.count_type);
    if (n < 0) fail(fmt::format("a list has a negative count {}", n));
    for (int64_t k = 0; k < n; ++k) real(p.type);
  }
  void finish() {
    for (; m_p < m_end && is_space(*m_p); ++m_p)
      if (*m_p == '\n') ++m_line;
    if (m_p < m_end) warn(m_file, m_line, "text after the last element is ignored");
  }
  [[noreturn]] void fail(const std::string& msg) const { fail_at_line(m_file, m_line, msg); }
  [[noreturn]] void fail_item(const std::string& msg) const { fail(msg); }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void skip_blanks() {
    while (m_p < m_end && (*m_p == ' ' || *m_p == '\t' || *m_p == '\r')) ++m_p;
  }
  std::string_view token() {
    skip_blanks();
    if (m_p == m_end) {
      if (m_p > m_begin && m_p[-1] == '\n') --m_line;  // name the last line, not the empty one after it
      fail(fmt::format("the file ends inside element '{}' (item {} of {})", m_element->name, m_index + 1, m_element->count));
    }
    if (*m_p == '\n') fail(fmt::format("the line ends before item {} of element '{}' is complete", m_index + 1, m_element->name));
    const char* b = m_p;
    while (m_p < m_end && !is_space(*m_p)) ++m_p;
    std::string_view s(b, size_t(m_p - b));
    return s.size() > 1 && s[0] == '+' ? s.substr(1) : s;
  }
  int64_t integer_of(std::string_view s, Type t) const {
    int64_t v = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) fail(fmt::format("'{}' is not an integer", s));
    if (v < kTypeMin[int(t)] || v > kTypeMax[int(t)]) fail(fmt::format("{} does not fit the type '{}'", s, kTypeName[int(t)]));
    return v;
  }

  const char* m_begin;
  const char* m_p;
  const char* m_end;
  long m_line;
  const std::string& m_file;
  const Element* m_element = nullptr;
  uint64_t m_index = 0;
};

// Reads binary data in either byte order; positions in errors are byte offsets in the file.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, const Header& h, const std::string& file)
      : m_bytes(bytes), m_pos(h.data_begin), m_swap((h.format == Format::binary_be) != (std::endian::native == std::endian::big)), m_file(file) {}

  void enter(const Element& e) { m_element = &e; }
  void begin_item(uint64_t index) { m_index = index; m_item_pos = m_pos; }
  void end_item() {}
  double real(Type t) {
    need(size_of(t));
    m_value_pos = m_pos;
    const char* at = m_bytes.data() + m_pos;
    m_pos += size_of(t);
    switch (t) {
      case Type::i8: return double(load<int8_t>(at));
      case Type::u8: return double(load<uint8_t>(at));
      case Type::i16: return double(load<int16_t>(at));
      case Type::u16: return double(load<uint16_t>(at));
      case Type::i32: return double(load<int32_t>(at));
      case Type::u32: return double(load<uint32_t>(at));
      case Type::f32: return double(load<float>(at));
      case Type::f64: return load<double>(at);
    }
    return 0;
  }
  // Integer types only (the header check guarantees it); every value fits a double exactly.
  int64_t integer(Type t) { return int64_t(real(t)); }
  void skip_list(const Property& p) {
    int64_t n = integer(p.count_type);
    if (n < 0) fail(fmt::format("a list has a negative count {}", n));
    if (uint64_t(n) > (m_bytes.size() - m_pos) / size_of(p.type))
      fail(fmt::format("a list of {} items runs past the end of the file", n));
    m_pos += size_t(n) * size_of(p.type);
  }
  void finish() {
    if (m_pos < m_bytes.size()) warn(m_file, 0, fmt::format("{} bytes after the last element are ignored", m_bytes.size() - m_pos));
  }
  [[noreturn]] void fail(const std::string& msg) const { fail_at(m_value_pos, msg); }
  [[noreturn]] void fail_item(const std::string& msg) const { fail_at(m_item_pos, msg); }

 private:
  template <class T>
  T load(const char* at) const {
    unsigned char b[sizeof(T)];
    std::memcpy(b, at, sizeof b);
    if (m_swap) std::reverse(b, b + sizeof b);
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  void need(size_t n) {
    if (m_bytes.size() - m_pos < n)
      fail_at(m_pos, fmt::format("the file ends inside element '{}' (item {} of {})", m_element->name, m_index + 1, m_element->count));
  }
  [[noreturn]] void fail_at(size_t pos, const std::string& msg) const {
    throw InputError(located(m_file, 0, fmt::format("at byte {}: {}", pos, msg)));
  }

  std::string_view m_bytes;
  size_t m_pos, m_item_pos = 0, m_value_pos = 0;
  bool m_swap;
  const std::string& m_file;
  const Element* m_element = nullptr;
  uint64_t m_index = 0;
};

// Out-of-range values become infinite (a plain cast would be undefined) and are refused below.
float to_float(double d) { return std::fabs(d) <= std::numeric_limits<float>::max() ? float(d) : std::numeric_limits<float>::infinity(); }

template <class Cursor>
void read_vertices(Cursor& c, const Element& e, TriangleMesh& m, bool has_normals, bool has_uvs) {
  m.positions.resize(e.count);
  if (has_normals) m.normals.resize(e.count);
  if (has_uvs) m.uvs.resize(e.count);
  double v[8] = {};
  for (uint64_t i = 0; i < e.count; ++i) {
    c.begin_item(i);
    for (const Property& p : e.props) {
      if (p.is_list) c.skip_list(p);
      else if (p.role == Role::skip) c.real(p.type);
      else v[int(p.role)] = c.real(p.type);
    }
    Vec3 pos{to_float(v[0]), to_float(v[1]), to_float(v[2])};
    if (!is_finite(pos)) c.fail_item(fmt::format("vertex {} has a non-finite position ({}, {}, {})", i, v[0], v[1], v[2]));
    m.positions[i] = pos;
    if (has_normals) {
      m.normals[i] = Vec3(to_float(v[3]), to_float(v[4]), to_float(v[5]));
      if (!is_finite(m.normals[i])) c.fail_item(fmt::format("vertex {} has a non-finite normal", i));
    }
    if (has_uvs) {
      m.uvs[i] = Vec2(to_float(v[6]), to_float(v[7]));
      if (!std::isfinite(m.uvs[i].x) || !std::isfinite(m.uvs[i].y)) c.fail_item(fmt::format("vertex {} has a non-finite uv", i));
    }
    c.end_item();
  }
}

template <class Cursor>
void read_faces(Cursor& c, const Element& e, TriangleMesh& m, uint64_t vertex_count) {
  m.indices.reserve(3 * e.count);  // bounded by check_size: three indices need at least 12 bytes
  auto index = [&](const Property& p, uint64_t face) {
    int64_t k = c.integer(p.type);
    if (k < 0 || uint64_t(k) >= vertex_count)
      c.fail(fmt::format("face {} refers to vertex {}, but there are {} vertices", face, k, vertex_count));
    return uint32_t(k);
  };
  for (uint64_t i = 0; i < e.count; ++i) {
    c.begin_item(i);
    for (const Property& p : e.props) {
      if (p.role != Role::face_indices) {
        if (p.is_list) c.skip_list(p);
        else c.real(p.type);
        continue;
      }
      int64_t n = c.integer(p.count_type);
      if (n < 3) c.fail(fmt::format("face {} has {} vertices; a face needs at least 3", i, n));
      if (n > kMaxFaceVertices) c.fail(fmt::format("face {} has {} vertices, more than the {} allowed", i, n, kMaxFaceVertices));
      if (m.indices.size() + 3 * uint64_t(n - 2) > kMaxIndices)
        c.fail(fmt::format("the faces make more than {} triangle indices", kMaxIndices));
      // A polygon becomes the fan (0, k-1, k).
      uint32_t first = index(p, i), prev = index(p, i);
      for (int64_t k = 2; k < n; ++k) {
        uint32_t next = index(p, i);
        m.indices.insert(m.indices.end(), {first, prev, next});
        prev = next;
      }
    }
    c.end_item();
  }
}

template <class Cursor>
void read_data(Cursor c, const Header& h, TriangleMesh& m, bool has_normals, bool has_uvs) {
  uint64_t vertex_count = 0;
  for (const Element& e : h.elements)
    if (e.name == "vertex") vertex_count = e.count;
  for (const Element& e : h.elements) {
    if (e.props.empty()) continue;  // such an element holds no data
    c.enter(e);
    if (e.name == "vertex") {
      read_vertices(c, e, m, has_normals, has_uvs);
    } else if (e.name == "face") {
      read_faces(c, e, m, vertex_count);
    } else {
      for (uint64_t i = 0; i < e.count; ++i) {
        c.begin_item(i);
        for (const Property& p : e.props) {
          if (p.is_list) c.skip_list(p);
          else c.real(p.type);
        }
        c.end_item();
      }
    }
  }
  c.finish();
}

}  // namespace

TriangleMesh parse_ply(std::string_view bytes, const std::string& file) {
  if (bytes.size() > kMaxFileBytes) fail_at_line(file, 0, fmt::format("the file is larger than {} bytes", kMaxFileBytes));
  Header h = parse_header(bytes, file);
  bool has_normals = false, has_uvs = false;
  assign_roles(h, file, h.data_line - 1, has_normals, has_uvs);
  check_size(h, bytes.size() - h.data_begin, file);

  TriangleMesh mesh;
  if (h.format == Format::ascii) read_data(AsciiCursor(bytes, h, file), h, mesh, has_normals, has_uvs);
  else read_data(BinaryCursor(bytes, h, file), h, mesh, has_normals, has_uvs);

  DroppedTriangles dropped = remove_degenerate_triangles(mesh);
  if (dropped.total() > 0) warn(file, 0, fmt::format("{} skipped", dropped.describe()));
  if (mesh.triangle_count() == 0) fail_at_line(file, 0, "the mesh has no triangles (after removing those that cannot be rendered)");
  return mesh;
}

TriangleMesh load_ply(const std::string& path) {
  // A device or a FIFO would block or never end: only regular files are read.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) fail_at_line(path, 0, "not a regular file");
  if (has_gzip_extension(path)) return parse_ply(read_gzip_file(path, kMaxFileBytes), path);
  return parse_ply(read_text_file(path, kMaxFileBytes), path);
}

}  // namespace tray
