// A rough conductor (metal): the microfacet BRDF of Walter et al. 2007, "Microfacet Models for
// Refraction through Rough Surfaces" (eq. 20), with the Trowbridge-Reitz (GGX) distribution
// and height-correlated Smith masking-shadowing (materials/trowbridge_reitz.h):
//
//   f(wo, wi) = D(m) G(wo, wi) F(wo.m) / (4 |cos(theta_o)| |cos(theta_i)|),   m = normalize(wo + wi)
//
// F is the exact Fresnel reflectance of a conductor of complex index eta + i k per RGB channel
// (materials/fresnel.h; presets for metals in materials/metal_ior.h). Sampling draws m from the
// normals visible from wo (Heitz 2018) and reflects wo about it; the density is
// D_wo(m) / (4 wo.m) = G1(wo) D(m) / (4 |cos(theta_o)|), and reflections below the surface are
// rejected. f is symmetric in wo and wi (reciprocal). Single scattering only: light scattered
// more than once between microfacets is lost; at normal incidence that is 1% of the light at
// alpha = 0.1, 12% at 0.3, 31% at 0.5 and 69% at 1 (GGX's long tail tilts 20% of the normals
// beyond 45 degrees at alpha = 0.5, and their reflections go below the horizon).
//
// When both widths are below 1e-3 the surface is a smooth (Dirac) mirror with reflectance
// F(cos(theta_o)): sample() returns pdf = 1 and f = F / |cos(theta_i)| (weight F), eval and pdf
// are zero. Reflects on both sides of the surface.
//
// Parameters: eta, k (RGB, >= 0; default copper) or a normal-incidence reflectance, widths
// alpha_x, alpha_y (default 0, smooth);
// scene files give roughness in [0, 1] with alpha = sqrt(roughness).
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/frame.h"
#include "materials/bsdf_sample.h"
#include "materials/fresnel.h"
#include "materials/metal_ior.h"
#include "materials/trowbridge_reitz.h"

namespace tray {

static_assert(kMetals[3].name == "Cu");

// A conductor given by its normal-incidence reflectance r instead of eta and k (as pbrt-v4's
// "reflectance" parameter): eta = 1 and k = 2 sqrt(r) / sqrt(1 - r), whose Fresnel reflectance
// at normal incidence is r ((1 - eta)^2 + k^2) / ((1 + eta)^2 + k^2) = k^2 / (4 + k^2).
inline Rgb conductor_k_of_reflectance(Rgb r) {
  auto k = [](float v) {
    v = std::clamp(v, 0.0f, 0.9999f);
    return 2 * std::sqrt(v) / std::sqrt(1 - v);
  };
  return Rgb(k(r.r), k(r.g), k(r.b));
}

struct Conductor {
  Rgb eta = kMetals[3].eta, k = kMetals[3].k;  // copper
  TrowbridgeReitz distribution{};

  // The conductor of normal-incidence reflectance r (a texture's value at a hit, say).
  void set_reflectance(Rgb r) {
    eta = Rgb(1.0f);
    k = conductor_k_of_reflectance(r);
  }

  uint8_t flags() const {
    return distribution.is_smooth() ? kLobeReflection | kLobeDelta : kLobeReflection | kLobeGlossy;
  }

  Rgb eval(Vec3 wo, Vec3 wi) const {
    if (distribution.is_smooth() || !same_hemisphere(wo, wi)) return Rgb(0.0f);
    if (wo.z < 0) {
      wo.z = -wo.z;
      wi.z = -wi.z;
    }
    Vec3 h = wo + wi;
    if (length_squared(h) == 0) return Rgb(0.0f);
    return value(wo, wi, normalize(h));
  }

  float pdf(Vec3 wo, Vec3 wi) const {
    if (distribution.is_smooth() || !same_hemisphere(wo, wi)) return 0;
    if (wo.z < 0) {
      wo.z = -wo.z;
      wi.z = -wi.z;
    }
    Vec3 h = wo + wi;
    if (length_squared(h) == 0) return 0;
    return density(wo, normalize(h));
  }

  std::optional<BsdfSample> sample(Vec3 wo, float /*uc*/, Vec2 u) const {
    if (wo.z == 0) return std::nullopt;
    bool below = wo.z < 0;
    if (below) wo.z = -wo.z;
    BsdfSample s;
    if (distribution.is_smooth()) {
      s = {reflect_z(wo), fresnel_conductor(wo.z, eta, k) / wo.z, 1.0f, flags()};
    } else {
      Vec3 m = distribution.sample_visible(wo, u);
      Vec3 wi = reflect(wo, m);
      if (wi.z <= 0) return std::nullopt;
      float p = density(wo, m);
      if (p == 0) return std::nullopt;
      s = {wi, value(wo, wi, m), p, flags()};
    }
    if (below) s.wi.z = -s.wi.z;
    return s;
  }

  // The reflectance at normal incidence.
  Rgb albedo_estimate() const { return fresnel_conductor(1.0f, eta, k); }

 private:
  // f for wo, wi above the surface and their half vector m.
  Rgb value(Vec3 wo, Vec3 wi, Vec3 m) const {
    float cos_o = wo.z, cos_i = wi.z;
    if (cos_o <= 0 || cos_i <= 0) return Rgb(0.0f);
    float dm = distribution.d(m) * distribution.g(wo, wi) / (4.0f * cos_o * cos_i);
    return fresnel_conductor(std::fabs(dot(wo, m)), eta, k) * dm;
  }
  // Density of the reflected direction for wo above the surface and half vector m.
  float density(Vec3 wo, Vec3 m) const {
    float wm = dot(wo, m);
    if (wm <= 0) return 0;
    return distribution.visible_pdf(wo, m) / (4.0f * wm);
  }
};

}  // namespace tray
