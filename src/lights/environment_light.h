// An environment map: radiance arriving from every direction, read from an equirectangular
// (latitude-longitude) image, importance-sampled by a piecewise-constant 2D distribution of
// its luminance times sin(theta) (pbrt-v4 sec. 12.5.2, with the lat-long parameterisation of
// pbrt-v3 sec. 14.2.4).
//
// Mapping, in the light's own frame (the scene's `rotation` turns it): +y is up; the pixel
// column u in [0, 1) is the azimuth phi = 2 pi (u - 0.5) measured from -z toward +x, the row
// v in [0, 1) the polar angle theta = pi v from +y. The centre of the image looks along -z.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "core/distribution.h"
#include "core/math.h"
#include "core/transform.h"
#include "lights/light_sample.h"

namespace tray {

struct EnvironmentMap {
  int width = 0, height = 0;
  std::vector<Rgb> texels;  // row-major from the top (theta = 0)
  Distribution2D distribution;
  Rgb average;              // mean radiance over the sphere (solid-angle weighted)
};

struct EnvironmentLight {
  std::shared_ptr<const EnvironmentMap> map;  // shared: copies of the light share the pixels
  Transform to_world;                          // light frame -> world (a rotation)
  Transform to_local;                          // its inverse
  float scale = 1;
  float scene_radius = 1;

  // Builds the map and its sampling distribution from linear RGB pixels.
  static std::shared_ptr<EnvironmentMap> make_map(int width, int height, std::vector<Rgb> texels);

  Rgb emitted(Vec3 world_dir) const { return emitted(world_dir, nullptr); }
  // The radiance and, when pdf is not null, pdf_li(world_dir) into *pdf: the direction's cell
  // found once for both (an inverse cosine and tangent, which a ray that escapes needs for its
  // MIS weight as well).
  Rgb emitted(Vec3 world_dir, float* pdf) const;
  std::optional<LightSample> sample_li(Vec3 ref, Vec2 u) const;
  float pdf_li(Vec3 world_dir) const;
  double power() const {
    return double(map->average.luminance()) * double(scale) * 4 * kPiD * kPiD * double(scene_radius) * double(scene_radius);
  }

  // The (u, v) image coordinates of a light-frame direction and back.
  static Vec2 direction_to_uv(Vec3 d);
  static Vec3 uv_to_direction(Vec2 uv);
  static Vec3 uv_to_direction(Vec2 uv, float& sin_theta);  // also sin(theta) = sin(pi v)

 private:
  // pdf_li of the light-frame direction d, whose image coordinates are uv.
  float pdf_at(Vec3 d, Vec2 uv) const;
};

}  // namespace tray
