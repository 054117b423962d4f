#include "materials/measured.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/math.h"

namespace tray {

namespace {

float theta_to_u(float theta) { return std::sqrt(std::max(0.0f, theta) * (2 * kInvPi)); }
float phi_to_u(float phi) { return (phi + kPi) * (0.5f * kInvPi); }
float u_to_theta(float u) { return u * u * (0.5f * kPi); }
float u_to_phi(float u) { return (2 * u - 1) * kPi; }
// atan2 rather than acos, which loses digits near the pole, where the tables' u = sqrt(theta)
// is steepest.
float theta_of(Vec3 w) { return std::atan2(std::sqrt(w.x * w.x + w.y * w.y), w.z); }

// What eval, pdf and sample share: wo's angles and place on the square, and wm's.
struct Geometry {
  float params[2];  // phi_o, theta_o
  Vec2 u_wo, u_wm;
  float sin_theta_m;
};

Geometry geometry(const MeasuredBsdf& d, Vec3 wo, Vec3 wm) {
  Geometry g;
  const float phi_o = std::atan2(wo.y, wo.x), theta_o = theta_of(wo);
  g.params[0] = phi_o;
  g.params[1] = theta_o;
  g.u_wo = Vec2(theta_to_u(theta_o), phi_to_u(phi_o));
  const float phi_m = std::atan2(wm.y, wm.x);
  float v = phi_to_u(d.isotropic ? phi_m - phi_o : phi_m);
  g.u_wm = Vec2(theta_to_u(theta_of(wm)), v - std::floor(v));
  g.sin_theta_m = std::sqrt(std::max(0.0f, wm.x * wm.x + wm.y * wm.y));
  return g;
}

// R(s) D(wm) / (4 sigma(wo) |cos theta_i|)
Rgb value(const MeasuredBsdf& d, const Geometry& g, Vec2 s, Vec3 wi) {
  const float sigma = d.sigma.eval(g.u_wo);
  const float cos_i = std::fabs(wi.z);
  if (!(sigma > 0) || cos_i == 0) return Rgb(0.0f);
  float r[3];
  d.rgb.eval(s, g.params, r);
  const float scale = d.ndf.eval(g.u_wm) / (4 * sigma * cos_i);
  const Rgb f = Rgb(std::max(r[0], 0.0f), std::max(r[1], 0.0f), std::max(r[2], 0.0f)) * std::max(scale, 0.0f);
  return f.is_finite() ? f : Rgb(0.0f);  // tables of absurd values (a damaged file) reflect nothing
}

// The density of wi for wo, from the two warps' densities.
float density(const Geometry& g, float vndf_pdf, float lum_pdf, float wo_dot_wm) {
  const float jacobian = 4 * wo_dot_wm * std::max(2 * kPi * kPi * g.u_wm.x * g.sin_theta_m, 1e-6f);
  const float p = jacobian > 0 ? vndf_pdf * lum_pdf / jacobian : 0.0f;
  return std::isfinite(p) ? p : 0.0f;
}

}  // namespace

Rgb Measured::eval(Vec3 wo, Vec3 wi) const {
  if (!data || !same_hemisphere(wo, wi)) return Rgb(0.0f);
  if (wo.z < 0) wo = -wo, wi = -wi;
  Vec3 wm = wo + wi;
  if (length_squared(wm) == 0) return Rgb(0.0f);
  wm = normalize(wm);
  const Geometry g = geometry(*data, wo, wm);
  const Vec2 s = data->vndf.invert(g.u_wm, g.params).p;
  return value(*data, g, s, wi);
}

float Measured::pdf(Vec3 wo, Vec3 wi) const {
  if (!data || !same_hemisphere(wo, wi)) return 0.0f;
  if (wo.z < 0) wo = -wo, wi = -wi;
  Vec3 wm = wo + wi;
  if (length_squared(wm) == 0) return 0.0f;
  wm = normalize(wm);
  const Geometry g = geometry(*data, wo, wm);
  const auto inv = data->vndf.invert(g.u_wm, g.params);
  return density(g, inv.pdf, data->luminance.eval(inv.p, g.params), dot(wo, wm));
}

std::optional<BsdfSample> Measured::sample(Vec3 wo, float /*uc*/, Vec2 u) const {
  if (!data || wo.z == 0) return std::nullopt;
  const bool below = wo.z < 0;
  if (below) wo = -wo;
  const float phi_o = std::atan2(wo.y, wo.x), theta_o = theta_of(wo);
  const float params[2] = {phi_o, theta_o};
  const auto lum = data->luminance.sample(u, params);
  const auto m = data->vndf.sample(lum.p, params);
  const float theta_m = u_to_theta(m.p.x);
  const float phi_m = u_to_phi(m.p.y) + (data->isotropic ? phi_o : 0.0f);
  const float sin_m = std::sin(theta_m);
  const Vec3 wm(sin_m * std::cos(phi_m), sin_m * std::sin(phi_m), std::cos(theta_m));
  const float wo_dot_wm = dot(wo, wm);
  Vec3 wi = wm * (2 * wo_dot_wm) - wo;
  if (wi.z <= 0) return std::nullopt;
  // The same geometry as eval's (wm recomputed from wi, as eval sees it), so that sample's f
  // and pdf are eval's and pdf's at wi.
  Vec3 h = normalize(wo + wi);
  const Geometry g = geometry(*data, wo, h);
  const auto inv = data->vndf.invert(g.u_wm, params);
  const float p = density(g, inv.pdf, data->luminance.eval(inv.p, params), dot(wo, h));
  const Rgb f = value(*data, g, inv.p, wi);
  if (!(p > 0)) return std::nullopt;
  if (below) wi = -wi;
  return BsdfSample{wi, f, p, flags()};
}

void MeasuredBsdf::finish() {
  // f |cos| / pdf averaged over a fixed stratified set of samples from 30 degrees.
  Measured m{this};
  const Vec3 wo(std::sin(kPi / 6), 0.0f, std::cos(kPi / 6));
  constexpr int kN = 32;
  Rgb sum(0.0f);
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) {
      auto s = m.sample(wo, 0.5f, Vec2((float(i) + 0.5f) / kN, (float(j) + 0.5f) / kN));
      if (s && s->pdf > 0) sum += s->f * (std::fabs(s->wi.z) / s->pdf);
    }
  albedo = sum / float(kN * kN);
}

}  // namespace tray
