// The closed set of lights, dispatched statically. A new light is a new struct with sample_li
// and power (and, when it is not a delta light, the densities MIS needs), and one entry in Light.
#pragma once
#include <variant>

#include "lights/area_light.h"
#include "lights/environment_light.h"
#include "lights/image_point_light.h"
#include "lights/infinite_light.h"
#include "lights/mesh_light.h"
#include "lights/point_light.h"
#include "lights/spot_light.h"

namespace tray {

using Light = std::variant<PointLight, SpotLight, DirectionalLight, AreaLight, MeshLight, ConstantInfiniteLight,
                           EnvironmentLight, ImagePointLight>;

// Radiance leaving an emitting surface point (of triangle `tri` for mesh lights, with surface
// coordinates uv) toward w.
inline Rgb surface_emitted(const Light& l, uint32_t tri, Vec3 ng, Vec3 w, const TexturePoint& q) {
  if (auto* a = std::get_if<AreaLight>(&l)) return a->emitted(ng, w, q);
  if (auto* m = std::get_if<MeshLight>(&l)) return m->emitted(tri, ng, w, q);
  return Rgb(0.0f);
}

// Radiance from an infinite light along a ray that left the scene in direction dir and, when
// pdf_li is not null, the solid-angle density with which the light's sample_li picks dir.
inline Rgb escaped_emitted(const Light& l, Vec3 dir, float* pdf_li = nullptr) {
  if (auto* c = std::get_if<ConstantInfiniteLight>(&l)) {
    if (pdf_li) *pdf_li = c->pdf_li(dir);
    return c->emitted(dir);
  }
  if (auto* e = std::get_if<EnvironmentLight>(&l)) return e->emitted(dir, pdf_li);
  if (pdf_li) *pdf_li = 0;
  return Rgb(0.0f);
}

// Solid-angle density with which the light's sample_li picks the emitting point p (normal n)
// seen from ref: for surface lights hit by a BRDF-sampled ray, as MIS needs.
inline float surface_pdf_li(const Light& l, Vec3 ref, Vec3 p, Vec3 n) {
  Vec3 d = p - ref;
  float r2 = dot(d, d);
  float cos_l = std::fabs(dot(n, d)) / std::sqrt(r2);
  if (cos_l == 0) return 0;
  if (auto* a = std::get_if<AreaLight>(&l)) {
    if (const Sphere* s = std::get_if<Sphere>(&a->shape)) {
      float dc2 = length_squared(ref - s->c);
      if (dc2 > s->r * s->r * 1.0001f) return uniform_cone_pdf(safe_sqrt(1.0f - s->r * s->r / dc2));
    }
    return r2 / (cos_l * a->area());
  }
  if (auto* m = std::get_if<MeshLight>(&l)) return r2 / (cos_l * m->total_area);
  return 0;
}
// The same when only the emissive triangle `slot` of a mesh light was sampled (slot >= 0).
inline float surface_pdf_li(const Light& l, int32_t slot, Vec3 ref, Vec3 p, Vec3 n) {
  const MeshLight* m = slot >= 0 ? std::get_if<MeshLight>(&l) : nullptr;
  if (!m) return surface_pdf_li(l, ref, p, n);
  if (size_t(slot) >= m->area.size() || !(m->area[size_t(slot)] > 0)) return 0;
  Vec3 d = p - ref;
  float r2 = dot(d, d);
  float cos_l = std::fabs(dot(n, d)) / std::sqrt(r2);
  if (cos_l == 0) return 0;
  return r2 / (cos_l * m->area[size_t(slot)]);
}

// Out of line (light.cpp): the dispatch over eight kinds of lights, inlined where a path samples
// a light, made the integrator's loop larger than what a call costs.
std::optional<LightSample> sample_li(const Light& l, Vec3 ref, Vec2 u);
// The same, of the emissive triangle `slot` of a mesh light alone when slot >= 0.
inline std::optional<LightSample> sample_li(const Light& l, int32_t slot, Vec3 ref, Vec2 u) {
  if (slot >= 0)
    if (auto* m = std::get_if<MeshLight>(&l)) return m->sample_triangle_li(uint32_t(slot), ref, u);
  return sample_li(l, ref, u);
}
// The luminance of the light's emitted power, in double precision: lights whose power grows with
// the scene's radius (infinite, environment and directional lights) would overflow a float in
// scenes wider than about 1e19.
inline double power(const Light& l) { return std::visit([](const auto& x) { return x.power(); }, l); }
inline bool is_infinite(const Light& l) {
  return std::holds_alternative<ConstantInfiniteLight>(l) || std::holds_alternative<EnvironmentLight>(l) ||
         std::holds_alternative<DirectionalLight>(l);
}

}  // namespace tray
