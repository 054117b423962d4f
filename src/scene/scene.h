// The in-memory scene every loader builds: flat arrays of shapes, materials and lights that
// refer to each other by index, the camera, and the render settings.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "cameras/camera.h"
#include "core/distribution.h"
#include "filters/pixel_filter.h"
#include "lights/light.h"
#include "lights/light_sampler.h"
#include "materials/material.h"
#include "media/medium.h"
#include "samplers/sampler.h"
#include "scene/instance.h"
#include "io/tonemap.h"
#include "scene/mesh.h"
#include "textures/texture.h"

namespace tray {

// A rectangle of pixels, [x0, x1) x [y0, y1), of the image from its top-left corner.
struct PixelBounds {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool operator==(const PixelBounds&) const = default;
};

struct RenderSettings {
  int width = 512, height = 512;
  int spp = 16;
  int max_depth = 10;          // number of scattering events; 1 = direct lighting only
  uint64_t seed = 0;
  int rr_depth = 3;            // Russian roulette from this bounce on
  float rr_probability = 0.1f; // probability of terminating a path at each roulette
  int light_samples = 1;       // shadow rays (per light with "all") at every non-delta vertex
  AccelKind accel = AccelKind::kBvh;
  enum class Integrator { kPath, kDirect, kAmbientOcclusion } integrator = Integrator::kPath;
  float ao_distance = kInfinity;  // ambient occlusion: how far a surface must be open
  bool mis = true;             // combine light and BRDF samples by the power heuristic
  LightSelection light_selection = LightSelection::kBvh;
  float clamp = 0;             // > 0: largest channel of any contribution after a bounce
  SamplerKind sampler = SamplerKind::kSobol;  // measured best (docs/quality.md)
  // The part of the image that is rendered: a window in fractions of the image [x0, x1, y0,
  // y1] (pbrt's "cropwindow"), or pixel bounds, which win when set (pbrt's "pixelbounds").
  std::array<double, 4> crop_window{0, 1, 0, 1};
  std::optional<PixelBounds> pixel_bounds;
  FilterDesc filter;  // the pixel filter (filters/pixel_filter.h): the box of one pixel by default
  // The image the scene file names (pbrt's Film "filename"), written when the command line
  // names none; empty: the scene's own name with .exr.
  std::string output;
  // How the 8-bit outputs show the radiance (io/tonemap.h); --exposure and --tonemap override it.
  Display display;
};

// The pixels to render: the pixel bounds clipped to the image, or the crop window's, whose
// edges are rounded up to pixel edges as in pbrt-v4 (Film::PixelBounds). Throws InputError when
// no pixel is left.
PixelBounds render_bounds(const RenderSettings& s);

// How the camera was placed; the Camera itself is made once the resolution is final.
struct Scene {
  CameraDesc camera_desc;
  Camera camera;
  PixelFilter pixel_filter;  // made from settings.filter by prepare()
  std::vector<Shape> shapes;
  std::vector<Mesh> meshes;
  std::vector<Object> objects;      // instanced groups of shapes and meshes, in their own space
  std::vector<Instance> instances;  // placements of the objects
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Light> lights;
  std::vector<uint32_t> infinite_lights;  // indices into lights, for rays that escape
  std::vector<uint32_t> positional_lights;  // the point and spot lights, sampled along media (set by prepare())
  Distribution1D positional_power;         // picks among them by power, for equiangular sampling (set by prepare())
  std::vector<Medium> media;              // media, which shapes' MediumInterfaces name
  int32_t camera_medium = -1;             // the medium the camera is in (-1: vacuum)
  // Whether paths must track media: the camera is in one, a shape bounds one, or a surface has
  // the interface material. The renderer then traces them with volpath_li. Set by prepare().
  bool volumetric = false;
  bool interfaces = false;  // some material is the interface material
  // Each material's opacity averaged over its texture (empty without cut-outs), which weighs
  // the choice of an emitting cut-out among the lights. Set by prepare().
  std::vector<float> mean_opacity;
  LightSampler light_sampler;
  RenderSettings settings;
  std::string source;  // the file it came from
  SceneGeometry geometry;
  Accelerator accel;

  // Makes the camera for the final resolution, builds the accelerator and the lights' tables.
  // Call after every change to shapes or settings.
  void prepare();
  // Part of prepare: fibre materials on surfaces other than fibre tubes get a copy that takes
  // the offset across the fibre from the surface's v (TextureBinding::kFibreOffset).
  void bind_fibre_offsets();

