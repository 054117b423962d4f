// OBJ loading: our own checking pass over the text, then tinyobjloader, then the conversion
// from OBJ's separately indexed corners to one index per vertex.
//
// tinyobjloader is called on the text we already read (not through ObjReader, which reads the
// file again) so that the check and the parse see the same bytes, and with a material reader of
// our own that looks in the OBJ's folder and remembers which .mtl each material came from.
#include "io/obj.h"

#include <fmt/core.h>
#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "core/error.h"
#include "io/scene_json.h"

namespace tray {
namespace {

constexpr size_t kMaxFileBytes = size_t(4) << 30;
constexpr size_t kMaxIndices = size_t(1) << 31;
// tinyobjloader's ear clipping takes time cubic in a polygon's size in the worst case.
constexpr size_t kMaxFaceVertices = 1000;
// Far more than such a face takes; a longer line would cost memory out of proportion in the
// checking pass and in tinyobjloader.
constexpr size_t kMaxLineBytes = size_t(1) << 20;

[[noreturn]] void fail(const std::string& file, long line, const std::string& msg) {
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

// Checks what tinyobjloader would accept silently: numbers that are not numbers or not finite,
// and face indices that are zero or out of range.
class ObjChecker {
 public:
  explicit ObjChecker(const std::string& file) : m_file(file) {}

  // The triangles the faces make, each polygon of n vertices n - 2 of them.
  size_t triangles() const { return m_triangles; }
  // The line of the first mtllib naming a library, and of the first usemtl naming a material; 0 if none.
  long mtllib_line(const std::string& name) const { auto it = m_mtllib_lines.find(name); return it == m_mtllib_lines.end() ? 0 : it->second; }
  long usemtl_line(const std::string& name) const { auto it = m_usemtl_lines.find(name); return it == m_usemtl_lines.end() ? 0 : it->second; }

  void check(std::string_view text) {
    size_t pos = 0;
    while (pos < text.size()) {
      // Lines end at "\n", "\r\n" or "\r", as tinyobjloader counts them.
      size_t end = text.find_first_of("\r\n", pos);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(pos, end - pos);
      pos = end < text.size() ? end + 1 : end;
      if (end < text.size() && text[end] == '\r' && pos < text.size() && text[pos] == '\n') ++pos;
      ++m_line;
      check_line(line);
    }
    static constexpr const char* kinds[] = {"vertex", "texture coordinate", "normal"};
    for (int k = 0; k < 3; ++k)
      if (m_max_forward[k] > m_count[k])
        fail(m_file, m_forward_line[k], fmt::format("a face refers to {} {}, but the file has {}", kinds[k], m_max_forward[k], m_count[k]));
  }

 private:
  void check_line(std::string_view line) {
    std::vector<std::string_view> w = words_of(line);
    if (w.empty()) return;
    if (w[0] == "v") {
      numbers(w, 3, 3, "a vertex position");
      ++m_count[0];
    } else if (w[0] == "vt") {
      numbers(w, 1, 3, "a texture coordinate");
      ++m_count[1];
    } else if (w[0] == "vn") {
      numbers(w, 3, 3, "a normal");
      ++m_count[2];
    } else if (w[0] == "f") {
      face(w);
      m_triangles += w.size() - 3;
    } else if (w[0] == "mtllib" || w[0] == "usemtl") {
      // For the warnings about them, which tinyobjloader gives without a line.
      auto& lines = w[0] == "mtllib" ? m_mtllib_lines : m_usemtl_lines;
      for (size_t i = 1; i < w.size(); ++i) lines.try_emplace(std::string(w[i]), m_line);
    }
  }

  // Needs at least `need` finite numbers after the keyword; checks the first `check` of them.
  void numbers(const std::vector<std::string_view>& w, size_t need, size_t check, const char* what) {
    if (w.size() < need + 1) fail(m_file, m_line, fmt::format("{} needs {} numbers, this line has {}", what, need, w.size() - 1));
    for (size_t i = 1; i <= check && i < w.size(); ++i) {
      std::string_view s = w[i].size() > 1 && w[i][0] == '+' ? w[i].substr(1) : w[i];
      double v = 0;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec == std::errc::result_out_of_range && end == s.data() + s.size()) {
        // Too small for a double reads as zero, as tinyobjloader reads it.
        if (std::fabs(std::strtod(std::string(s).c_str(), nullptr)) < 1) continue;
        fail(m_file, m_line, fmt::format("'{}' in {} is out of range", w[i], what));
      }
      if (ec != std::errc() || end != s.data() + s.size()) fail(m_file, m_line, fmt::format("'{}' in {} is not a number", w[i], what));
      if (!std::isfinite(v)) fail(m_file, m_line, fmt::format("{} has the non-finite value '{}'", what, w[i]));
      // tinyobjloader stores floats: beyond their range the value would be infinite.
      if (std::fabs(v) > std::numeric_limits<float>::max()) fail(m_file, m_line, fmt::format("'{}' in {} is out of range", w[i], what));
    }
  }

  void face(const std::vector<std::string_view>& w) {
    size_t n = w.size() - 1;
    if (n < 3) fail(m_file, m_line, fmt::format("a face needs at least 3 vertices, this one has {}", n));
    if (n > kMaxFaceVertices) fail(m_file, m_line, fmt::format("a face has {} vertices, more than the {} allowed", n, kMaxFaceVertices));
    for (size_t i = 1; i < w.size(); ++i) {
      // A corner is v, v/vt, v//vn or v/vt/vn.
      std::string_view parts[3];
      size_t count = 0;
      for (std::string_view rest = w[i];; ++count) {
        if (count == 3) fail(m_file, m_line, fmt::format("'{}' is not a face corner (v, v/vt, v//vn or v/vt/vn)", w[i]));
        size_t slash = rest.find('/');
        parts[count] = rest.substr(0, slash);
        if (slash == std::string_view::npos) break;
        rest = rest.substr(slash + 1);
      }
      for (size_t k = 0; k <= count; ++k) {
        if (parts[k].empty() && k == 1 && count == 2) continue;
        index(parts[k], int(k), w[i]);
      }
    }
  }

  void index(std::string_view s, int kind, std::string_view corner) {
    long long i = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(m_file, m_line, fmt::format("'{}' in the face corner '{}' is not an index", s, corner));
    if (i == 0) fail(m_file, m_line, fmt::format("index 0 in the face corner '{}' (OBJ indices start at 1)", corner));
    if (i > INT32_MAX || i < -int64_t(INT32_MAX)) fail(m_file, m_line, fmt::format("index {} is too large", i));
    if (i < 0 && m_count[kind] + i < 0) {
      static constexpr const char* kinds[] = {"vertices", "texture coordinates", "normals"};
      fail(m_file, m_line, fmt::format("relative index {} in the face corner '{}' reaches before the first of the {} {} defined so far", i, corner, m_count[kind], kinds[kind]));
    }
    // A positive index may refer forward (tinyobjloader allows it); check it at the end.
    if (i > m_max_forward[kind]) {
      m_max_forward[kind] = i;
      m_forward_line[kind] = m_line;
    }
  }

  const std::string& m_file;
  long m_line = 0;
  int64_t m_count[3] = {};          // v, vt, vn seen so far
  int64_t m_max_forward[3] = {};    // the largest positive index of each kind, and its line
  long m_forward_line[3] = {};
  size_t m_triangles = 0;
  std::map<std::string, long> m_mtllib_lines, m_usemtl_lines;
};

// The line number tinyobjloader puts in a message ("line 12" or "line: 12"), or 0.
long line_in(std::string_view msg) {
  for (size_t at = msg.find("line"); at != std::string_view::npos; at = msg.find("line", at)) {
    at += 4;
    while (at < msg.size() && (msg[at] == ' ' || msg[at] == ':')) ++at;
    long line = 0;
    if (std::from_chars(msg.data() + at, msg.data() + msg.size(), line).ec == std::errc()) return line;
  }
  return 0;
}

// Where one MTL material is written: its newmtl line and the last line of each of its keys,
// for messages that name the line.
struct MtlLines {
  long newmtl = 0;
  std::map<std::string, long, std::less<>> keys;
  long of(std::string_view key) const {
    auto it = keys.find(key);
    return it != keys.end() ? it->second : newmtl;
  }
};

// The materials of an MTL text, in the order tinyobjloader reads them.
std::vector<MtlLines> scan_mtl_lines(const std::string& text) {
  std::vector<MtlLines> out;
  long n = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t end = std::min(text.find('\n', pos), text.size());
    ++n;
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string_view::npos) continue;
    line.remove_prefix(b);
    std::string_view key = line.substr(0, line.find_first_of(" \t\r"));
    if (key == "newmtl")
      out.push_back({n, {}});
    else if (!out.empty())
      out.back().keys[std::string(key)] = n;
  }
  return out;
}

