// The energy-normalised modified Phong BRDF (Lafortune & Willems 1994, "Using the modified Phong
// reflectance model for physically based rendering", KU Leuven report CW 197):
//
//   f(wo, wi) = ks (n + 2) / (2 pi) cos^n(alpha),   alpha = angle between wi and the mirror of wo
//
// (zero where cos(alpha) < 0). The factor (n + 2) / (2 pi) makes the directional albedo exactly
// ks at normal incidence and less elsewhere, so ks <= 1 conserves energy; f is symmetric in wo
// and wi (reciprocal).
//
// Sampling draws the cos^n lobe about the mirror direction, density (n + 1) / (2 pi) cos^n(alpha);
// directions below the surface are rejected (the sample fails), so pdf() integrates to the
// fraction of the lobe above the surface. Reflects on both sides of the surface.
//
// Parameters: specular colour ks (default 0.5, in [0, 1]), exponent n (default 20, > 0).
#pragma once
#include <optional>

#include "core/frame.h"
#include "core/warp.h"
#include "materials/bsdf_sample.h"
#include "materials/fresnel.h"

namespace tray {

struct Phong {
  Rgb specular{0.5f};
  float exponent = 20.0f;

  static constexpr uint8_t flags() { return kLobeReflection | kLobeGlossy; }

  Rgb eval(Vec3 wo, Vec3 wi) const {
    if (!same_hemisphere(wo, wi)) return Rgb(0.0f);
    float c = dot(reflect_z(wo), wi);
    if (c <= 0) return Rgb(0.0f);
    return specular * ((exponent + 2.0f) * kInv2Pi * std::pow(c, exponent));
  }
  float pdf(Vec3 wo, Vec3 wi) const {
    if (!same_hemisphere(wo, wi)) return 0;
    float c = dot(reflect_z(wo), wi);
    return c > 0 ? lobe_pdf(c) : 0.0f;
  }
  std::optional<BsdfSample> sample(Vec3 wo, float /*uc*/, Vec2 u) const {
    if (wo.z == 0) return std::nullopt;
    // Inverting the lobe's distribution of cos(alpha), whose CDF is cos^(n+1).
    float c = std::pow(u.x, 1.0f / (exponent + 1.0f));
    float s = safe_sqrt(1.0f - c * c), sin_phi, cos_phi;
    sincos_2pi(u.y, sin_phi, cos_phi);
    Frame lobe = Frame::from_normal(reflect_z(wo));
    Vec3 wi = lobe.to_world(Vec3(s * cos_phi, s * sin_phi, c));
    if (!same_hemisphere(wo, wi)) return std::nullopt;
    float p = lobe_pdf(c);
    if (p == 0) return std::nullopt;
    return BsdfSample{wi, specular * ((exponent + 2.0f) * kInv2Pi * std::pow(c, exponent)), p, flags()};
  }
  // The albedo at normal incidence, its largest value.
  Rgb albedo_estimate() const { return specular; }

 private:
  float lobe_pdf(float cos_alpha) const { return (exponent + 1.0f) * kInv2Pi * std::pow(cos_alpha, exponent); }
};

}  // namespace tray
