#include "media/cloud.h"

#include <algorithm>

#include "textures/noise.h"

namespace tray {

float CloudDensity::operator()(Vec3 p) const {
  Vec3 pp = p * frequency;
  if (wispiness > 0) {
    float amplitude = 0.05f * wispiness, scale = 10;
    for (int i = 0; i < 2; ++i) {
      pp += perlin_noise_gradient(pp * scale) * amplitude;
      amplitude *= 0.5f;
      scale *= 1.99f;
    }
  }
  float d = 0, weight = 0.5f, scale = 1;
  for (int i = 0; i < 5; ++i) {
    d += weight * perlin_noise(pp * scale);
    weight *= 0.5f;
    scale *= 1.99f;
  }
  d = std::clamp((1 - p.y) * 4.5f * density * d, 0.0f, 1.0f);
  d += 2 * std::max(0.0f, 0.5f - p.y);
  return std::clamp(d, 0.0f, 1.0f);
}

}  // namespace tray
