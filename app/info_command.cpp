#include "info_command.h"

#include <fmt/core.h>

#include <chrono>
#include <map>

#include "exit_status.h"
#include "io/mesh_preview.h"
#include "io/scene_json.h"
#include "io/scene_pbrt.h"
#include "scene/scene.h"

namespace tray {

namespace {

constexpr const char* kBrdfNames[] = {"lambertian", "phong",  "oren_nayar",           "mirror", "dielectric", "conductor",
                                      "rough_dielectric", "plastic", "diffuse_transmission", "coated", "hair",       "measured"};
static_assert(std::size(kBrdfNames) == std::variant_size_v<Brdf>);
constexpr const char* kLightNames[] = {"point", "spot", "directional", "area", "mesh", "constant infinite", "environment", "image point"};
static_assert(std::size(kLightNames) == std::variant_size_v<Light>);
constexpr const char* kShapeNames[] = {"sphere", "disc", "quad", "triangle"};
static_assert(std::size(kShapeNames) == std::variant_size_v<ShapeGeometry>);

// " (quad 3, sphere 2)" from counts by name; nothing without any.
std::string tally(const std::map<std::string, size_t>& counts) {
  std::string s;
  for (const auto& [name, n] : counts) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", name, n);
  return s.empty() ? s : " (" + s + ")";
}

std::string bytes(size_t n) {
  if (n < (size_t(1) << 20)) return fmt::format("{:.1f} KiB", double(n) / 1024);
  return fmt::format("{:.1f} MiB", double(n) / (1 << 20));
}

std::string vec(Vec3 v) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", v.x, v.y, v.z); }

std::string material_kind(const Material& m) {
  if (m.is_interface()) return "interface";
  if (m.size() == 0) return "black";
  if (m.size() > 1) return "mix";
  return kBrdfNames[m.component(0).brdf.index()];
}

}  // namespace

int run_info(const InfoArgs& args) {
  return exit_status_of([&] {
    if (args.up && !is_mesh_file(args.scene))
      throw InputError(fmt::format("--up: only for a mesh shown on its own (.obj, .ply, .ply.gz); {} is a scene, which says where up is", args.scene));
    const bool pbrt = is_pbrt_scene(args.scene), mesh = is_mesh_file(args.scene);
    Scene scene = pbrt ? load_scene_pbrt(args.scene) : mesh ? mesh_preview_scene(args.scene, nullptr, args.up.value_or("y")) : load_scene_json(args.scene);
    const auto start = std::chrono::steady_clock::now();
    scene.prepare();
    const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const RenderSettings& s = scene.settings;

    fmt::print("scene      {} ({})\n", args.scene, pbrt ? "pbrt-v4" : mesh ? "a mesh in the default scene" : "tray JSON");
    const char* integrator = s.integrator == RenderSettings::Integrator::kPath ? "path"
                             : s.integrator == RenderSettings::Integrator::kDirect ? "direct"
                                                                                    : "ambient occlusion";
    fmt::print("image      {}x{}, {} spp, max depth {}, {} sampler, {} integrator{}\n", s.width, s.height, s.spp, s.max_depth,
               sampler_name(s.sampler), integrator, scene.volumetric ? " with media" : "");
    const CameraDesc& c = scene.camera_desc;
    const Vec3 eye = c.camera_to_world.point(Vec3(0.0f)), ahead = normalize(c.camera_to_world.vector(Vec3(0, 0, 1)));
    std::string lens;
    switch (c.projection) {
      case Projection::kPerspective: lens = fmt::format("perspective, field of view {:.4g} degrees", c.fov); break;
      case Projection::kOrthographic: lens = fmt::format("orthographic, {:.4g} units across", c.view_size); break;
      case Projection::kSpherical: lens = "spherical"; break;
      case Projection::kRealistic: lens = "realistic lens"; break;
    }
    if (c.lens_radius > 0 && (c.projection == Projection::kPerspective || c.projection == Projection::kOrthographic))
      lens += fmt::format(", lens radius {:.4g} focused at {:.4g}", c.lens_radius, c.focus_distance);
    fmt::print("camera     {}; at {} looking along {}\n", lens, vec(eye), vec(ahead));

    std::map<std::string, size_t> shapes;
    for (const Shape& sh : scene.shapes) ++shapes[kShapeNames[sh.geometry.index()]];
    size_t triangles = 0;
    for (const Mesh& m : scene.meshes) triangles += m.geom.indices.size() / 3;
    size_t object_triangles = 0, object_shapes = 0;
    for (const Object& o : scene.objects) {
      object_shapes += o.shapes.size();
      for (const Mesh& m : o.meshes) object_triangles += m.geom.indices.size() / 3;
    }
    fmt::print("shapes     {}{}\n", scene.shapes.size(), tally(shapes));
    fmt::print("meshes     {} ({} triangles)\n", scene.meshes.size(), triangles);
    if (!scene.objects.empty())
      fmt::print("instances  {} of {} objects ({} shapes and {} triangles in the objects)\n", scene.instances.size(), scene.objects.size(),
                 object_shapes, object_triangles);
    const Bounds3 b = scene.geometry.bounds();
    if (!b.empty()) fmt::print("bounds     {} to {}\n", vec(b.lo), vec(b.hi));

    std::map<std::string, size_t> materials;
    for (const Material& m : scene.materials) ++materials[material_kind(m)];
    fmt::print("materials  {}{}\n", scene.materials.size(), tally(materials));
    fmt::print("textures   {}\n", scene.textures.size());
    std::map<std::string, size_t> lights;
    double power_total = 0;
    for (const Light& l : scene.lights) {
      ++lights[kLightNames[l.index()]];
      power_total += power(l);
    }
    fmt::print("lights     {}{}{}\n", scene.lights.size(), tally(lights),
               scene.lights.empty() ? "" : fmt::format("; power {:.4g} in all (its luminance, in scene units)", power_total));
    fmt::print("media      {}\n", scene.media.size());
    fmt::print("accel      {}, {}, built in {:.3f} s (with the scene's other preparations)\n", accel_name(s.accel), bytes(scene.accel.memory_bytes()), build);
    return 0;
  });
}

}  // namespace tray
