// Homogeneous participating media: absorption sigma_a and scattering sigma_s per unit length
// (scene units), in RGB, the Henyey-Greenstein phase function of asymmetry g, and emission.
//
// A shape bounds media through its MediumInterface: the medium on the side its geometric
// normal points to (outside) and on the other side (inside). Only a shape whose two sides
// differ is a transition; crossing any other surface leaves a ray in the medium it was in, as
// pbrt-v4 does. Shapes with the "interface" material are such boundaries and nothing else:
// rays pass through them (integrators/volpath.h).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/frame.h"
#include "core/math.h"
#include "core/vec.h"

namespace tray {

struct MediumInterface {
  int32_t inside = -1, outside = -1;  // indices into Scene::media, -1 for vacuum
  bool transition() const { return inside != outside; }
  // The medium that a ray leaving the surface in direction w enters, for a surface of
  // geometric normal ng.
  int32_t medium_toward(Vec3 w, Vec3 ng, int32_t current) const {
    if (!transition()) return current;
    return dot(w, ng) > 0 ? outside : inside;
  }
};

// The Henyey-Greenstein phase function (Henyey and Greenstein 1941). Directions follow
// tray's convention: wo points back along the path (toward the camera), wi onward, so the
// scattering angle's cosine is dot(-wo, wi) and g > 0 scatters forward.
struct HenyeyGreenstein {
  float g = 0;

  // p(mu) = (1 - g^2) / (4 pi (1 + g^2 - 2 g mu)^(3/2)), per unit solid angle.
  float eval(Vec3 wo, Vec3 wi) const { return density(-dot(wo, wi)); }
  float density(float mu) const {
    float d = 1 + g * g - 2 * g * mu;
    return (1 - g * g) / (4 * kPi * d * std::sqrt(std::max(d, 1e-12f)));
  }
  // Inverts the CDF of mu, F(mu) = (1 - g^2) / (2 g) ((1 + g^2 - 2 g mu)^(-1/2) - 1 / (1 + g)):
  // mu = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g); uniform for |g| < 1e-3. The
  // density of the returned direction is eval(wo, wi), which is also the phase function's value.
  Vec3 sample(Vec3 wo, Vec2 u) const {
    float mu;
    if (std::fabs(g) < 1e-3f) {
      mu = 1 - 2 * u.x;
    } else {
      float s = (1 - g * g) / (1 - g + 2 * g * u.x);
      mu = (1 + g * g - s * s) / (2 * g);
    }
    mu = std::clamp(mu, -1.0f, 1.0f);
    float sin_t = std::sqrt(std::max(0.0f, 1 - mu * mu));
    float phi = 2 * kPi * u.y;
    Frame f = Frame::from_normal(-wo);
    return normalize(f.to_world(Vec3(sin_t * std::cos(phi), sin_t * std::sin(phi), mu)));
  }
};

struct Medium {
  Rgb sigma_a, sigma_s;  // per scene unit
  HenyeyGreenstein phase;
  Rgb emission{0.0f};  // radiance Le of the medium's emission; it emits sigma_a Le per unit length

  // The light the medium emits toward a ray's origin along the first d units of the ray:
  // the integral of e^(-sigma_t t) sigma_a Le over [0, d), in closed form,
  // sigma_a Le (1 - e^(-sigma_t d)) / sigma_t (a channel that emits has sigma_t >= sigma_a > 0).
  Rgb emitted(float d) const {
    const Rgb st = sigma_t(), tr = transmittance(d);
    auto channel = [&](int c) {
      const float e = sigma_a[c] * emission[c];
      return e == 0 ? 0.0f : e * (1 - tr[c]) / st[c];
    };
    return {channel(0), channel(1), channel(2)};
  }

  Rgb sigma_t() const { return sigma_a + sigma_s; }
  // exp(-sigma_t d) in each channel: the transmittance over distance d.
  // A channel that does not attenuate transmits everything, even over an infinite distance.
  Rgb transmittance(float d) const {
    Rgb st = sigma_t();
    auto tr = [d](float s) { return s > 0 ? std::exp(-s * d) : 1.0f; };
    return {tr(st.r), tr(st.g), tr(st.b)};
  }
};

}  // namespace tray
