// A smooth dielectric interface (glass, water): Dirac reflection and refraction, in proportions
// given by the exact Fresnel reflectance F for unpolarised light (materials/fresnel.h).
//
// eta is the index of refraction of the inside (the side the shading normal points away from)
// over that of the outside, whose index is 1. wo.z > 0 means the viewer is outside and light
// refracts into the inside; wo.z < 0 means the viewer is inside, where the relative index is
// 1/eta and total internal reflection (F = 1) happens beyond the critical angle asin(1/eta).
//
// sample() chooses reflection with probability F using uc, refraction otherwise (Snell's law).
// Dirac lobes are returned with pdf = the probability of the chosen lobe and f such that the
// integrator's weight f |cos(wi)| / pdf is the lobe's physical weight:
//   reflection   pdf = F,      f = F / |cos(wi)|                  weight 1
//   refraction   pdf = 1 - F,  f = (1 - F) / (eta'^2 |cos(wi)|)   weight 1 / eta'^2
// where eta' is the index on wi's side over the index on wo's side. The 1/eta'^2 is the change
// of radiance across the interface (radiance / index^2 is invariant along a ray): radiance that
// leaves the glass toward a viewer outside is scaled by 1/eta^2, radiance that enters it toward
// a viewer inside by eta^2. The flux is conserved: F + (1 - F) = 1.
//
// With `thin` set, the surface is a thin sheet (a window pane): light enters and leaves through
// two parallel faces, so it passes straight through (wi = -wo) and the reflectance sums the
// inter-reflections inside the sheet, R' = R + T^2 R / (1 - R^2) = 2R / (1 + R) with T = 1 - R,
// leaving T' = 1 - R' transmitted (no change of radiance: both sides are outside).
//
// Parameters: eta (default 1.5, > 0), thin (default false), and transmittance (default 1), a
// colour in [0, 1] that every refraction multiplies (tinted glass: a closed object tints the
// light that crosses it twice, once at each crossing of its surface). Both sides follow from
// the sign of wo.z, so the shading normal must point outward.
#pragma once
#include <optional>

#include "core/frame.h"
#include "materials/bsdf_sample.h"
#include "materials/fresnel.h"

namespace tray {

struct Dielectric {
  float eta = 1.5f;
  bool thin = false;
  Rgb transmittance{1.0f};

  static constexpr uint8_t flags() { return kLobeReflection | kLobeTransmission | kLobeDelta; }

  Rgb eval(Vec3, Vec3) const { return Rgb(0.0f); }
  float pdf(Vec3, Vec3) const { return 0; }

  // With `only` one lobe, that lobe is taken with probability 1 (none if it carries no light).
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 /*u*/, Lobes only = Lobes::kBoth) const {
    if (wo.z == 0) return std::nullopt;
    float r = reflectance(wo.z);
    float t = 1.0f - r;
    const float p_r = only == Lobes::kBoth ? r : only == Lobes::kReflection ? 1.0f : 0.0f;
    if (uc < p_r) {
      if (r == 0) return std::nullopt;
      Vec3 wi = reflect_z(wo);
      return BsdfSample{wi, Rgb(r / std::fabs(wi.z)), p_r, kLobeReflection | kLobeDelta};
    }
    if (t == 0) return std::nullopt;
    const float p_t = 1.0f - p_r;
    if (thin) return BsdfSample{-wo, transmittance * (t / std::fabs(wo.z)), p_t, kLobeTransmission | kLobeDelta};
    auto wi = refract(wo, Vec3(0, 0, 1), eta);
    if (!wi || wi->z == 0) return std::nullopt;
    float etap = relative_eta(wo.z, eta);
    return BsdfSample{*wi, transmittance * (t / (etap * etap * std::fabs(wi->z))), p_t, kLobeTransmission | kLobeDelta};
  }

  // Reflected fraction of the flux arriving along a direction of cosine cos_o (either side).
  float reflectance(float cos_o) const {
    // A thin sheet has the outside on both faces.
    float r = fresnel_dielectric(thin ? std::fabs(cos_o) : cos_o, eta);
    return thin && r < 1.0f ? 2.0f * r / (1.0f + r) : r;
  }

  // Glass reflects or transmits everything.
  Rgb albedo_estimate() const { return Rgb(1.0f); }
};

}  // namespace tray
