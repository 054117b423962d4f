// Point lights whose intensity varies with direction by an image: pbrt-v4's goniometric and
// projection lights (Pharr, Jakob and Humphreys, 4th ed., sec. 12.2.2 and 12.2.3).
//
// A goniometric light's image is a square equal-area octahedral map of the sphere of
// directions (the map of pbrt-v4's environment maps), its light frame's y and z swapped (a
// goniometric diagram's axis is +y); its intensity is I times the image's grey value (the mean
// of its three channels) toward the direction. A projection light is a slide projector: the
// image fills the window of a perspective projection along the frame's +z, `fov` wide across
// its shorter side; directions outside the window, or behind the light, get nothing. Both look
// up the texel nearest the direction, as pbrt does.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/transform.h"
#include "lights/light_sample.h"

namespace tray {

struct ImagePointLight {
  enum class Kind : uint8_t { kGoniometric, kProjection };
  Kind kind = Kind::kGoniometric;
  Vec3 p;
  Transform to_light;  // world space to the light's frame (its directions)
  Rgb scale{1.0f};     // times the image's value
  int width = 0, height = 0;
  std::shared_ptr<const std::vector<Rgb>> texels;  // row 0 at the top; grey for goniometric lights
  // Projection: the window [-x, x] x [-y, y] on the plane z = 1 (the shorter half-side is
  // tan(fov / 2)).
  float window_x = 1, window_y = 1;

  // The intensity toward the unit direction w of the light's frame.
  Rgb intensity_toward(Vec3 w) const;
  std::optional<LightSample> sample_li(Vec3 ref, Vec2) const {
    const Vec3 d = p - ref;
    const float r2 = dot(d, d);
    if (r2 == 0) return std::nullopt;
    const Vec3 wi = d / std::sqrt(r2);
    const Rgb I = intensity_toward(normalize(to_light.vector(-wi)));
    if (I.is_black()) return std::nullopt;
    return LightSample{I / r2, wi, p, Vec3(0.0f), 1.0f, true, false};
  }
  // The luminance of the emitted power: the intensity integrated over the sphere, texel by texel.
  double power() const;
  // The largest intensity in any direction, per channel.
  Rgb max_intensity() const;
};

}  // namespace tray
