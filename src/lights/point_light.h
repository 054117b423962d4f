// Isotropic point light of radiant intensity I (W/sr per channel) at position p. The radiance
// it sends to a point at distance r is the Dirac delta of intensity I / r^2.
#pragma once
#include <optional>

#include "geometry/surface.h"
#include "lights/light_sample.h"

namespace tray {

struct PointLight {
  Vec3 p;
  Rgb intensity;

  std::optional<LightSample> sample_li(Vec3 ref, Vec2) const {
    Vec3 d = p - ref;
    float r2 = dot(d, d);
    if (r2 == 0) return std::nullopt;
    return LightSample{intensity / r2, d / std::sqrt(r2), p, Vec3(0.0f), 1.0f, true, false};
  }
  double power() const { return double(intensity.luminance()) * 4 * kPiD; }
};

}  // namespace tray
