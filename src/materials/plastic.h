// Plastic: a diffuse base under a clear dielectric coating of index eta. The smooth coating is
// the model of Mitsuba's "plastic" (Jakob, Mitsuba 0.6 documentation), the classical layer of
// Williams & Clapper 1953, "Multiple Internal Reflections in Photographic Color Prints" (JOSA
// 43(7)); the rough coating adds a GGX specular lobe to the same diffuse term (Mitsuba's
// "roughplastic" instead uses the rough interface's own transmittance, from precomputed tables).
//
// Light reaching the coating is reflected specularly with the Fresnel reflectance F; the rest,
// 1 - F(theta_i), enters, is scattered by the Lambertian base of albedo rho, and leaves with
// 1 - F(theta_o). Inside, light meets the coating again and is reflected back with the internal
// diffuse reflectance F_dr = 1 - (1 - F_dr,ext) / eta^2 (F_dr,ext the hemispherical average of F
// from outside), so the bounces between base and coating sum to rho / (1 - rho F_dr):
//
//   specular   smooth: Dirac mirror lobe of weight F(theta_o);
//              rough:  D(m) G F(wo.m) / (4 cos(theta_o) cos(theta_i)) (GGX, see conductor.h)
//   diffuse    (1 - F(theta_i)) (1 - F(theta_o)) rho / (pi eta^2 (1 - rho F_dr))
//
// The 1/eta^2 is the spread of radiance on leaving the denser coating. For the smooth coating the
// directional albedo is F_o + (1 - F_o) rho (1 - F_dr) / (1 - rho F_dr), exactly 1 for rho = 1
// (no loss). The rough coating keeps the smooth Fresnel transmittances in the diffuse term, an
// approximation that creates no energy but loses what the specular lobe loses to masking and to
// reflections below the horizon (for rho = 1: 0.5-3% at normal incidence for roughness 0.1-1,
// most of the light near grazing). Both terms are symmetric in wo and wi (reciprocal).
//
// Sampling picks the specular lobe with probability F_o / (F_o + (1 - F_o) d), d the average
// diffuse albedo of the layer, otherwise the cosine-weighted hemisphere; a smooth specular
// sample is a Dirac sample (pdf = that probability, f = F_o / cos(theta_i)), and eval and pdf
// cover only the diffuse lobe (plus the rough specular lobe). Reflects on both sides.
//
// Parameters: albedo rho (colour, default 0.5, in [0, 1]), eta (default 1.5, > 0), widths
// alpha_x, alpha_y (default 0, smooth); scene files give roughness with alpha = sqrt(roughness).
#pragma once
#include <optional>

#include "core/frame.h"
#include "core/warp.h"
#include "materials/bsdf_sample.h"
#include "materials/fresnel.h"
#include "materials/trowbridge_reitz.h"

namespace tray {

class Plastic {
 public:
  Plastic() : Plastic(Rgb(0.5f)) {}
  explicit Plastic(Rgb albedo, float eta = 1.5f, TrowbridgeReitz distribution = {})
      : m_albedo(albedo), m_eta(eta), m_distribution(distribution) {
    m_internal = 1.0f - (1.0f - fresnel_diffuse_reflectance(eta)) / (eta * eta);
    set_albedo(albedo);
  }

  Rgb albedo() const { return m_albedo; }
  // Changes the base's albedo (a texture's value at a hit, say), keeping the coating.
  void set_albedo(Rgb albedo) {
    m_albedo = albedo;
    m_diffuse_average = diffuse_albedo().average();
  }
  float eta() const { return m_eta; }
  const TrowbridgeReitz& distribution() const { return m_distribution; }
  // Changes the coating's roughness (a texture's value at a hit, say).
  void set_distribution(TrowbridgeReitz d) { m_distribution = d; }
  // Internal diffuse reflectance of the coating, F_dr.
  float internal_reflectance() const { return m_internal; }

  uint8_t flags() const {
    return kLobeReflection | kLobeDiffuse | (m_distribution.is_smooth() ? 0 : kLobeGlossy);
  }

  Rgb eval(Vec3 wo, Vec3 wi) const {
    if (!same_hemisphere(wo, wi)) return Rgb(0.0f);
    flip_up(wo, wi);
    return diffuse(wo, wi) + Rgb(specular(wo, wi));
  }

