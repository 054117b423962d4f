// Constant environment: radiance L arrives from every direction. Sampled uniformly over the
// sphere of directions (density 1 / 4pi).
#pragma once
#include <optional>

#include "core/warp.h"
#include "lights/light_sample.h"

namespace tray {

struct ConstantInfiniteLight {
  Rgb L;
  float scene_radius = 1;  // set when the scene is built, for the light's power

  Rgb emitted(Vec3 /*direction*/) const { return L; }

  std::optional<LightSample> sample_li(Vec3, Vec2 u) const {
    Vec3 wi = square_to_uniform_sphere(u);
    return LightSample{L, wi, Vec3(0.0f), Vec3(0.0f), uniform_sphere_pdf(), false, true};
  }
  float pdf_li(Vec3) const { return uniform_sphere_pdf(); }
  double power() const { return double(L.luminance()) * 4 * kPiD * kPiD * double(scene_radius) * double(scene_radius); }
};

}  // namespace tray
