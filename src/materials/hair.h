// Hair: the fibre scattering model of Chiang, Bitterli, Tappan and Burley 2016, "A Practical and
// Controllable Hair and Fur Model for Production Path Tracing" (CGF 35(2)), as pbrt-v4 states it
// (PBR 4th ed., section 9.9), with the longitudinal terms of d'Eon, Francois, Hill, Letteri and
// Aubry 2011, "An Energy-Conserving Hair Reflectance Model" and their sampling by d'Eon, Marschner
// and Hanika 2013, "Importance Sampling for Physically-Based Hair Fibre Models".
//
// A fibre is a dielectric cylinder of index eta whose interior absorbs with sigma_a. Light leaves
// it after p internal paths: reflected (R, p = 0), transmitted twice (TT, 1), reflected inside
// once (TRT, 2), and all the longer ones together (3). In the local frame, x runs along the fibre
// (the surface's dp/du, which curves give along their length), and y, z span its cross-section,
// z the shading normal. A direction has a longitudinal angle theta (sin theta = w.x) and an
// azimuth phi in the (y, z) plane. The value is
//
//   f(wo, wi) |cos(wi)| = sum_p M_p(theta_o, theta_i) A_p(theta_o, h) N_p(phi_i - phi_o)
//
//   M_p  the longitudinal lobe of variance v_p (d'Eon 2011, eq. 7), from beta_m, about the
//        mirror direction tilted by the cuticle scales' angle alpha: -2 alpha for R, alpha for
//        TT, 4 alpha for TRT (Marschner et al. 2003); p = 3 untilted;
//   A_p  attenuation: Fresnel at the entry's angle, and the transmittance T = exp(-sigma_a 2
//        cos(gamma_t) / cos(theta_t)) of each crossing of the fibre (Chiang, eqs. 3-5);
//   N_p  azimuthal: a logistic of scale s (from beta_n) on [-pi, pi] about the exit azimuth
//        2 p gamma_t - 2 gamma_o + p pi of the fibre's geometry (Chiang, eqs. 6-8); 1 / (2 pi)
//        for p = 3.
//
// h, the offset across the fibre where the light enters (sin gamma_o), is a position on a curve
// of pbrt; on tray's fibres, which are tubes, it is where the shading normal lies around the
// fibre as seen from wo: the normal's azimuth is phi_o - gamma_o, so h = -cos(phi_o) = -wo.y /
// |(wo.y, wo.z)|. f therefore depends on wo beyond its angles, and is not reciprocal (as in
// pbrt, where h comes from the camera's side of the path). On other surfaces (ribbons, whose
// normal does not turn across them) h is set at each hit from the surface's v, -1 + 2 v, as
// pbrt-v4 sets it on every shape (set_offset; TextureBinding::kFibreOffset).
//
// Every M_p and N_p is normalised, and with sigma_a = 0 the A_p sum to 1: a lossless fibre
// reflects everything (the white furnace of the tests). Sampling chooses p with probability
// proportional to A_p's average, then samples M_p exactly (d'Eon 2013) and N_p by inverting the
// logistic's distribution; pdf is the mixture of the four, so f |cos| / pdf is 1 for a lossless
// fibre.
//
// Parameters: sigma_a (RGB, per unit of the fibre's radius, >= 0), eta (1.55), beta_m and beta_n
// (longitudinal and azimuthal roughness in (0, 1], default 0.3; below 0.001 taken as 0.001), alpha (the scales' tilt in
// degrees, default 2). A colour is turned into sigma_a by Chiang et al.'s eq. 9
// (sigma_a_from_colour), melanin concentrations by d'Eon 2011's absorption of the two pigments.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "core/vec.h"
#include "materials/bsdf_sample.h"

namespace tray {

struct Hair {
  Hair() : Hair(Rgb(0.0f)) {}
  explicit Hair(Rgb sigma_a, float eta = 1.55f, float beta_m = 0.3f, float beta_n = 0.3f, float alpha_degrees = 2.0f);

  // The absorption that gives a fibre the colour c (Chiang et al. 2016, eq. 9; for each
  // channel in (0, 1]) at azimuthal roughness beta_n.
  static Rgb sigma_a_from_colour(Rgb c, float beta_n);
  // Absorption of eumelanin and pheomelanin concentrations (d'Eon et al. 2011, as pbrt-v4).
  static Rgb sigma_a_from_melanin(float eumelanin, float pheomelanin);

  Rgb sigma_a() const { return m_sigma_a; }
  float eta() const { return m_eta; }
  float beta_m() const { return m_beta_m; }
  float beta_n() const { return m_beta_n; }
  // A textured colour (TextureBinding::kReflectance) sets sigma_a by sigma_a_from_colour.
  void set_reflectance(Rgb c) { m_sigma_a = sigma_a_from_colour(c, m_beta_n); }
  // The offset h in [-1, 1] across the fibre, instead of the one the normal gives.
  void set_offset(float h) { m_h = std::isnan(h) ? h : std::clamp(h, -1.0f, 1.0f); }

  uint8_t flags() const { return kLobeReflection | kLobeTransmission | kLobeGlossy; }
  Rgb eval(Vec3 wo, Vec3 wi) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const;
  // The A_p summed for light along the normal (h = 0, theta_o = 0).
  Rgb albedo_estimate() const;

  // The fibre's parts seen from wo (public for the tests).
  struct Geometry {
    float sin_theta_o, cos_theta_o, phi_o, gamma_o, gamma_t, h;
    std::array<Rgb, 4> ap;  // A_0 .. A_3
  };
  Geometry geometry(Vec3 wo) const;

 private:
  // The tilted longitudinal angle of lobe p: (sin, cos) of theta_o rotated by the scales.
  void tilted(int p, float sin_o, float cos_o, float& sin_p, float& cos_p) const;
  // Each lobe's probability, the average of its A_p over the four.
  static std::array<float, 4> lobe_probabilities(const Geometry& g);
  float mixture_pdf(const Geometry& g, const std::array<float, 4>& prob, Vec3 wi) const;
  Rgb value(const Geometry& g, Vec3 wi) const;  // eval, with wo's part computed

  Rgb m_sigma_a;
  float m_eta, m_beta_m, m_beta_n;
  float m_h = std::numeric_limits<float>::quiet_NaN();  // NaN: from the normal
  std::array<float, 4> m_v;  // M_p's variances
  float m_s;                 // N_p's logistic scale
  std::array<float, 3> m_sin_2k_alpha, m_cos_2k_alpha;  // of alpha, 2 alpha, 4 alpha
};

}  // namespace tray
