// Spot light: a point light at p shining along `direction` inside a cone, with intensity I at
// the centre, full up to cos_falloff_start and falling smoothly (smoothstep of the cosine, as
// pbrt-v4 sec. 12.2.1) to zero at cos_total_width.
#pragma once
#include <optional>

#include "core/math.h"
#include "lights/light_sample.h"

namespace tray {

struct SpotLight {
  Vec3 p;
  Vec3 direction;  // unit
  Rgb intensity;
  float cos_falloff_start, cos_total_width;

  float falloff(float cos_t) const {
    if (cos_t >= cos_falloff_start) return 1;
    if (cos_t <= cos_total_width) return 0;
    float t = (cos_t - cos_total_width) / (cos_falloff_start - cos_total_width);
    return t * t * (3 - 2 * t);
  }
  std::optional<LightSample> sample_li(Vec3 ref, Vec2) const {
    Vec3 d = p - ref;
    float r2 = dot(d, d);
    if (r2 == 0) return std::nullopt;
    Vec3 wi = d / std::sqrt(r2);
    float f = falloff(dot(-wi, direction));
    if (f == 0) return std::nullopt;
    return LightSample{intensity * (f / r2), wi, p, Vec3(0.0f), 1.0f, true, false};
  }
  // The integral of the falloff over the sphere (pbrt-v4 eq. 12.3 in closed form).
  double power() const {
    return double(intensity.luminance()) * 2 * kPiD *
           ((1 - double(cos_falloff_start)) + (double(cos_falloff_start) - double(cos_total_width)) / 2);
  }
};

// Directional (distant) light: parallel light arriving along -direction, with irradiance E on a
// surface facing it.
struct DirectionalLight {
  Vec3 direction;  // unit: the direction the light travels
  Rgb irradiance;
  float scene_radius = 1;

  std::optional<LightSample> sample_li(Vec3, Vec2) const {
    return LightSample{irradiance, -direction, Vec3(0.0f), Vec3(0.0f), 1.0f, true, true};
  }
  double power() const { return double(irradiance.luminance()) * kPiD * double(scene_radius) * double(scene_radius); }
};

}  // namespace tray
