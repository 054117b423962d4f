#include "materials/hair.h"

#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "materials/fresnel.h"

namespace tray {

namespace {

constexpr double kTwoPi = 2 * 3.14159265358979323846;

// log I0(x), I0 the modified Bessel function of the first kind: its series (terms (x^2/4)^i /
// (i!)^2, in double precision up to x = 50), and beyond, its asymptotic expansion
// e^x / sqrt(2 pi x) (1 + 1 / (8 x) + 9 / (128 x^2) + 225 / (3072 x^3)) (Abramowitz & Stegun
// 9.7.1), whose next term is below 1e-7 there. (The narrow lobes' variance puts x up to 1 / v.)
double log_i0(double x) {
  if (x > 50) {
    const double r = 1 / x;
    return x - 0.5 * std::log(kTwoPi * x) + std::log1p(r * (1.0 / 8 + r * (9.0 / 128 + r * 225.0 / 3072)));
  }
  const double q = x * x / 4;
  double term = 1, sum = 1;
  for (int i = 1; i < 200 && term > 1e-17 * sum; ++i) {
    term *= q / (double(i) * i);
    sum += term;
  }
  return std::log(sum);
}

// The longitudinal lobe of variance v (d'Eon et al. 2011, eq. 7), normalised so that its
// integral against cos(theta_i) d theta_i is 1. Narrow lobes are evaluated in logarithms, where
// sinh(1 / v) and I0 would overflow: 1 / (2 v sinh(1 / v)) = exp(-1 / v) / v for small v.
float longitudinal(float cos_i, float cos_o, float sin_i, float sin_o, float v) {
  const double a = double(cos_i) * cos_o / v, b = double(sin_i) * sin_o / v;
  if (v <= 0.1f) return float(std::exp(log_i0(a) - b - 1.0 / v + std::log(2.0) + std::log(1.0 / (2.0 * v))));
  return float(std::exp(-b) * std::exp(log_i0(a)) / (std::sinh(1.0 / v) * 2 * v));
}

// The logistic distribution of scale s, restricted to [-pi, pi] and normalised there.
float logistic_cdf(float x, float s) { return 1 / (1 + std::exp(-x / s)); }
float trimmed_logistic(float x, float s) {
  const float e = std::exp(-std::fabs(x) / s);
  return e / (s * (1 + e) * (1 + e)) / (logistic_cdf(kPi, s) - logistic_cdf(-kPi, s));
}
// Inverse of its distribution function at u.
float sample_trimmed_logistic(float u, float s) {
  const float lo = logistic_cdf(-kPi, s), k = logistic_cdf(kPi, s) - lo;
  const float x = -s * std::log(1 / (u * k + lo) - 1);
  return std::clamp(x, -kPi, kPi);
}

// The azimuth, relative to wo's, at which light of path p leaves (Chiang et al., eq. 8).
float exit_azimuth(int p, float gamma_o, float gamma_t) { return 2 * p * gamma_t - 2 * gamma_o + p * kPi; }

// N_p at relative azimuth phi; the difference is wrapped to [-pi, pi] (remainder keeps a
// non-finite angle from looping).
float azimuthal(float phi, int p, float s, float gamma_o, float gamma_t) {
  const float d = std::remainder(phi - exit_azimuth(p, gamma_o, gamma_t), 2 * kPi);
  return std::isfinite(d) ? trimmed_logistic(d, s) : 0.0f;
}

float clamp_unit(float x) { return std::clamp(x, -1.0f, 1.0f); }

Rgb exp_of(Rgb a) { return {std::exp(a.r), std::exp(a.g), std::exp(a.b)}; }

}  // namespace

Hair::Hair(Rgb sigma_a, float eta, float beta_m, float beta_n, float alpha_degrees)
    : m_sigma_a(sigma_a), m_eta(eta), m_beta_m(beta_m), m_beta_n(beta_n) {
  // The roughnesses mapped to the lobes' variance and scale so that they look linear
  // (Chiang et al., eqs. 7 and 8); TT is narrower and TRT and beyond wider (d'Eon 2011).
  // Below 0.001 the lobes would be too narrow for single precision.
  const float bm = std::clamp(beta_m, 1e-3f, 1.0f), bn = std::clamp(beta_n, 1e-3f, 1.0f);
  const float v0 = 0.726f * bm + 0.812f * bm * bm + 3.7f * std::pow(bm, 20.0f);
  m_v = {v0 * v0, 0.25f * v0 * v0, 4 * v0 * v0, 4 * v0 * v0};
  m_s = std::sqrt(kPi / 8) * (0.265f * bn + 1.194f * bn * bn + 5.372f * std::pow(bn, 22.0f));
  m_sin_2k_alpha[0] = std::sin(radians(alpha_degrees));
  m_cos_2k_alpha[0] = safe_sqrt(1 - m_sin_2k_alpha[0] * m_sin_2k_alpha[0]);
  for (int i = 1; i < 3; ++i) {  // double-angle steps: 2 alpha, 4 alpha
    m_sin_2k_alpha[i] = 2 * m_cos_2k_alpha[i - 1] * m_sin_2k_alpha[i - 1];
    m_cos_2k_alpha[i] = m_cos_2k_alpha[i - 1] * m_cos_2k_alpha[i - 1] - m_sin_2k_alpha[i - 1] * m_sin_2k_alpha[i - 1];
  }
}

Rgb Hair::sigma_a_from_colour(Rgb c, float beta_n) {
  const float b = beta_n;
  const float d = 5.969f - 0.215f * b + 2.532f * b * b - 10.73f * b * b * b + 5.574f * b * b * b * b + 0.245f * b * b * b * b * b;
  auto channel = [&](float x) {
    const float l = std::log(std::clamp(x, 1e-6f, 1.0f)) / d;
    return l * l;
  };
  return {channel(c.r), channel(c.g), channel(c.b)};
}

Rgb Hair::sigma_a_from_melanin(float eumelanin, float pheomelanin) {
  return Rgb(0.419f, 0.697f, 1.37f) * eumelanin + Rgb(0.187f, 0.4f, 1.05f) * pheomelanin;
}

Hair::Geometry Hair::geometry(Vec3 wo) const {
  Geometry g;
  g.sin_theta_o = clamp_unit(wo.x);
  g.cos_theta_o = safe_sqrt(1 - g.sin_theta_o * g.sin_theta_o);
  g.phi_o = std::atan2(wo.z, wo.y);
  const float r = std::sqrt(wo.y * wo.y + wo.z * wo.z);
  g.h = !std::isnan(m_h) ? m_h : r > 0 ? clamp_unit(-wo.y / r) : 0.0f;
  g.gamma_o = std::asin(g.h);
  // The refracted ray's angles: longitudinally by Snell's law, across the fibre by the
  // modified index eta' of Bravais (Marschner et al. 2003).
  const float sin_theta_t = g.sin_theta_o / m_eta, cos_theta_t = safe_sqrt(1 - sin_theta_t * sin_theta_t);
  const float etap = g.cos_theta_o > 0 ? safe_sqrt(m_eta * m_eta - g.sin_theta_o * g.sin_theta_o) / g.cos_theta_o : 1e30f;
  const float sin_gamma_t = clamp_unit(g.h / etap), cos_gamma_t = safe_sqrt(1 - sin_gamma_t * sin_gamma_t);
  g.gamma_t = std::asin(sin_gamma_t);
  // One crossing of the fibre: a chord of length 2 cos(gamma_t) across, 1 / cos(theta_t) along.
  const Rgb T = cos_theta_t > 0 ? exp_of(m_sigma_a * (-2 * cos_gamma_t / cos_theta_t)) : Rgb(0.0f);
  const float f = fresnel_dielectric(g.cos_theta_o * safe_sqrt(1 - g.h * g.h), m_eta);
  g.ap[0] = Rgb(f);
  g.ap[1] = T * ((1 - f) * (1 - f));
  g.ap[2] = g.ap[1] * T * f;
  // The remaining paths as a geometric series of one more internal reflection each.
  const Rgb tf = T * f;
  auto rest = [](float a, float q) { return q < 1 ? a * q / (1 - q) : 0.0f; };
  g.ap[3] = {rest(g.ap[2].r, tf.r), rest(g.ap[2].g, tf.g), rest(g.ap[2].b, tf.b)};
  return g;
}

void Hair::tilted(int p, float sin_o, float cos_o, float& sin_p, float& cos_p) const {
  // R tilts by -2 alpha, TT by alpha, TRT by 4 alpha; the rest is not tilted.
  if (p == 0) {
    sin_p = sin_o * m_cos_2k_alpha[1] - cos_o * m_sin_2k_alpha[1];
    cos_p = cos_o * m_cos_2k_alpha[1] + sin_o * m_sin_2k_alpha[1];
  } else if (p == 1) {
    sin_p = sin_o * m_cos_2k_alpha[0] + cos_o * m_sin_2k_alpha[0];
    cos_p = cos_o * m_cos_2k_alpha[0] - sin_o * m_sin_2k_alpha[0];
  } else if (p == 2) {
    sin_p = sin_o * m_cos_2k_alpha[2] + cos_o * m_sin_2k_alpha[2];
    cos_p = cos_o * m_cos_2k_alpha[2] - sin_o * m_sin_2k_alpha[2];
  } else {
    sin_p = sin_o;
    cos_p = cos_o;
  }
  cos_p = std::fabs(cos_p);
}

std::array<float, 4> Hair::lobe_probabilities(const Geometry& g) {
  std::array<float, 4> prob;
  float total = 0;
  for (int p = 0; p < 4; ++p) total += prob[p] = std::max(g.ap[p].average(), 0.0f);
  for (float& x : prob) x = total > 0 ? x / total : 0.0f;
  return prob;
}

namespace {

struct Incident {
  float sin_theta, cos_theta, phi;  // phi relative to wo's azimuth
};

Incident incident(Vec3 wi, float phi_o) {
  const float s = clamp_unit(wi.x);
  return {s, safe_sqrt(1 - s * s), std::atan2(wi.z, wi.y) - phi_o};
}

}  // namespace

Rgb Hair::eval(Vec3 wo, Vec3 wi) const { return value(geometry(wo), wi); }

Rgb Hair::value(const Geometry& g, Vec3 wi) const {
  const float c = std::fabs(wi.z);
  if (!(c > 0)) return Rgb(0.0f);
  const Incident in = incident(wi, g.phi_o);
  Rgb sum(0.0f);
  for (int p = 0; p < 3; ++p) {
    float sin_p, cos_p;
    tilted(p, g.sin_theta_o, g.cos_theta_o, sin_p, cos_p);
    sum += g.ap[p] * (longitudinal(in.cos_theta, cos_p, in.sin_theta, sin_p, m_v[p]) *
                      azimuthal(in.phi, p, m_s, g.gamma_o, g.gamma_t));
  }
  sum += g.ap[3] * (longitudinal(in.cos_theta, g.cos_theta_o, in.sin_theta, g.sin_theta_o, m_v[3]) / float(kTwoPi));
  return sum * (1 / c);
}

float Hair::mixture_pdf(const Geometry& g, const std::array<float, 4>& prob, Vec3 wi) const {
  const Incident in = incident(wi, g.phi_o);
  float pdf = 0;
  for (int p = 0; p < 3; ++p) {
    if (!(prob[p] > 0)) continue;
    float sin_p, cos_p;
    tilted(p, g.sin_theta_o, g.cos_theta_o, sin_p, cos_p);
    pdf += prob[p] * longitudinal(in.cos_theta, cos_p, in.sin_theta, sin_p, m_v[p]) * azimuthal(in.phi, p, m_s, g.gamma_o, g.gamma_t);
  }
  if (prob[3] > 0)
    pdf += prob[3] * longitudinal(in.cos_theta, g.cos_theta_o, in.sin_theta, g.sin_theta_o, m_v[3]) / float(kTwoPi);
  return pdf;
}

float Hair::pdf(Vec3 wo, Vec3 wi) const {
  const Geometry g = geometry(wo);
  return mixture_pdf(g, lobe_probabilities(g), wi);
}

std::optional<BsdfSample> Hair::sample(Vec3 wo, float uc, Vec2 u) const {
  const Geometry g = geometry(wo);
  const std::array<float, 4> prob = lobe_probabilities(g);
  // The lobe by uc, whose place within the lobe's interval then samples the azimuth.
  int p = 0;
  float lo = 0;
  while (p < 3 && uc >= lo + prob[p]) lo += prob[p++];
  if (!(prob[p] > 0)) return std::nullopt;
  const float ua = std::clamp((uc - lo) / prob[p], 0.0f, kOneMinusEpsilon);
  float sin_p, cos_p;
  tilted(p, g.sin_theta_o, g.cos_theta_o, sin_p, cos_p);
  // M_p exactly (d'Eon et al. 2013): a direction about the mirror one, of which only the
  // longitudinal angle is kept.
  const float v = m_v[p], u0 = std::max(u.x, 1e-5f);
  const float cos_t = 1 + v * std::log(u0 + (1 - u0) * std::exp(-2 / v));
  const float sin_t = safe_sqrt(1 - cos_t * cos_t);
  const float sin_i = clamp_unit(-cos_t * sin_p + sin_t * std::cos(2 * kPi * u.y) * cos_p);
  const float cos_i = safe_sqrt(1 - sin_i * sin_i);
  const float dphi = p < 3 ? exit_azimuth(p, g.gamma_o, g.gamma_t) + sample_trimmed_logistic(ua, m_s) : 2 * kPi * ua;
  const float phi_i = g.phi_o + dphi;
  BsdfSample s;
  s.wi = Vec3(sin_i, cos_i * std::cos(phi_i), cos_i * std::sin(phi_i));
  s.pdf = mixture_pdf(g, prob, s.wi);
  if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return std::nullopt;
  s.f = value(g, s.wi);
  s.flags = uint8_t(kLobeGlossy | (s.wi.z * wo.z > 0 ? kLobeReflection : kLobeTransmission));
  return s;
}

Rgb Hair::albedo_estimate() const {
  const Geometry g = geometry(Vec3(0, 0, 1));
  return g.ap[0] + g.ap[1] + g.ap[2] + g.ap[3];
}

}  // namespace tray