// Reads material libraries from the OBJ's folder and remembers which file each material came from.
class MtlReader : public tinyobj::MaterialReader {
 public:
  MtlReader(std::string dir, const std::string& obj, const ObjChecker& lines) : m_dir(std::move(dir)), m_obj(obj), m_lines(lines) {}

  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* names, std::string* warnings, std::string* err) override {
    std::string path = m_dir.empty() ? name : m_dir + "/" + name;
    // A device or a FIFO (mtllib ../../dev/zero) would never end: only regular files are read.
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      warn(m_obj, m_lines.mtllib_line(name), fmt::format("cannot open the material library '{}'; its materials are replaced by the default", path));
      return false;
    }
    std::string text = read_text_file(path, kMaxFileBytes, kMaxLineBytes);
    std::vector<MtlLines> where = scan_mtl_lines(text);
    const size_t before = materials->size();
    std::istringstream in(std::move(text));
    std::string mtl_warnings;
    tinyobj::LoadMtl(names, materials, &in, &mtl_warnings, err);
    // Should tinyobjloader have skipped a newmtl, the lines are not known.
    if (materials->size() - before != where.size()) where.assign(materials->size() - before, MtlLines{});
    m_where.insert(m_where.end(), where.begin(), where.end());
    std::istringstream lines(mtl_warnings);
    for (std::string l; std::getline(lines, l);)
      if (!l.empty()) warn(path, line_in(l), l);
    m_sources.push_back({materials->size(), path});
    return true;
  }

  // The library that defined material `i`.
  std::string source_of(size_t i) const {
    for (const auto& [end, path] : m_sources)
      if (i < end) return path;
    return "?";
  }
  MtlLines lines_of(size_t i) const { return i < m_where.size() ? m_where[i] : MtlLines{}; }

 private:
  std::string m_dir;
  const std::string& m_obj;
  const ObjChecker& m_lines;
  std::vector<std::pair<size_t, std::string>> m_sources;  // (one past its last material, path)
  std::vector<MtlLines> m_where;                          // of every material read
};

