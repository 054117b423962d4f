// Warps from the unit square to common domains, each with its density with respect to the
// measure of the target domain (area for discs and triangles, solid angle for directions).
// Formulas follow Pharr, Jakob, Humphreys, "Physically Based Rendering", 4th ed., ch. A.5.
#pragma once
#include <cmath>

#include "core/math.h"
#include "core/vec.h"

namespace tray {

// sin and cos on [-pi/4, pi/4] from their Taylor polynomials to degrees 9 and 10 (truncation
// below 2e-9, under float rounding), inlined: the concentric map needs no wider range, and a
// libm call per BRDF sample was a measurable part of a render.
inline void sincos_quarter(float x, float& s, float& c) {
  float x2 = x * x;
  s = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880)))));
  c = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800)))));
}

// sin and cos of 2 pi u for u in [0, 1], inlined and without branches: the nearest quarter
// turn k, sincos_quarter of what is left (4u - k is exact), then turned by k quarters with
// selects. Within 1e-7 of sin and cos of the exact angle (libm's of 2 pi u rounded to a float
// are up to 4e-7 off); the sampling routines call it for the azimuth of every direction they draw.
inline void sincos_2pi(float u, float& s, float& c) {
  const float t = 4.0f * u;
  const int k = int(t + 0.5f);  // t >= 0: truncation is the floor
  float s0, c0;
  sincos_quarter((t - float(k)) * (kPi / 2.0f), s0, c0);
  const bool odd = k & 1;
  const float sa = odd ? c0 : s0, ca = odd ? s0 : c0;
  s = (k & 2) ? -sa : sa;        // quarters 2 and 3: sin < 0
  c = ((k + 1) & 2) ? -ca : ca;  // quarters 1 and 2: cos < 0
}

// Shirley-Chiu concentric map (1997) to the unit disc; density 1/pi. Inline, as the
// cosine-weighted hemisphere below: one of them runs at every diffuse path vertex.
inline Vec2 square_to_disc_concentric(Vec2 u) {
  // The square's rings map to the disc's circles. r is the coordinate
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

inline float disc_pdf() { return kInvPi; }

// Cosine-weighted hemisphere around +z (Malley's method); density cos(theta)/pi.
inline Vec3 square_to_cosine_hemisphere(Vec2 u) {
  Vec2 d = square_to_disc_concentric(u);
  float z = safe_sqrt(1.0f - d.x * d.x - d.y * d.y);
  return {d.x, d.y, z};
}

inline float cosine_hemisphere_pdf(Vec3 w) { return w.z > 0 ? w.z * kInvPi : 0.0f; }

// Uniform directions on the sphere; density 1/(4 pi).
Vec3 square_to_uniform_sphere(Vec2 u);
inline float uniform_sphere_pdf() { return kInv4Pi; }

// Uniform directions on the hemisphere around +z; density 1/(2 pi).
Vec3 square_to_uniform_hemisphere(Vec2 u);
inline float uniform_hemisphere_pdf(Vec3 w) { return w.z > 0 ? kInv2Pi : 0.0f; }

// Uniform directions in the cone around +z with cos(theta) >= cos_max; density
// 1/(2 pi (1 - cos_max)).
Vec3 square_to_uniform_cone(Vec2 u, float cos_max);
inline float uniform_cone_pdf(float cos_max) { return 1.0f / (2.0f * kPi * (1.0f - cos_max)); }

// The equal-area octahedral map between the unit square and the sphere (Clarberg 2008, "Fast
// Equal-Area Mapping of the (Hemi)Sphere using SIMD"), as pbrt-v4 uses it for environment maps
// and its spherical camera: the square's centre is +z, its corners -z, the diamond between its
// edges' midpoints the equator; uniform density 1/(4 pi). sphere_to_square is its inverse.
Vec3 square_to_sphere_equal_area(Vec2 u);
Vec2 sphere_to_square_equal_area(Vec3 d);

// Uniform barycentrics (b0, b1) on a triangle (Heitz 2019's low-distortion map); the density is
// 1/area in the triangle's own measure.
Vec2 square_to_triangle(Vec2 u);

}  // namespace tray
