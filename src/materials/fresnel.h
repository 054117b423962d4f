// Reflection and refraction of directions, and the Fresnel equations for unpolarised light, used
// by the specular and microfacet models.
//
// Directions point away from the surface (core/frame.h). An index of refraction `eta` is always
// relative: the index on the side the normal points away from (the inside), divided by the index
// on the side it points to (the outside). A cosine below zero means the light arrives from the
// inside, and the functions then use 1/eta.
//
// Dielectric: the exact Fresnel equations for s- and p-polarised waves, averaged (Born & Wolf,
// "Principles of Optics", section 1.5). Conductor: the same equations with a complex index
// eta + i k, which are exact for an absorbing medium seen from a non-absorbing one (pbrt-v4,
// section 9.3.6), written in real arithmetic.
#pragma once
#include <cmath>
#include <optional>

#include "core/math.h"
#include "core/vec.h"

namespace tray {

// The mirror image of w about the unit normal n (both pointing away from the surface).
inline Vec3 reflect(Vec3 w, Vec3 n) { return n * (2.0f * dot(w, n)) - w; }

// The mirror image of w about the local z axis.
inline Vec3 reflect_z(Vec3 w) { return {-w.x, -w.y, w.z}; }

// The direction refracted from w through the interface of normal n and relative index eta (see
// above), by Snell's law; nothing under total internal reflection. w may lie on either side of n.
inline std::optional<Vec3> refract(Vec3 w, Vec3 n, float eta) {
  float cos_i = dot(w, n);
  if (cos_i < 0) {
    eta = 1.0f / eta;
    cos_i = -cos_i;
    n = -n;
  }
  float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return std::nullopt;
  float cos_t = std::sqrt(1.0f - sin2_t);
  // Tangential part shrinks by 1/eta and flips side; the normal part is -cos_t along n.
  return -w / eta + n * (cos_i / eta - cos_t);
}

// The relative index seen by light arriving with cosine cos_i: eta from outside, 1/eta inside.
inline float relative_eta(float cos_i, float eta) { return cos_i >= 0 ? eta : 1.0f / eta; }

// Fresnel reflectance of a dielectric interface for unpolarised light; 1 under total internal
// reflection.
inline float fresnel_dielectric(float cos_i, float eta) {
  cos_i = clamp(cos_i, -1.0f, 1.0f);
  if (cos_i < 0) {
    eta = 1.0f / eta;
    cos_i = -cos_i;
  }
  float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  float cos_t = safe_sqrt(1.0f - sin2_t);
  float r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  float r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (r_s * r_s + r_p * r_p);
}

// Fresnel reflectance of a conductor of complex index eta + i k (k >= 0) seen from outside, for
// unpolarised light; cos_i in [0, 1]. The complex equations reduced to real arithmetic: with
// a^2 + b^2 = |eta^2 - k^2 - sin^2 + 2 i eta k| and a = Re sqrt(eta^2 - k^2 - sin^2 + 2 i eta k)
// (Born & Wolf, section 14.2; the form of pbrt-v3's FrConductor), R_s and R_p follow without
// complex division, whose library routine took a tenth of a metal scene's time. Within 3e-7 of
// the complex equations in double precision (tests/materials/conductor_test.cpp).
inline float fresnel_conductor(float cos_i, float eta, float k) {
  const float c = clamp(cos_i, 0.0f, 1.0f);
  const float c2 = c * c, s2 = 1.0f - c2;
  const float eta2 = eta * eta, k2 = k * k;
  const float t0 = eta2 - k2 - s2;
  const float a2b2 = std::sqrt(t0 * t0 + 4.0f * eta2 * k2);
  // a^2 = (a2b2 + t0) / 2, which cancels when t0 < 0 (strong absorption, or eta < 1): there
  // the same value as 2 eta^2 k^2 / (a2b2 - t0), since (a2b2 + t0)(a2b2 - t0) = 4 eta^2 k^2.
  const float a = t0 < 0 ? std::sqrt(2.0f * eta2 * k2 / (a2b2 - t0)) : std::sqrt(0.5f * (a2b2 + t0));
  const float t1 = a2b2 + c2, t2 = 2.0f * c * a;
  const float r_s = t1 + t2 > 0 ? (t1 - t2) / (t1 + t2) : 1.0f;
  const float t3 = c2 * a2b2 + s2 * s2, t4 = t2 * s2;
  const float r_p = t3 + t4 > 0 ? r_s * (t3 - t4) / (t3 + t4) : r_s;
  return 0.5f * (r_s + r_p);
}

// Per channel.
inline Rgb fresnel_conductor(float cos_i, Rgb eta, Rgb k) {
  return {fresnel_conductor(cos_i, eta.r, k.r), fresnel_conductor(cos_i, eta.g, k.g),
          fresnel_conductor(cos_i, eta.b, k.b)};
}

// Hemispherical average of the dielectric reflectance for light arriving from outside,
// 2 * integral over [0, 1] of F(mu) mu dmu (the "diffuse Fresnel reflectance"), by the midpoint
// rule; meant for set-up, not the hot path.
inline float fresnel_diffuse_reflectance(float eta, int steps = 1024) {
  double sum = 0;
  for (int i = 0; i < steps; ++i) {
    double mu = (i + 0.5) / steps;
    sum += 2.0 * mu * fresnel_dielectric(float(mu), eta);
  }
  return float(sum / steps);
}

}  // namespace tray