// Sends each of tinyobjloader's warning lines through warn(), with its line number when it has one.
void forward_warnings(const std::string& text, const std::string& file, const ObjChecker& checker) {
  std::istringstream lines(text);
  for (std::string l; std::getline(lines, l);) {
    // Our MtlReader has already said why; this is tinyobjloader's echo of it.
    if (l.empty() || l == "." || l.starts_with("Failed to load material file(s)")) continue;
    long line = line_in(l);
    // "material [ 'NAME' ] not found in .mtl", from a usemtl line.
    if (size_t q = l.find("[ '"), e = l.rfind("' ]"); line == 0 && l.starts_with("material [ '") && e > q)
      line = checker.usemtl_line(l.substr(q + 3, e - q - 3));
    warn(file, line, l);
  }
}

Rgb rgb_of(const float* c) { return {c[0], c[1], c[2]}; }

ObjMaterial convert_material(const tinyobj::material_t& m, const std::string& mtl_file, const MtlLines& lines) {
  ObjMaterial out;
  out.name = m.name;
  out.kd = rgb_of(m.diffuse);
  out.ks = rgb_of(m.specular);
  out.ns = m.shininess;
  out.ke = rgb_of(m.emission);
  auto check = [&](Rgb c, const char* key) {
    if (!c.is_finite() || c.r < 0 || c.g < 0 || c.b < 0)
      fail(mtl_file, lines.of(key), fmt::format("material '{}': {} ({}, {}, {}) must be finite and not negative", m.name, key, c.r, c.g, c.b));
  };
  check(out.kd, "Kd");
  check(out.ks, "Ks");
  check(out.ke, "Ke");
  if (!std::isfinite(out.ns) || out.ns < 0)
    fail(mtl_file, lines.of("Ns"), fmt::format("material '{}': Ns {} must be finite and not negative", m.name, out.ns));
  out.illum = m.illum;
  out.ior = m.ior;
  out.dissolve = m.dissolve;
  out.tf = rgb_of(m.transmittance);
  out.roughness = m.roughness;
  out.metallic = m.metallic;
  // Values above 1 are clamped where the material is made (io/mtl_material.h).
  auto unit = [&](float v, const char* what, long line) {
    if (!std::isfinite(v) || v < 0) fail(mtl_file, line, fmt::format("material '{}': {} {} must be finite and not negative", m.name, what, v));
  };
  unit(out.roughness, "Pr", lines.of("Pr"));
  unit(out.metallic, "Pm", lines.of("Pm"));
  unit(out.dissolve, "d (or 1 - Tr)", lines.keys.count("d") ? lines.of("d") : lines.of("Tr"));
  check(out.tf, "Tf");
  if (!std::isfinite(out.ior) || out.ior <= 0)
    fail(mtl_file, lines.of("Ni"), fmt::format("material '{}': Ni {} must be finite and positive", m.name, out.ior));
  out.map_kd = m.diffuse_texname;
  const tinyobj::texture_option_t& opt = m.diffuse_texopt;
  out.map_kd_scale = Vec2(opt.scale[0], opt.scale[1]);
  out.map_kd_offset = Vec2(opt.origin_offset[0], opt.origin_offset[1]);
  out.map_kd_linear = opt.colorspace == "linear";
  for (float v : {opt.scale[0], opt.scale[1], opt.origin_offset[0], opt.origin_offset[1]})
    if (!std::isfinite(v) || std::fabs(v) > 1e30f)
      fail(mtl_file, lines.of("map_Kd"), fmt::format("material '{}': the -s and -o options of map_Kd must be finite numbers", m.name));
  // The -s and -o options of the other maps tray reads.
  auto map_options = [&](const tinyobj::texture_option_t& o, const char* key, Vec2& scale, Vec2& offset) {
    scale = Vec2(o.scale[0], o.scale[1]);
    offset = Vec2(o.origin_offset[0], o.origin_offset[1]);
    for (float v : {scale.x, scale.y, offset.x, offset.y})
      if (!std::isfinite(v) || std::fabs(v) > 1e30f)
        fail(mtl_file, lines.of(key), fmt::format("material '{}': the -s and -o options of {} must be finite numbers", m.name, key));
  };
  out.map_d = m.alpha_texname;
  map_options(m.alpha_texopt, "map_d", out.map_d_scale, out.map_d_offset);
  out.norm = m.normal_texname;
  map_options(m.normal_texopt, "norm", out.norm_scale, out.norm_offset);
  out.bump = m.bump_texname;
  map_options(m.bump_texopt, "bump", out.bump_scale, out.bump_offset);
  out.map_pr = m.roughness_texname;
  map_options(m.roughness_texopt, "map_Pr", out.map_pr_scale, out.map_pr_offset);
  out.map_ks = m.specular_texname;
  map_options(m.specular_texopt, "map_Ks", out.map_ks_scale, out.map_ks_offset);
  out.map_ke = m.emissive_texname;
  map_options(m.emissive_texopt, "map_Ke", out.map_ke_scale, out.map_ke_offset);
  out.line = lines.newmtl;
  out.mtl_file = mtl_file;
  const std::pair<const std::string*, const char*> maps[] = {
      {&m.specular_highlight_texname, "map_Ns"},
      {&m.displacement_texname, "disp"}, {&m.reflection_texname, "refl"},
      {&m.metallic_texname, "map_Pm"}, {&m.sheen_texname, "map_Ps"}};
  for (const auto& [name, key] : maps)
    if (!name->empty()) out.unused_maps.push_back(key);
  return out;
}

