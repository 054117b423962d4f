// What the surface and the volumetric path tracers share.
#pragma once
#include <new>
#include <type_traits>

#include "render/aov_film.h"
#include "scene/scene.h"

namespace tray {

// Interface crossings allowed between two scattering events (or along one shadow ray): a ray
// caught between coincident interfaces ends instead of looping.
inline constexpr int kMaxCrossings = 256;

// Adds a contribution that reached the camera after `bounces` scattering events (0: emission
// seen directly, 1: direct lighting, 2 and more: indirect light, which may be clamped), of
// which `diffuse_bounces` were diffuse, to the radiance L and to the separate accounts.
inline void add_contribution(const RenderSettings& cfg, Rgb c, int bounces, int diffuse_bounces, Rgb& L, PathAovs* aovs) {
  if (cfg.clamp > 0 && bounces >= 2 && c.max() > cfg.clamp) c *= cfg.clamp / c.max();
  L += c;
  if (aovs) {
    (bounces == 0 ? aovs->emitted : bounces == 1 ? aovs->direct : aovs->indirect) += c;
    if (diffuse_bounces >= 2) aovs->diffuse2 += c;
  }
}

// Emission that a ray finds, given to emit(Le, w, weighted): in full after the camera or a
// delta lobe (weighted false), otherwise with its MIS weight w against light sampling, the
// ray's direction having been sampled with density pdf_dir at prev_p (normal prev_n, zero in a
// medium). Without MIS such emission counts only after the camera or a delta lobe.
//
// The infinite lights seen by a ray that leaves the scene in direction dir:
template <typename Emit>
inline void escaped_emission(const Scene& scene, Vec3 dir, bool specular, float pdf_dir, Vec3 prev_p, Vec3 prev_n, Emit&& emit) {
  for (uint32_t i : scene.infinite_lights) {
    const bool weighted = !specular && scene.settings.mis;
    float pdf_li = 0;
    Rgb Le = escaped_emitted(scene.lights[i], dir, weighted ? &pdf_li : nullptr);
    if (Le.is_black()) continue;
    if (specular) {
      emit(Le, 1.0f, false);
    } else if (weighted) {
      float pl = float(scene.settings.light_samples) * scene.light_sampler.escaped_pdf(i, prev_p, prev_n, pdf_li);
      emit(Le, power_heuristic(pdf_dir, pl), true);
    }
  }
}
// The emission of light `light` (triangle tri of a mesh light) at surface point sp toward wo:
template <typename Emit>
inline void surface_emission(const Scene& scene, int32_t light, uint32_t tri, const SurfacePoint& sp, Vec3 wo, bool specular,
                             float pdf_dir, Vec3 prev_p, Vec3 prev_n, Emit&& emit) {
  if (light < 0) return;
  Rgb Le = surface_emitted(scene.lights[size_t(light)], tri, sp.ng, wo, TexturePoint{sp.uv, sp.p, sp.ng});
  if (Le.is_black()) return;
  if (specular) {
    emit(Le, 1.0f, false);
  } else if (scene.settings.mis) {
    float pl = float(scene.settings.light_samples) *
               scene.light_sampler.surface_pdf(scene.lights, uint32_t(light), tri, prev_p, prev_n, sp.p, sp.ng);
    emit(Le, power_heuristic(pdf_dir, pl), true);
  }
}

// The shading normal of a material with a normal map and/or a bump map (the normal map
// first). Out of line: most materials have neither, and the paths' loops stay small.
[[gnu::noinline]] Vec3 mapped_normal(const Scene& scene, const Material& mat, const Hit& hit, const SurfacePoint& sp);

// A textured material's values at a surface point, constructed in `storage`. Out of line, as
// mapped_normal: the textures' dispatch would otherwise swell every path's loop.
[[gnu::noinline]] const Material& textured_material(const Scene& scene, const Material& stored, const SurfacePoint& sp,
                                                    unsigned char* storage);

// The material at a surface point: `stored` itself, or, when it has textures, its values at the
// point, constructed in `storage` (a Material is large, and neither zeroed nor destroyed here).
// At the path's first vertex it also sets the albedo guide.
inline const Material& material_at(const Scene& scene, const Material& stored, const SurfacePoint& sp, bool first,
                                   PathAovs* aovs, unsigned char* storage) {
  static_assert(std::is_trivially_destructible_v<Material>);
  const Material& mat = stored.textured() ? textured_material(scene, stored, sp, storage) : stored;
  if (aovs && first) aovs->albedo = mat.albedo_estimate();
  return mat;
}

// The shading frame of a material at a hit: the shading normal after its normal and bump maps
// (sp.ns is set to it, and at the first vertex the normal guide, which a denoiser wants as
// shading used it), and for anisotropic BRDFs the surface's dp/du as its first axis
// (isotropic ones look the same in any frame around the normal).
inline Frame shading_frame(const Scene& scene, const Material& mat, const Hit& hit, SurfacePoint& sp, Vec3 wo, bool first,
                           PathAovs* aovs) {
  if (mat.normal_map() >= 0 || mat.bump_map() >= 0) [[unlikely]] {
    sp.ns = mapped_normal(scene, mat, hit, sp);
    if (aovs && first) aovs->normal = dot(sp.ns, wo) < 0 ? -sp.ns : sp.ns;
  }
  return mat.is_anisotropic() ? Frame::from_normal_tangent(sp.ns, scene.tangent(hit)) : Frame::from_normal(sp.ns);
}

}  // namespace tray
