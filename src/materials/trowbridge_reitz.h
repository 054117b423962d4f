// The Trowbridge-Reitz (GGX) distribution of microfacet normals (Trowbridge & Reitz 1975;
// Walter, Marschner, Li, Torrance 2007, "Microfacet Models for Refraction through Rough
// Surfaces", eqs. 33-34), anisotropic with widths alpha_x, alpha_y along the local x and y axes:
//
//   D(m) = 1 / (pi ax ay ((mx/ax)^2 + (my/ay)^2 + mz^2)^2)                 (normals with mz > 0)
//   Lambda(w) = (sqrt(1 + (ax^2 wx^2 + ay^2 wy^2) / wz^2) - 1) / 2          (Smith)
//   G1(w) = 1 / (1 + Lambda(w)),   G(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi))
//
// G is the height-correlated Smith masking-shadowing (Heitz 2014, "Understanding the
// Masking-Shadowing Function in Microfacet-Based BRDFs", eq. 99). Normals are sampled from the
// distribution of normals visible from a direction w, D_w(m) = G1(w) max(0, w.m) D(m) / |w.z|,
// by Heitz 2018, "Sampling the GGX Distribution of Visible Normals" (JCGT 7(4)).
//
// Roughness r in [0, 1] maps to alpha = sqrt(r), as pbrt-v4's remapped roughness does, so that
// scenes written for pbrt-v4 look the same; below alpha = 1e-3 the surface counts as smooth and
// the models switch to their Dirac (perfectly specular) form.
#pragma once
#include "core/math.h"
#include "core/vec.h"
#include "core/warp.h"

namespace tray {

struct TrowbridgeReitz {
  float alpha_x = 0, alpha_y = 0;

  // Below this width the lobe is narrower than float sampling resolves well.
  static constexpr float kSmoothAlpha = 1e-3f;

  // The width alpha of a perceptual roughness in [0, 1].
  static float roughness_to_alpha(float roughness) { return std::sqrt(std::max(roughness, 0.0f)); }

  // True when the models should treat the surface as perfectly smooth.
  bool is_smooth() const { return std::max(alpha_x, alpha_y) < kSmoothAlpha; }

  // Density of microfacet normals per projected area (integral of D(m) m.z over the hemisphere
  // is 1); zero below the surface.
  float d(Vec3 m) const {
    if (m.z <= 0) return 0;
    float x = m.x / alpha_x, y = m.y / alpha_y;
    float q = x * x + y * y + m.z * m.z;
    return 1.0f / (kPi * alpha_x * alpha_y * q * q);
  }

  // Smith's Lambda: the ratio of masked to visible projected microfacet area seen from w.
  float lambda(Vec3 w) const {
    float z2 = w.z * w.z;
    if (z2 == 0) return kInfinity;
    float t = (alpha_x * alpha_x * w.x * w.x + alpha_y * alpha_y * w.y * w.y) / z2;
    return 0.5f * (std::sqrt(1.0f + t) - 1.0f);
  }

  // Fraction of microfacets visible from w.
  float g1(Vec3 w) const { return 1.0f / (1.0f + lambda(w)); }

  // Fraction of microfacets visible from both wo and wi (height-correlated).
  float g(Vec3 wo, Vec3 wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }

  // Density of the normals visible from w, D_w(m), for m with m.z > 0; w may lie on either side
  // (from below, the visible facets are those whose backs face w).
  float visible_pdf(Vec3 w, Vec3 m) const {
    float cos_w = std::fabs(w.z);
    if (cos_w == 0) return 0;
    float wm = w.z > 0 ? dot(w, m) : -dot(w, m);
    if (wm <= 0) return 0;
    return g1(w) * wm * d(m) / cos_w;
  }

  // A normal (m.z >= 0) distributed as D_w for w on either side of the surface (Heitz 2018).
  Vec3 sample_visible(Vec3 w, Vec2 u) const {
    if (w.z < 0) w = -w;
    // Stretch to the configuration where the distribution is the unit hemisphere.
    Vec3 v = normalize(Vec3(alpha_x * w.x, alpha_y * w.y, w.z));
    float len2 = v.x * v.x + v.y * v.y;
    Vec3 t1 = len2 > 0 ? Vec3(-v.y, v.x, 0) / std::sqrt(len2) : Vec3(1, 0, 0);
    Vec3 t2 = cross(v, t1);
    // A uniform point on the disc, then squeezed so that its density is that of the projected
    // hemisphere: the half disc facing away from v is foreshortened by (1 + v.z) / 2.
    float r = std::sqrt(u.x), sin_phi, cos_phi;
    sincos_2pi(u.y, sin_phi, cos_phi);
    float p1 = r * cos_phi, p2 = r * sin_phi;
    float s = 0.5f * (1.0f + v.z);
    p2 = (1.0f - s) * safe_sqrt(1.0f - p1 * p1) + s * p2;
    Vec3 nh = t1 * p1 + t2 * p2 + v * safe_sqrt(1.0f - p1 * p1 - p2 * p2);
    // Unstretch.
    return normalize(Vec3(alpha_x * nh.x, alpha_y * nh.y, std::max(1e-6f, nh.z)));
  }
};

}  // namespace tray