struct Corner {
  int v, vt, vn;
  bool operator==(const Corner&) const = default;
};
struct CornerHash {
  size_t operator()(const Corner& c) const {
    uint64_t h = uint64_t(uint32_t(c.v)) * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t(uint32_t(c.vt)) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2)) * 0xC2B2AE3D27D4EB4Full;
    h ^= (uint64_t(uint32_t(c.vn)) + 0x165667B19E3779F9ull + (h << 6) + (h >> 2));
    return size_t(h ^ (h >> 29));
  }
};

// Builds per-vertex arrays: one vertex for each distinct (v, vt, vn) corner.
TriangleMesh convert_mesh(const tinyobj::attrib_t& a, const std::vector<tinyobj::shape_t>& shapes, size_t material_count, const std::string& file) {
  const int nv = int(a.vertices.size() / 3), nt = int(a.texcoords.size() / 2), nn = int(a.normals.size() / 3);
  size_t corners = 0, with_uv = 0, with_normal = 0;
  for (const tinyobj::shape_t& s : shapes) {
    if (s.mesh.material_ids.size() * 3 != s.mesh.indices.size()) fail(file, 0, "the faces were not all triangulated");
    for (const tinyobj::index_t& i : s.mesh.indices) {
      // The checking pass makes these impossible; they guard the arrays below all the same.
      if (i.vertex_index < 0 || i.vertex_index >= nv || i.texcoord_index >= nt || i.normal_index >= nn)
        fail(file, 0, "a face index is out of range");
      ++corners;
      with_uv += i.texcoord_index >= 0;
      with_normal += i.normal_index >= 0;
    }
  }
  if (corners > kMaxIndices) fail(file, 0, fmt::format("the faces make more than {} triangle indices", kMaxIndices));
  bool use_uv = corners > 0 && with_uv == corners, use_normal = corners > 0 && with_normal == corners;
  if (with_normal > 0 && !use_normal)
    warn(file, 0, fmt::format("{} of {} face corners have no normal; the mesh's normals are ignored", corners - with_normal, corners));
  if (with_uv > 0 && !use_uv)
    warn(file, 0, fmt::format("{} of {} face corners have no texture coordinate; the mesh's uvs are ignored", corners - with_uv, corners));

  TriangleMesh m;
  m.indices.reserve(corners);
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> first(size_t(nv), kNone);  // the vertex made for the first corner at each position
  std::vector<Corner> made;
  std::unordered_map<Corner, uint32_t, CornerHash> others;
  auto add = [&](Corner c) {
    m.positions.push_back({a.vertices[3 * c.v], a.vertices[3 * c.v + 1], a.vertices[3 * c.v + 2]});
    if (use_uv) m.uvs.push_back({a.texcoords[2 * c.vt], a.texcoords[2 * c.vt + 1]});
    if (use_normal) m.normals.push_back({a.normals[3 * c.vn], a.normals[3 * c.vn + 1], a.normals[3 * c.vn + 2]});
    made.push_back(c);
    return uint32_t(made.size() - 1);
  };
  bool any_material = false;
  for (const tinyobj::shape_t& s : shapes) {
    for (const tinyobj::index_t& i : s.mesh.indices) {
      Corner c{i.vertex_index, use_uv ? i.texcoord_index : -1, use_normal ? i.normal_index : -1};
      uint32_t& f = first[size_t(c.v)];
      if (f == kNone) f = add(c);
      if (made[f] == c) {
        m.indices.push_back(f);
      } else {
        auto [it, inserted] = others.try_emplace(c, 0);
        if (inserted) it->second = add(c);
        m.indices.push_back(it->second);
      }
    }
    for (int id : s.mesh.material_ids) {
      if (id < -1 || id >= int(material_count)) fail(file, 0, fmt::format("material index {} is out of range", id));
      m.face_material.push_back(id);
      any_material |= id >= 0;
    }
  }
  if (!any_material) m.face_material.clear();
  return m;
}

