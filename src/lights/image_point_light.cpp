#include "lights/image_point_light.h"

#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "core/warp.h"

namespace tray {

Rgb ImagePointLight::intensity_toward(Vec3 w) const {
  if (!texels || width <= 0 || height <= 0 || !is_finite(w)) return Rgb(0.0f);
  Vec2 st;
  if (kind == Kind::kGoniometric) {
    st = sphere_to_square_equal_area(w);
  } else {
    constexpr float kHither = 1e-3f;  // pbrt's near plane: directions behind it get nothing
    if (!(w.z >= kHither)) return Rgb(0.0f);
    const float sx = w.x / w.z, sy = w.y / w.z;
    if (!(std::fabs(sx) <= window_x && std::fabs(sy) <= window_y)) return Rgb(0.0f);
    st = Vec2((sx + window_x) / (2 * window_x), (sy + window_y) / (2 * window_y));
  }
  const int x = std::clamp(int(st.x * float(width)), 0, width - 1), y = std::clamp(int(st.y * float(height)), 0, height - 1);
  return scale * (*texels)[size_t(y) * size_t(width) + size_t(x)];
}

double ImagePointLight::power() const {
  if (!texels || width <= 0 || height <= 0) return 0;
  double sum = 0;
  if (kind == Kind::kGoniometric) {
    // Every texel of an equal-area map covers 4 pi / (width height) steradians.
    for (const Rgb& v : *texels) sum += double(v.luminance());
    return sum * double(scale.luminance()) * 4 * kPiD / (double(width) * double(height));
  }
  // A texel of the window at (sx, sy) on the plane z = 1 covers dA cos^3(theta) steradians.
  const double dA = 4.0 * double(window_x) * double(window_y) / (double(width) * double(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double sx = (2 * (x + 0.5) / width - 1) * window_x, sy = (2 * (y + 0.5) / height - 1) * window_y;
      const double cos_t = 1 / std::sqrt(1 + sx * sx + sy * sy);
      sum += double((*texels)[size_t(y) * size_t(width) + size_t(x)].luminance()) * cos_t * cos_t * cos_t;
    }
  return sum * dA * double(scale.luminance());
}

Rgb ImagePointLight::max_intensity() const {
  Rgb m(0.0f);
  if (texels)
    for (const Rgb& v : *texels) m = Rgb(std::max(m.r, v.r), std::max(m.g, v.g), std::max(m.b, v.b));
  return m * scale;
}

}  // namespace tray
