// Diffuse area light: a shape that emits radiance Le from its front side (or from both sides),
// constant or times a texture at the point's (u, v). Spheres seen from outside are sampled uniformly in the cone of directions they
// subtend (pbrt-v4 sec. 6.2.4); everything else uniformly by area, converted to solid angle:
// pdf_w = pdf_A d^2 / |cos_l|.
#pragma once
#include <optional>

#include "core/frame.h"
#include "geometry/shape.h"
#include "lights/light_sample.h"
#include "materials/opacity.h"
#include "textures/texture.h"

namespace tray {

struct AreaLight {
  ShapeGeometry shape;
  Rgb Le;
  bool two_sided = false;
  int32_t texture = -1;              // a scene texture that multiplies Le, or -1
  Rgb texture_mean{1.0f};            // its mean (texture_mean), which weighs the light's choice
  const Texture* emission = nullptr;  // the texture itself, set by Scene::prepare
  // The emitting surface's material (-1: none given). When it is a cut-out, Scene::prepare sets
  // `cut_out` and `textures`, and a light sample carries the radiance times the opacity there:
  // rays that hit the surface pass through it with the complement, so both strategies of MIS
  // see the same emitter.
  int32_t material = -1;
  const Material* cut_out = nullptr;
  std::span<const Texture> textures{};
  float mean_opacity = 1;  // the cut-out's opacity averaged over its texture

  // Emitted radiance leaving a point (its coordinates and position q) with normal n in direction w.
  // The emission texture's value at q; out of line, to keep the light's sampling small.
  [[gnu::noinline]] Rgb textured_emission(const TexturePoint& q) const;
  Rgb emitted(Vec3 n, Vec3 w, const TexturePoint& q) const {
    if (!faces(n, w)) return Rgb(0.0f);
    return emission ? Le * textured_emission(q) : Le;
  }
  bool faces(Vec3 n, Vec3 w) const { return two_sided || dot(n, w) > 0; }
  // The radiance averaged over the surface (of a cut-out, times its mean opacity), which
  // weighs the light's choice.
  Rgb mean_radiance() const { return Le * texture_mean * mean_opacity; }

  std::optional<LightSample> sample_li(Vec3 ref, Vec2 u) const {
    if (const Sphere* s = std::get_if<Sphere>(&shape)) {
      if (length_squared(ref - s->c) > s->r * s->r * 1.0001f) return sample_sphere_cone(*s, ref, u);
    }
    // Only a textured emitter or a cut-out needs the point's (u, v).
    const bool with_uv = emission != nullptr || cut_out != nullptr;
    AreaSample s = std::visit(
        [&](const auto& g) {
          if constexpr (requires { g.sample_area(u, with_uv); }) return g.sample_area(u, with_uv);
          else return g.sample_area(u);
        },
        shape);
    Vec3 d = s.p - ref;
    float r2 = dot(d, d);
    if (r2 == 0) return std::nullopt;
    Vec3 wi = d / std::sqrt(r2);
    float cos_l = std::fabs(dot(s.n, wi));
    if (cos_l == 0) return std::nullopt;
    const TexturePoint q{s.uv, s.p, s.n};
    Rgb L = emitted(s.n, -wi, q);
    if (cut_out) L *= opacity(*cut_out, textures, q);
    if (L.is_black()) return std::nullopt;
    return LightSample{L, wi, s.p, s.n, s.pdf_area * r2 / cos_l, false, false};
  }

  // Solid-angle density with which sample_li picks direction wi from ref (0 if wi misses).
  float pdf_li(Vec3 ref, Vec3 wi) const {
    if (const Sphere* s = std::get_if<Sphere>(&shape)) {
      float d2 = length_squared(ref - s->c);
      if (d2 > s->r * s->r * 1.0001f) {
        float cos_max = safe_sqrt(1.0f - s->r * s->r / d2);
        Vec3 wc = (s->c - ref) / std::sqrt(d2);
        if (dot(wi, wc) < cos_max) return 0;
        if (s->flip && !two_sided) return 0;  // an inward-facing sphere sends nothing outward
        return uniform_cone_pdf(cos_max);
      }
    }
    Ray r{ref, wi, kInfinity};
    float t;
    Vec2 uv;
    bool hit = std::visit([&](const auto& g) { return g.intersect(r, t, uv); }, shape);
    if (!hit) return 0;
    SurfacePoint sp = std::visit([&](const auto& g) { return g.surface(r, Hit{t, 0, uv}); }, shape);
    float cos_l = std::fabs(dot(sp.ng, wi));
    if (cos_l == 0 || !faces(sp.ng, -wi)) return 0;
    return t * t / (area() * cos_l);
  }

  float area() const { return std::visit([](const auto& g) { return g.area(); }, shape); }
  std::optional<LightSample> sample_sphere_cone(const Sphere& s, Vec3 ref, Vec2 u) const {
    if (s.flip && !two_sided) return std::nullopt;  // emits only inward: nothing reaches outside
    Vec3 to_c = s.c - ref;
    float d2 = dot(to_c, to_c), d = std::sqrt(d2);
    float sin2_max = s.r * s.r / d2;
    float cos_max = safe_sqrt(1.0f - sin2_max);
    Frame f = Frame::from_normal(to_c / d);
    Vec3 local = square_to_uniform_cone(u, cos_max);
    Vec3 wi = f.to_world(local);
    // Distance to the near intersection, then the point projected onto the sphere.
    float cos_t = local.z, sin2_t = std::max(0.0f, 1.0f - cos_t * cos_t);
    float t = d * cos_t - safe_sqrt(s.r * s.r - d2 * sin2_t);
    Vec3 n = normalize(ref + wi * t - s.c);
    Vec3 p = s.c + n * s.r;
    Vec3 ns = s.flip ? -n : n;
    Rgb L = Le;
    if (emission || cut_out) {
      const TexturePoint q{s.param(p), p, n};
      if (emission) L *= textured_emission(q);
      if (cut_out) L *= opacity(*cut_out, textures, q);
      if (L.is_black()) return std::nullopt;
    }
    return LightSample{L, wi, p, ns, uniform_cone_pdf(cos_max), false, false};
  }

  double power() const { return double(mean_radiance().luminance()) * double(area()) * kPiD * (two_sided ? 2 : 1); }
};

}  // namespace tray
