#include "core/warp.h"

#include <algorithm>

namespace tray {

Vec3 square_to_uniform_sphere(Vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = safe_sqrt(1.0f - z * z);
  float sin_phi, cos_phi;
  sincos_2pi(u.y, sin_phi, cos_phi);
  return {r * cos_phi, r * sin_phi, z};
}

Vec3 square_to_uniform_hemisphere(Vec2 u) {
  float z = u.x;
  float r = safe_sqrt(1.0f - z * z);
  float sin_phi, cos_phi;
  sincos_2pi(u.y, sin_phi, cos_phi);
  return {r * cos_phi, r * sin_phi, z};
}

Vec3 square_to_uniform_cone(Vec2 u, float cos_max) {
  float cos_t = (1.0f - u.x) + u.x * cos_max;
  float sin_t = safe_sqrt(1.0f - cos_t * cos_t);
  float sin_phi, cos_phi;
  sincos_2pi(u.y, sin_phi, cos_phi);
  return {sin_t * cos_phi, sin_t * sin_phi, cos_t};
}

Vec2 square_to_triangle(Vec2 u) {
  // Heitz 2019, "A Low-Distortion Map Between Triangle and Square".
  float b0, b1;
  if (u.y > u.x) {
    b0 = u.x / 2;
    b1 = u.y - b0;
  } else {
    b1 = u.y / 2;
    b0 = u.x - b1;
  }
  return {b0, b1};
}

Vec3 square_to_sphere_equal_area(Vec2 u) {
  // |x'| + |y'| = r are the square's diamonds, each the circle at height z = +-(1 - r^2) (the
  // outer ones, r > 1, mirrored to the lower hemisphere); the angle along a diamond is linear.
  float x = 2 * u.x - 1, y = 2 * u.y - 1;
  float a = std::fabs(x), b = std::fabs(y);
  float signed_distance = 1 - (a + b);
  float r = 1 - std::fabs(signed_distance);
  float phi = (r == 0 ? 1 : (b - a) / r + 1) * (kPi / 4);
  float z = std::copysign(1 - r * r, signed_distance);
  float s = r * safe_sqrt(2 - r * r);
  return {std::copysign(std::cos(phi), x) * s, std::copysign(std::sin(phi), y) * s, z};
}

Vec2 sphere_to_square_equal_area(Vec3 d) {
  float x = std::fabs(d.x), y = std::fabs(d.y), z = std::fabs(d.z);
  float r = safe_sqrt(1 - z);
  float a = std::max(x, y), b = std::min(x, y);
  float phi = a == 0 ? 0 : std::atan(b / a) * (2 / kPi);  // the angle within the octant, in [0, 1/2]
  if (x < y) phi = 1 - phi;
  float v = phi * r, u = r - v;
  if (d.z < 0) {
    std::swap(u, v);
    u = 1 - u;
    v = 1 - v;
  }
  u = std::copysign(u, d.x);
  v = std::copysign(v, d.y);
  return {0.5f * (u + 1), 0.5f * (v + 1)};
}

}  // namespace tray
