#include "core/warp.h"

namespace tray {

namespace {

// sin and cos on [-pi/4, pi/4] from their Taylor polynomials to degrees 9 and 10 (truncation
// below 2e-9, under float rounding), inlined: the concentric map needs no wider range, and a
// libm call per BRDF sample was a measurable part of a render.
inline void sincos_quarter(float x, float& s, float& c) {
  float x2 = x * x;
  s = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880)))));
  c = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800)))));
}

}  // namespace

Vec2 square_to_disc_concentric(Vec2 u) {
  // Shirley and Chiu 1997: the square's rings map to the disc's circles. r is the coordinate
  // of larger magnitude, the angle pi/4 q / r from its axis; in the wedges around the y axis
  // the angle is pi/2 - phi, whose cosine and sine are phi's sine and cosine. Selects rather
  // than branches: which wedge a sample falls in is a coin toss.
  float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
  const bool x_wedge = std::fabs(ox) > std::fabs(oy);
  const float r = x_wedge ? ox : oy, q = x_wedge ? oy : ox;
  if (r == 0) return {0, 0};
  float s, c;
  sincos_quarter((kPi / 4.0f) * (q / r), s, c);
  return x_wedge ? Vec2(r * c, r * s) : Vec2(r * s, r * c);
}

Vec3 square_to_cosine_hemisphere(Vec2 u) {
  Vec2 d = square_to_disc_concentric(u);
  float z = safe_sqrt(1.0f - d.x * d.x - d.y * d.y);
  return {d.x, d.y, z};
}

Vec3 square_to_uniform_sphere(Vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = safe_sqrt(1.0f - z * z);
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 square_to_uniform_hemisphere(Vec2 u) {
  float z = u.x;
  float r = safe_sqrt(1.0f - z * z);
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 square_to_uniform_cone(Vec2 u, float cos_max) {
  float cos_t = (1.0f - u.x) + u.x * cos_max;
  float sin_t = safe_sqrt(1.0f - cos_t * cos_t);
  float phi = 2.0f * kPi * u.y;
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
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

}  // namespace tray