  bool intersect(const Ray& ray, Hit& hit) const { return accel.intersect(ray, hit); }
  bool occluded(const Ray& ray) const { return accel.occluded(ray); }
  Accelerator::PairResult intersect_and_occluded(const Ray& ray, Hit& hit, const Ray& shadow) const {
    return accel.intersect_and_occluded(ray, hit, shadow);
  }

  // What a hit found: the surface point, its material and its light (-1 when it does not emit).
  struct HitInfo {
    SurfacePoint sp;
    uint32_t material;
    int32_t light;
    uint32_t tri;  // the mesh triangle, for mesh lights
  };
  // The direction of growing u at a hit (dp/du, not normalised), which orients anisotropic BRDFs.
  Vec3 tangent(const Hit& hit) const {
    if (!geometry.is_instance(hit.prim)) return dpdu_in(geometry, hit);
    const Instance& in = instances[geometry.instance_of(hit.prim)];
    return in.to_world.vector(dpdu_in(objects[in.object].geometry, inner_hit(hit)));
  }
  // dp/dv at a hit, for bump maps.
  Vec3 bitangent(const Hit& hit) const {
    if (!geometry.is_instance(hit.prim)) return dpdv_in(geometry, hit);
    const Instance& in = instances[geometry.instance_of(hit.prim)];
    return in.to_world.vector(dpdv_in(objects[in.object].geometry, inner_hit(hit)));
  }
  HitInfo resolve(const Ray& ray, const Hit& hit) const {
    if (geometry.is_instance(hit.prim)) [[unlikely]] return resolve_instance(ray, hit);
    return resolve_in(geometry, ray, hit);
  }
  // The media on the two sides of the surface hit (an instance's are its object's shape's).
  MediumInterface medium_interface(const Hit& hit) const {
    if (!geometry.is_instance(hit.prim)) return media_in(geometry, hit);
    return media_in(objects[instances[geometry.instance_of(hit.prim)].object].geometry, inner_hit(hit));
  }

 private:
  // The same three for a primitive of the scene's own shapes and meshes or of an object's.
  static HitInfo resolve_in(const SceneGeometry& g, const Ray& ray, const Hit& hit) {
    if (hit.prim < g.shape_count()) {
      const Shape& s = g.shapes()[hit.prim];
      return {s.surface(ray, hit), s.material, s.light, 0};
    }
    auto [m, tri] = g.mesh_triangle(hit.prim);
    const Mesh& mesh = g.meshes()[m];
    return {mesh.surface(tri, hit.uv), mesh.material_of(tri), mesh.light, tri};
  }
  static Vec3 dpdu_in(const SceneGeometry& g, const Hit& hit) {
    if (hit.prim < g.shape_count()) return g.shapes()[hit.prim].dpdu(hit);
    auto [m, tri] = g.mesh_triangle(hit.prim);
    return g.meshes()[m].dpdu(tri);
  }
  static Vec3 dpdv_in(const SceneGeometry& g, const Hit& hit) {
    if (hit.prim < g.shape_count()) return g.shapes()[hit.prim].dpdv(hit);
    auto [m, tri] = g.mesh_triangle(hit.prim);
    return g.meshes()[m].dpdv(tri);
  }
  static MediumInterface media_in(const SceneGeometry& g, const Hit& hit) {
    if (hit.prim < g.shape_count()) return g.shapes()[hit.prim].media;
    return g.meshes()[g.mesh_triangle(hit.prim).first].media;
  }
  // An instance's hit as a hit of its object's primitive.
  static Hit inner_hit(const Hit& hit) { return Hit{hit.t, hit.inner, hit.uv}; }
  // The object's surface point, carried into the world; instances do not emit.
  HitInfo resolve_instance(const Ray& ray, const Hit& hit) const {
    const Instance& in = instances[geometry.instance_of(hit.prim)];
    HitInfo h = resolve_in(objects[in.object].geometry, in.ray_to_object(ray), inner_hit(hit));
    h.sp.p = in.to_world.point(h.sp.p);
    h.sp.ng = normalize(in.normal_to_world(h.sp.ng));
    h.sp.ns = normalize(in.normal_to_world(h.sp.ns));
    // A strongly non-uniform scale may part the two normals' sides: ng follows ns, as in meshes.
    if (dot(h.sp.ns, h.sp.ng) < 0) h.sp.ng = -h.sp.ng;
    h.light = -1;
    return h;
  }
};

}  // namespace tray