std::string folder_of(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash == 0 ? 1 : slash);
}

}  // namespace

ObjMesh load_obj(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) fail(path, 0, "not a regular file");
  std::string text = read_text_file(path, kMaxFileBytes, kMaxLineBytes);
  ObjChecker checker(path);
  checker.check(text);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warnings, errors;
  MtlReader mtl(folder_of(path), path, checker);
  std::istringstream in(std::move(text));
  bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &errors, &in, &mtl, /*triangulate=*/true, /*default_vcols_fallback=*/false);
  forward_warnings(warnings, path, checker);
  if (!ok || !errors.empty()) {
    std::string msg = errors.empty() ? "tinyobjloader could not read the file" : errors.substr(0, errors.find('\n'));
    fail(path, line_in(msg), msg);
  }

  ObjMesh out;
  for (size_t i = 0; i < materials.size(); ++i) out.materials.push_back(convert_material(materials[i], mtl.source_of(i), mtl.lines_of(i)));
  out.mesh = convert_mesh(attrib, shapes, materials.size(), path);

  // tinyobjloader leaves out, without a word, triangles of polygons it cannot triangulate (with
  // every corner on a line, or crossing themselves): they count as degenerate.
  size_t untriangulated = checker.triangles() > out.mesh.triangle_count() ? checker.triangles() - out.mesh.triangle_count() : 0;
  DroppedTriangles dropped = remove_degenerate_triangles(out.mesh);
  dropped.degenerate += untriangulated;
  if (dropped.total() > 0) warn(path, 0, fmt::format("{} skipped", dropped.describe()));
  if (out.mesh.triangle_count() == 0) fail(path, 0, "the mesh has no triangles (after removing those that cannot be rendered)");
  return out;
}

}  // namespace tray
