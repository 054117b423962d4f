// Tangent-space normal maps, as pbrt-v4 applies them (NormalMap in its materials.h): a texel's
// RGB c in [0, 1] holds the normal 2c - 1 in the frame whose z is the surface's shading normal
// and whose x is the direction of growing u (dp/du made perpendicular to the normal). Blue
// (0.5, 0.5, 1) leaves the normal as it is.
#pragma once
#include "core/frame.h"

namespace tray {

// The shading normal n perturbed by the texel c, at a point whose dp/du is dpdu.
inline Vec3 normal_mapped(Vec3 n, Vec3 dpdu, Rgb c) {
  const Vec3 local(2 * c.r - 1, 2 * c.g - 1, 2 * c.b - 1);
  const float l2 = dot(local, local);
  if (!(l2 > 0) || !std::isfinite(l2)) return n;
  const Vec3 m = Frame::from_normal_tangent(n, dpdu).to_world(local / std::sqrt(l2));
  const float ml2 = dot(m, m);
  return ml2 > 0 ? m / std::sqrt(ml2) : n;
}

}  // namespace tray
