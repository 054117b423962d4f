// Bump maps (Blinn 1978), as pbrt-v4 applies them (BumpMap in its materials.h): a scalar
// height h(u, v), in scene units, displaces the surface along its shading normal n, and the
// displaced surface's normal is cross(dp/du + n dh/du, dp/dv + n dh/dv), its derivatives taken
// by finite differences of du = dv = 0.0005 (pbrt's step without ray differentials). pbrt's
// term h dn/du for curved shading normals is left out: bumps are small against curvature.
#pragma once
#include <cmath>

#include "core/vec.h"

namespace tray {

constexpr float kBumpStep = 0.0005f;

// The shading normal n at a point with derivatives dpdu, dpdv, perturbed by the heights h0 at
// the point, hu one step along u and hv one step along v. The result stays on n's side.
inline Vec3 bump_mapped(Vec3 n, Vec3 dpdu, Vec3 dpdv, float h0, float hu, float hv) {
  const Vec3 du = dpdu + n * ((hu - h0) / kBumpStep), dv = dpdv + n * ((hv - h0) / kBumpStep);
  Vec3 m = cross(du, dv);
  const float l2 = dot(m, m);
  if (!(l2 > 0) || !std::isfinite(l2)) return n;
  m = m / std::sqrt(l2);
  return dot(m, n) < 0 ? -m : m;
}

}  // namespace tray
