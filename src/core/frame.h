// Orthonormal frames and the direction conventions of tray.
//
// Conventions (also in docs/conventions.md):
// - Directions point away from the surface: wo toward the viewer (the camera end of the path),
//   wi toward the light. Both are unit vectors.
// - The local shading frame has z along the shading normal; cos(theta) = w.z.
// - The world is right-handed; lengths are in scene units, angles in degrees in scene files and
//   radians in code.
#pragma once
#include "core/vec.h"

namespace tray {

struct Frame {
  Vec3 s, t, n;

  // A frame around unit normal n, after Duff et al. 2017, "Building an Orthonormal Basis,
  // Revisited" (JCGT 6(1)), which is continuous except at n.z = -1 and branch-free.
  static Frame from_normal(Vec3 n) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    Vec3 s(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    Vec3 t(b, sign + n.y * n.y * a, -n.y);
    return {s, t, n};
  }
  // A frame around unit normal n whose first axis follows tangent direction `tangent` (projected
  // onto the plane of n): the frame that anisotropic BRDFs are oriented by. Falls back to
  // from_normal when the tangent has no component in that plane.
  static Frame from_normal_tangent(Vec3 n, Vec3 tangent) {
    Vec3 s = tangent - n * dot(n, tangent);
    float l2 = dot(s, s);
    if (!(l2 > 1e-12f * dot(tangent, tangent)) || !std::isfinite(l2)) return from_normal(n);
    s = s / std::sqrt(l2);
    return {s, cross(n, s), n};
  }
  Vec3 to_local(Vec3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  Vec3 to_world(Vec3 v) const { return s * v.x + t * v.y + n * v.z; }
};

inline float cos_theta(Vec3 w) { return w.z; }
inline float abs_cos_theta(Vec3 w) { return std::fabs(w.z); }
inline bool same_hemisphere(Vec3 a, Vec3 b) { return a.z * b.z > 0; }

}  // namespace tray
