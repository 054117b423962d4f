// Watertight ray/triangle intersection: Woop, Benthin, Wald 2013, "Watertight Ray/Triangle
// Intersection" (JCGT 2(1)). The ray is sheared so that it runs along +z, and the three edge
// functions are evaluated in 2D; an edge shared by two triangles gives both the same value with
// opposite sign, so no ray slips between them. Exact zeros are recomputed in double precision.
#pragma once
#include "core/ray.h"

namespace tray {

// The per-ray part of the test, computed once per ray.
struct RayShear {
  int kx, ky, kz;
  float sx, sy, sz;
  explicit RayShear(Vec3 d) {
    // Components picked through arrays, not Vec3's operator[], which branches on the index:
    // the dominant axis of a ray's direction is not predictable.
    const float da[3] = {d.x, d.y, d.z};
    constexpr int kNext[3] = {1, 2, 0};
    kz = max_dimension(abs(d));
    kx = kNext[kz];
    ky = kNext[kx];
    // Swapped when the ray runs toward -kz, which keeps the winding, so that the sign of det
    // means a side (by xor, without a branch on the sign).
    const int swap = (kx ^ ky) & -int(da[kz] < 0);
    kx ^= swap;
    ky ^= swap;
    sx = da[kx] / da[kz];
    sy = da[ky] / da[kz];
    sz = 1.0f / da[kz];
  }
};

// Tests ray (o, sheared by `sh`) against triangle (p0, p1, p2) for t in (0, t_max). On a hit,
// writes t and the barycentrics (b1, b2) of p1 and p2. det > 0 when the ray meets the side
// that the winding's normal (p1 - p0) x (p2 - p0) faces; front_only misses the other side.
inline bool intersect_triangle(Vec3 o, const RayShear& sh, float t_max, Vec3 p0, Vec3 p1, Vec3 p2,
                               float& t_out, Vec2& b_out, bool front_only = false) {
  const Vec3 pa = p0 - o, pb = p1 - o, pc = p2 - o;
  const float a[3] = {pa.x, pa.y, pa.z}, b[3] = {pb.x, pb.y, pb.z}, c[3] = {pc.x, pc.y, pc.z};  // as in RayShear
  float ax = a[sh.kx] - sh.sx * a[sh.kz], ay = a[sh.ky] - sh.sy * a[sh.kz];
  float bx = b[sh.kx] - sh.sx * b[sh.kz], by = b[sh.ky] - sh.sy * b[sh.kz];
  float cx = c[sh.kx] - sh.sx * c[sh.kz], cy = c[sh.ky] - sh.sy * c[sh.kz];
  float u = cx * by - cy * bx;
  float v = ax * cy - ay * cx;
  float w = bx * ay - by * ax;
  if (u == 0 || v == 0 || w == 0) {
    u = float(double(cx) * by - double(cy) * bx);
    v = float(double(ax) * cy - double(ay) * cx);
    w = float(double(bx) * ay - double(by) * ax);
  }
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  float det = u + v + w;
  if (det == 0 || (front_only && det < 0)) return false;
  float az = sh.sz * a[sh.kz], bz = sh.sz * b[sh.kz], cz = sh.sz * c[sh.kz];
  float tt = u * az + v * bz + w * cz;
  if (det < 0 ? (tt >= 0 || tt < t_max * det) : (tt <= 0 || tt > t_max * det)) return false;
  float inv = 1.0f / det;
  float t = tt * inv;
  if (!(t > 0 && t < t_max)) return false;
  t_out = t;
  b_out = {v * inv, w * inv};
  return true;
}

}  // namespace tray
