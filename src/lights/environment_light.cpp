#include "lights/environment_light.h"

#include <algorithm>

#include "core/warp.h"

namespace tray {

std::shared_ptr<EnvironmentMap> EnvironmentLight::make_map(int width, int height, std::vector<Rgb> texels) {
  auto m = std::make_shared<EnvironmentMap>();
  m->width = width;
  m->height = height;
  m->texels = std::move(texels);
  std::vector<float> weight(size_t(width) * height);
  double sum_w = 0;
  Rgb acc(0.0f);
  double racc[3] = {0, 0, 0};
  for (int y = 0; y < height; ++y) {
    float sin_t = std::sin(kPi * (float(y) + 0.5f) / float(height));
    for (int x = 0; x < width; ++x) {
      const Rgb& c = m->texels[size_t(y) * width + x];
      weight[size_t(y) * width + x] = std::max(c.luminance(), 0.0f) * sin_t;
      for (int k = 0; k < 3; ++k) racc[k] += double(c[k]) * sin_t;
      sum_w += sin_t;
    }
  }
  m->average = Rgb(float(racc[0] / sum_w), float(racc[1] / sum_w), float(racc[2] / sum_w));
  m->distribution = Distribution2D(weight, width, height);
  (void)acc;
  return m;
}

Vec2 EnvironmentLight::direction_to_uv(Vec3 d) {
  float theta = safe_acos(d.y);
  float phi = fast_atan2(d.x, -d.z);
  float u = 0.5f + phi * kInv2Pi;
  return {std::clamp(u, 0.0f, kOneMinusEpsilon), std::clamp(theta * kInvPi, 0.0f, kOneMinusEpsilon)};
}

Vec3 EnvironmentLight::uv_to_direction(Vec2 uv) {
  float sin_t;
  return uv_to_direction(uv, sin_t);
}

Vec3 EnvironmentLight::uv_to_direction(Vec2 uv, float& sin_t) {
  // theta = pi v, a half turn of v; phi = 2 pi (u - 1/2), whose sine and cosine are those of
  // 2 pi u negated.
  float cos_t, s, c;
  sincos_2pi(0.5f * uv.y, sin_t, cos_t);
  sincos_2pi(uv.x, s, c);
  return {-sin_t * s, cos_t, sin_t * c};
}

Rgb EnvironmentLight::emitted(Vec3 world_dir, float* pdf) const {
  const Vec3 d = normalize(to_local.vector(world_dir));
  const Vec2 uv = direction_to_uv(d);
  if (pdf) *pdf = pdf_at(d, uv);
  int x = cell_index(uv.x, map->width), y = cell_index(uv.y, map->height);
  return map->texels[size_t(y) * map->width + x] * scale;
}

std::optional<LightSample> EnvironmentLight::sample_li(Vec3, Vec2 u) const {
  float pdf_uv;
  Vec2 uv = map->distribution.sample(u, pdf_uv);
  if (pdf_uv == 0) return std::nullopt;
  float sin_t;
  const Vec3 local = uv_to_direction(uv, sin_t);
  if (sin_t <= 0) return std::nullopt;
  Vec3 wi = normalize(to_world.vector(local));
  // Change of variables (u, v) -> direction: d omega = 2 pi^2 sin(theta) du dv.
  float pdf = pdf_uv / (2 * kPi * kPi * sin_t);
  int x = cell_index(uv.x, map->width), y = cell_index(uv.y, map->height);
  Rgb L = map->texels[size_t(y) * map->width + x] * scale;
  return LightSample{L, wi, Vec3(0.0f), Vec3(0.0f), pdf, false, true};
}

float EnvironmentLight::pdf_li(Vec3 world_dir) const {
  const Vec3 d = normalize(to_local.vector(world_dir));
  return pdf_at(d, direction_to_uv(d));
}

float EnvironmentLight::pdf_at(Vec3 d, Vec2 uv) const {
  float sin_t = safe_sqrt(1 - d.y * d.y);
  if (sin_t <= 0) return 0;
  return map->distribution.pdf(uv) / (2 * kPi * kPi * sin_t);
}

}  // namespace tray
