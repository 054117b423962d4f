// Diffuse reflection and transmission (pbrt-v4's DiffuseTransmissionBxDF, for thin sheets such
// as leaves, paper and lamp shades): f = reflectance / pi toward the side light came from,
// transmittance / pi through to the other side. A sample reflects or transmits with
// probability in proportion to the two colours' averages, each from the cosine-weighted
// hemisphere of its side, so that f cos / pdf is the chosen colour over its probability.
#pragma once
#include <optional>

#include "core/frame.h"
#include "core/warp.h"
#include "materials/bsdf_sample.h"

namespace tray {

struct DiffuseTransmission {
  Rgb reflectance{0.25f};
  Rgb transmittance{0.25f};

  static constexpr uint8_t flags() { return kLobeReflection | kLobeTransmission | kLobeDiffuse; }

  // The probability of sampling reflection (0.5 when both colours are black).
  float reflect_probability() const {
    float r = reflectance.average(), t = transmittance.average();
    return r + t > 0 ? r / (r + t) : 0.5f;
  }
  Rgb eval(Vec3 wo, Vec3 wi) const { return (same_hemisphere(wo, wi) ? reflectance : transmittance) * kInvPi; }
  float pdf(Vec3 wo, Vec3 wi) const {
    const float pr = reflect_probability();
    return (same_hemisphere(wo, wi) ? pr : 1 - pr) * std::fabs(wi.z) * kInvPi;
  }
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const {
    if (wo.z == 0) return std::nullopt;
    const float pr = reflect_probability();
    const bool reflect = uc < pr;
    Vec3 wi = square_to_cosine_hemisphere(u);
    // Reflection stays on wo's side of the surface, transmission crosses to the other.
    if ((wo.z < 0) == reflect) wi.z = -wi.z;
    float p = (reflect ? pr : 1 - pr) * std::fabs(wi.z) * kInvPi;
    if (p == 0) return std::nullopt;
    return BsdfSample{wi, (reflect ? reflectance : transmittance) * kInvPi, p,
                      uint8_t((reflect ? kLobeReflection : kLobeTransmission) | kLobeDiffuse)};
  }
  Rgb albedo_estimate() const { return reflectance + transmittance; }
};

}  // namespace tray
