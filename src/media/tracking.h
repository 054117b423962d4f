// Estimators of how light crosses a medium: its transmittance along a segment (closed form in
// a homogeneous medium, ratio tracking in a grid medium) and where a path collides in a grid
// medium (delta tracking with null collisions), on which the volumetric path tracer
// (integrators/volpath.cpp) builds.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "media/medium.h"

namespace tray {

// Tentative collisions allowed along one segment of a grid medium: a path or shadow ray that
// needs more ends there, as does one whose steps no longer move it (a majorant so far above
// the medium's density, or so large for the scene's scale, that tracking would not finish;
// docs/rendering.md).
inline constexpr int kMaxCollisions = 1 << 12;

inline Rgb exp_neg(Rgb sigma, float d) {
  auto e = [d](float s) { return s > 0 ? std::exp(-s * d) : 1.0f; };
  return {e(sigma.r), e(sigma.g), e(sigma.b)};
}

// The transmittance of medium m along o + t d (unit d), t in [0, dist): exact in a homogeneous
// medium; in a grid medium an unbiased estimate of every channel by ratio tracking (Novak,
// Selle and Jarosz 2014, "Residual Ratio Tracking for Estimating Attenuation in Participating
// Media", eq. 9), through the cells of the majorant grid with each cell's largest channel as
// its majorant, so that every factor lies in [0, 1]; Russian roulette once the estimate falls
// below 1/16.
Rgb medium_transmittance(const Medium& m, Vec3 o, Vec3 d, float dist, Pcg32& rng);

// What delta tracking found along a segment of a grid medium.
struct Collision {
  enum Kind { kNone, kScatter, kAbsorb } kind = kNone;
  float t = 0;
};

// Delta tracking with null collisions in the hero channel along o + t d (unit d), t in
// [0, t_end), of a grid medium, in the null-scattering formulation of Miller, Georgiev and
// Jarosz 2019 ("A Null-Scattering Path Integral Formulation of Light Transport") as pbrt-v4's
// volumetric path tracer uses it: through the cells of the majorant grid, tentative collisions
// at the density majorant * T_majorant of the hero channel, then absorption, scattering or a
// null collision with probabilities sigma_a, sigma_s and sigma_n over the majorant. beta and r
// take each channel's factors over the hero's, as for homogeneous media (a cell passed without
// a collision: T_majorant over the hero's); emit(c, r_e) receives the medium's emission
// estimated at every tentative collision and the channel densities to divide it by.
template <typename Emit>
Collision delta_track(const Medium& m, Vec3 o, Vec3 d, float t_end, int hero, Pcg32& rng, Rgb& beta, Rgb& r, Emit&& emit) {
  MajorantWalk walk = m.walk(o, d, t_end);
  MajorantSegment seg;
  int collisions = 0;
  while (walk.next(seg)) {
    const Rgb maj = seg.majorant;
    const float mh = maj[hero];
    for (float t = seg.t0;;) {
      const float dt = mh > 0 ? rng.next_exponential() / mh : kInfinity;
      if (!(t + dt < seg.t1)) {  // through to the cell's end
        const Rgb tm = exp_neg(maj, seg.t1 - t);
        beta *= tm * (1.0f / tm[hero]);
        r *= tm * (1.0f / tm[hero]);
        break;
      }
      if (++collisions > kMaxCollisions || !(t + dt > t)) return {Collision::kAbsorb, t};
      t += dt;
      const Rgb tm = exp_neg(maj, dt);
      const MediumPoint mp = m.at(o + d * t);
      const float pdf = tm[hero] * mh;
      if (!mp.Le.is_black() && !mp.sigma_a.is_black()) emit(beta * tm * mp.sigma_a * mp.Le * (1.0f / pdf), r * maj * tm * (1.0f / pdf));
      const float u = rng.next_float();
      const float pa = mp.sigma_a[hero] / mh, ps = mp.sigma_s[hero] / mh;
      if (u < pa) return {Collision::kAbsorb, t};
      if (u < pa + ps) {
        const Rgb f = tm * mp.sigma_s * (1.0f / (tm[hero] * mp.sigma_s[hero]));
        beta *= f;
        r *= f;
        return {Collision::kScatter, t};
      }
      const Rgb st = mp.sigma_a + mp.sigma_s;
      const Rgb sn(std::max(0.0f, maj.r - st.r), std::max(0.0f, maj.g - st.g), std::max(0.0f, maj.b - st.b));
      if (!(sn[hero] > 0)) return {Collision::kAbsorb, t};  // reached only through rounding
      const Rgb f = tm * sn * (1.0f / (tm[hero] * sn[hero]));
      beta *= f;
      r *= f;
      // Channels far apart in density can carry ratios past float's range: such a path ends.
      if (beta.is_black() || !(r.max() < 1e30f)) return {Collision::kAbsorb, t};
    }
  }
  return {};
}

}  // namespace tray
