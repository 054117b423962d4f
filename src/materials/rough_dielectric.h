// A rough dielectric interface (frosted glass): the microfacet BSDF of Walter, Marschner, Li,
// Torrance 2007, "Microfacet Models for Refraction through Rough Surfaces", with the
// Trowbridge-Reitz (GGX) distribution, height-correlated Smith masking-shadowing and sampling of
// visible normals (Heitz 2018; materials/trowbridge_reitz.h).
//
// eta is the index of the inside over that of the outside, as for Dielectric; wo.z < 0 means the
// viewer is inside. With eta' the index on wi's side over that on wo's side (1 for reflection),
// the generalised half vector is m = normalize(wo + eta' wi), turned to the upper hemisphere, and
// (Walter et al. eqs. 20 and 21, F the dielectric Fresnel reflectance at wo.m)
//
//   reflection    f = D(m) G F / (4 |cos(theta_o) cos(theta_i)|)
//   refraction    f = D(m) G (1 - F) |wi.m| |wo.m| / (|cos(theta_o) cos(theta_i)| (wi.m + wo.m/eta')^2)
//                     / eta'^2
//
// where the last factor 1/eta'^2 is the change of radiance across the interface (see
// dielectric.h). Microfacets seen from the back by wo or wi contribute nothing. Sampling draws a
// visible normal m for wo, then reflects with probability F(wo.m) (using uc) or refracts; the
// densities are D_wo(m) / (4 |wo.m|) F and D_wo(m) |wi.m| / (wi.m + wo.m/eta')^2 (1 - F), and
// samples that end on the wrong side of the surface are rejected. Because of the 1/eta'^2 the BSDF
// is not symmetric; instead f(wo, wi) / eta_o^2 = f(wi, wo) / eta_i^2 with eta_o, eta_i the
// indices on the sides of wo and wi (generalised reciprocity, Veach 1997, section 5.2).
//
// When both widths are below 1e-3 it behaves as the smooth Dielectric, and so it does when eta is
// within 1e-3 of 1: an index-matched interface is invisible, and refraction through any
// microfacet continues straight on (a Dirac lobe that the rough form cannot represent).
//
// Parameters: eta (default 1.5, > 0), widths alpha_x, alpha_y (default 0.1); scene files give
// roughness in [0, 1] with alpha = sqrt(roughness).
#pragma once
#include <optional>

#include "core/frame.h"
#include "materials/bsdf_sample.h"
#include "materials/dielectric.h"
#include "materials/fresnel.h"
#include "materials/trowbridge_reitz.h"

namespace tray {

struct RoughDielectric {
  float eta = 1.5f;
  TrowbridgeReitz distribution{0.1f, 0.1f};
  Rgb transmittance{1.0f};  // multiplies every refraction, as Dielectric's

  uint8_t flags() const { return kLobeReflection | kLobeTransmission | (is_dirac() ? kLobeDelta : kLobeGlossy); }

  // True when it behaves as the smooth Dielectric.
  bool is_dirac() const { return distribution.is_smooth() || std::fabs(eta - 1.0f) < 1e-3f; }

  Rgb eval(Vec3 wo, Vec3 wi) const {
    Geometry g;
    if (!geometry(wo, wi, g)) return Rgb(0.0f);
    return g.reflection ? Rgb(value(wo, wi, g)) : transmittance * value(wo, wi, g);
  }

  // With `only` one lobe, the density of sampling that lobe alone (zero for the other's
  // directions).
  float pdf(Vec3 wo, Vec3 wi, Lobes only = Lobes::kBoth) const {
    Geometry g;
    if (!geometry(wo, wi, g)) return 0;
    if (only != Lobes::kBoth && g.reflection != (only == Lobes::kReflection)) return 0;
    return density(wo, g, only);
  }

  // With `only` one lobe, that lobe is taken whatever the Fresnel reflectance.
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u, Lobes only = Lobes::kBoth) const {
    if (is_dirac()) return Dielectric{eta, false, transmittance}.sample(wo, uc, u, only);
    if (wo.z == 0) return std::nullopt;
    Vec3 m = distribution.sample_visible(wo, u);
    float f = fresnel_dielectric(dot(wo, m), eta);
    const float p_r = only == Lobes::kBoth ? f : only == Lobes::kReflection ? 1.0f : 0.0f;
    Vec3 wi;
    uint8_t lobe;
    if (uc < p_r) {
      wi = reflect(wo, m);
      lobe = kLobeReflection | kLobeGlossy;
      if (!same_hemisphere(wo, wi)) return std::nullopt;
    } else {
      auto t = refract(wo, m, eta);
      if (!t) return std::nullopt;
      wi = *t;
      lobe = kLobeTransmission | kLobeGlossy;
      if (wo.z * wi.z >= 0) return std::nullopt;
    }
    // Value and density from the half vector of (wo, wi), as eval and pdf compute them.
    Geometry g;
    if (!geometry(wo, wi, g)) return std::nullopt;
    float p = density(wo, g, only);
    if (p == 0) return std::nullopt;
    return BsdfSample{wi, g.reflection ? Rgb(value(wo, wi, g)) : transmittance * value(wo, wi, g), p, lobe};
  }

  // Glass reflects or transmits everything (less what multiple scattering loses).
  Rgb albedo_estimate() const { return Rgb(1.0f); }

 private:
  // The configuration of a pair of directions.
  struct Geometry {
    Vec3 m;           // generalised half vector, m.z > 0
    float wo_m, wi_m;  // dot products with m
    float etap;        // index on wi's side over index on wo's side (1 for reflection)
    float fresnel;     // F(wo.m)
    bool reflection;
  };

  bool geometry(Vec3 wo, Vec3 wi, Geometry& g) const {
    if (is_dirac() || wo.z == 0 || wi.z == 0) return false;
    g.reflection = wo.z * wi.z > 0;
    g.etap = g.reflection ? 1.0f : relative_eta(wo.z, eta);
    Vec3 h = wo + wi * g.etap;
    if (length_squared(h) == 0) return false;
    g.m = normalize(h);
    if (g.m.z < 0) g.m = -g.m;
    if (g.m.z == 0) return false;
    g.wo_m = dot(wo, g.m);
    g.wi_m = dot(wi, g.m);
    // Both directions must see the front of the microfacet from their own side.
    if (g.wo_m * wo.z <= 0 || g.wi_m * wi.z <= 0) return false;
    g.fresnel = fresnel_dielectric(g.wo_m, eta);
    return true;
  }

  float value(Vec3 wo, Vec3 wi, const Geometry& g) const {
    float dg = distribution.d(g.m) * distribution.g(wo, wi);
    float cos2 = std::fabs(wo.z * wi.z);
    if (g.reflection) return dg * g.fresnel / (4.0f * cos2);
    float denom = sqr(g.wi_m + g.wo_m / g.etap) * cos2;
    return dg * (1.0f - g.fresnel) * std::fabs(g.wi_m * g.wo_m) / denom / (g.etap * g.etap);
  }

  // The lobe's probability F or 1 - F is left out when it is sampled alone.
  float density(Vec3 wo, const Geometry& g, Lobes only = Lobes::kBoth) const {
    float pm = distribution.visible_pdf(wo, g.m);
    const bool both = only == Lobes::kBoth;
    if (g.reflection) return pm / (4.0f * std::fabs(g.wo_m)) * (both ? g.fresnel : 1.0f);
    return pm * std::fabs(g.wi_m) / sqr(g.wi_m + g.wo_m / g.etap) * (both ? 1.0f - g.fresnel : 1.0f);
  }
};

}  // namespace tray
