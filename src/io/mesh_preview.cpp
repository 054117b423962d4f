#include "io/mesh_preview.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/scene_json.h"

namespace tray {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Whether an OBJ file names a material library, from its first 64 MiB.
bool names_mtl_library(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t read = 0;
  while (read < (size_t(64) << 20) && std::getline(in, line)) {
    read += line.size() + 1;
    const size_t start = line.find_first_not_of(" \t");
    if (start != std::string::npos && line.compare(start, 7, "mtllib ") == 0) return true;
  }
  return false;
}

}  // namespace

bool is_mesh_file(const std::string& path) {
  const std::string p = lower(path);
  auto ends = [&](const char* e) { return p.size() >= std::strlen(e) && p.compare(p.size() - std::strlen(e), std::string::npos, e) == 0; };
  return ends(".obj") || ends(".ply") || ends(".ply.gz");
}

Scene mesh_preview_scene(const std::string& path, std::string* text, const std::string& up) {
  // The right-handed rotation that turns the mesh's up axis to +y.
  struct Turn {
    const char* axis_name;
    int axis[3];
    int angle;
  };
  static constexpr Turn kTurns[] = {{"y", {0, 0, 1}, 0},   {"z", {1, 0, 0}, -90}, {"x", {0, 0, 1}, 90},
                                    {"-y", {1, 0, 0}, 180}, {"-z", {1, 0, 0}, 90}, {"-x", {0, 0, 1}, -90}};
  const Turn* turn = nullptr;
  for (const Turn& t : kTurns)
    if (up == t.axis_name || (t.axis_name[0] != '-' && up.size() == 2 && up[0] == '+' && up.substr(1) == t.axis_name)) turn = &t;
  if (!turn) throw InputError(fmt::format("--up: expected the mesh's axis that points up: x, y, z, -x, -y or -z, not \"{}\"", up));
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(fmt::format("{}: error: cannot open the mesh file", path));
  const std::string abs = fs::absolute(path, ec).lexically_normal().string();
  const bool own_materials = lower(path).ends_with(".obj") && names_mtl_library(path);
  nlohmann::json mesh = {{"type", "mesh"}, {"file", abs}};
  if (!own_materials) mesh["material"] = "grey";
  if (turn->angle != 0)
    mesh["transform"] = {{{"rotate", {{"axis", {turn->axis[0], turn->axis[1], turn->axis[2]}}, {"angle", turn->angle}}}}};
  nlohmann::json j = {
      {"render", {{"resolution", {768, 576}}, {"spp", 64}, {"max_depth", 8}}},
      {"camera", {{"fov", 35}, {"look_at", {{"eye", {0, 0, 1}}, {"target", {0, 0, 0}}}}}},
      {"materials", {{{"name", "grey"}, {"type", "lambertian"}, {"albedo", 0.7}}, {{"name", "floor"}, {"type", "lambertian"}, {"albedo", 0.5}}}},
      {"shapes", {mesh}},
      {"lights", {{{"type", "infinite"}, {"radiance", 0.4}}}}};
  // The mesh alone first, for its bounds (in errors, the mesh file's own name is given).
  Scene scene = parse_scene_json(j.dump(), abs);
  Bounds3 b;
  for (const Mesh& m : scene.meshes)
    for (Vec3 p : m.geom.positions) b.expand(p);
  if (b.empty()) throw InputError(fmt::format("{}: error: the mesh has no triangles", path));
  const Vec3 c = (b.lo + b.hi) * 0.5f;
  const float r = std::max(0.5f * length(b.hi - b.lo), 1e-6f);
  // The bounding sphere fills the shorter side's 35 degrees with a margin.
  const float dist = 1.15f * r / std::sin(0.5f * 35.0f * 3.14159265f / 180.0f);
  const Vec3 eye = c + normalize(Vec3(0.55f, 0.35f, 1.0f)) * dist;
  auto arr = [](Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  j["camera"]["look_at"] = {{"eye", arr(eye)}, {"target", arr(c)}};
  const float s = 20 * r;
  j["shapes"].push_back({{"type", "quad"}, {"corner", arr(Vec3(c.x - s, b.lo.y, c.z - s))}, {"edge_u", arr(Vec3(0, 0, 2 * s))},
                         {"edge_v", arr(Vec3(2 * s, 0, 0))}, {"material", "floor"}});
  j["lights"].push_back({{"type", "directional"}, {"direction", arr(normalize(Vec3(-0.4f, -1.0f, -0.5f)))}, {"irradiance", 2.0}});
  const std::string json = j.dump(1);
  if (text) *text = json;
  return parse_scene_json(json, abs);
}

}  // namespace tray