  float pdf(Vec3 wo, Vec3 wi) const {
    if (!same_hemisphere(wo, wi)) return 0;
    flip_up(wo, wi);
    float ps = specular_probability(wo.z);
    return (1.0f - ps) * wi.z * kInvPi + ps * specular_pdf(wo, wi);
  }

  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const {
    if (wo.z == 0) return std::nullopt;
    bool below = wo.z < 0;
    if (below) wo.z = -wo.z;
    float ps = specular_probability(wo.z);
    BsdfSample s;
    if (uc < ps && m_distribution.is_smooth()) {
      Vec3 wi = reflect_z(wo);
      s = {wi, Rgb(fresnel_dielectric(wo.z, m_eta) / wi.z), ps, kLobeReflection | kLobeDelta};
    } else {
      Vec3 wi;
      if (uc < ps) {
        wi = reflect(wo, m_distribution.sample_visible(wo, u));
        if (wi.z <= 0) return std::nullopt;
      } else {
        wi = square_to_cosine_hemisphere(u);
      }
      float p = (1.0f - ps) * wi.z * kInvPi + ps * specular_pdf(wo, wi);
      if (!(p > 0)) return std::nullopt;
      uint8_t lobe = kLobeReflection | (uc < ps ? kLobeGlossy : kLobeDiffuse);
      s = {wi, diffuse(wo, wi) + Rgb(specular(wo, wi)), p, lobe};
    }
    if (below) s.wi.z = -s.wi.z;
    return s;
  }

  // The directional albedo at normal incidence (of the smooth coating).
  Rgb albedo_estimate() const {
    float f0 = fresnel_dielectric(1.0f, m_eta);
    return Rgb(f0) + diffuse_albedo() * (1.0f - f0);
  }

 private:
  static void flip_up(Vec3& wo, Vec3& wi) {
    if (wo.z < 0) {
      wo.z = -wo.z;
      wi.z = -wi.z;
    }
  }

  // Fraction of the light entering the coating that comes back out: rho (1 - F_dr) / (1 - rho F_dr).
  Rgb diffuse_albedo() const {
    auto one = [&](float rho) { return rho * (1.0f - m_internal) / (1.0f - rho * m_internal); };
    return {one(m_albedo.r), one(m_albedo.g), one(m_albedo.b)};
  }

  float specular_probability(float cos_o) const {
    float f = fresnel_dielectric(cos_o, m_eta);
    float total = f + (1.0f - f) * m_diffuse_average;
    return total > 0 ? f / total : 0.5f;
  }

  // The remaining functions take wo and wi above the surface.
  Rgb diffuse(Vec3 wo, Vec3 wi) const {
    float t = (1.0f - fresnel_dielectric(wi.z, m_eta)) * (1.0f - fresnel_dielectric(wo.z, m_eta)) /
              (kPi * m_eta * m_eta);
    auto one = [&](float rho) { return t * rho / (1.0f - rho * m_internal); };
    return {one(m_albedo.r), one(m_albedo.g), one(m_albedo.b)};
  }

  float specular(Vec3 wo, Vec3 wi) const {
    if (m_distribution.is_smooth()) return 0;
    Vec3 h = wo + wi;
    if (length_squared(h) == 0 || wo.z <= 0 || wi.z <= 0) return 0;
    Vec3 m = normalize(h);
    return m_distribution.d(m) * m_distribution.g(wo, wi) * fresnel_dielectric(dot(wo, m), m_eta) /
           (4.0f * wo.z * wi.z);
  }

  float specular_pdf(Vec3 wo, Vec3 wi) const {
    if (m_distribution.is_smooth()) return 0;
    Vec3 h = wo + wi;
    if (length_squared(h) == 0 || wi.z <= 0) return 0;
    Vec3 m = normalize(h);
    float wm = dot(wo, m);
    return wm > 0 ? m_distribution.visible_pdf(wo, m) / (4.0f * wm) : 0.0f;
  }

  Rgb m_albedo;
  float m_eta;
  TrowbridgeReitz m_distribution;
  float m_internal = 0;          // F_dr
  float m_diffuse_average = 0;   // average of diffuse_albedo(), for the lobe choice
};

}  // namespace tray
