// A single triangle (p0, p1, p2), optionally with per-vertex shading normals and texture
// coordinates. Its front side is the side of cross(p1 - p0, p2 - p0) (counter-clockwise).
#pragma once
#include <utility>

#include "core/bounds.h"
#include "core/ray.h"
#include "core/warp.h"
#include "geometry/surface.h"
#include "geometry/watertight.h"

namespace tray {

// dp/du and dp/dv of the triangle (p0, p1, p2) with texture coordinates (t0, t1, t2): how the
// point moves on its plane as u and v grow. When the coordinates do not span a plane, the
// first and second edges (the barycentric parametrisation).
inline std::pair<Vec3, Vec3> triangle_dpduv(Vec3 p0, Vec3 p1, Vec3 p2, Vec2 t0, Vec2 t1, Vec2 t2) {
  Vec2 d02 = t0 - t2, d12 = t1 - t2;
  float det = d02.x * d12.y - d02.y * d12.x;
  Vec3 dpdu = ((p0 - p2) * d12.y - (p1 - p2) * d02.y) / det;
  Vec3 dpdv = ((p1 - p2) * d02.x - (p0 - p2) * d12.x) / det;
  auto usable = [&](Vec3 d) { return det != 0 && is_finite(d) && length_squared(d) != 0; };
  return {usable(dpdu) ? dpdu : p1 - p0, usable(dpdv) ? dpdv : p2 - p0};
}
inline Vec3 triangle_dpdu(Vec3 p0, Vec3 p1, Vec3 p2, Vec2 t0, Vec2 t1, Vec2 t2) { return triangle_dpduv(p0, p1, p2, t0, t1, t2).first; }
inline Vec3 triangle_dpdv(Vec3 p0, Vec3 p1, Vec3 p2, Vec2 t0, Vec2 t1, Vec2 t2) { return triangle_dpduv(p0, p1, p2, t0, t1, t2).second; }

struct Triangle {
  Vec3 p[3];
  Vec3 n[3];  // shading normals, used when has_normals
  Vec2 t[3] = {{0, 0}, {1, 0}, {1, 1}};
  bool has_normals = false;
  // The unit face normal, once cache_normal has stored it (Scene::prepare does): a hit then
  // reads it instead of waiting on a square root and a division.
  bool has_unit_normal = false;
  Vec3 stored_unit_normal;

  void cache_normal() {
    stored_unit_normal = normalize(face_normal());
    has_unit_normal = true;
  }
  Vec3 unit_normal() const { return has_unit_normal ? stored_unit_normal : normalize(face_normal()); }

  Bounds3 bounds() const {
    Bounds3 b;
    for (auto& q : p) b.expand(q);
    return b;
  }
  Vec3 face_normal() const { return cross(p[1] - p[0], p[2] - p[0]); }
  float area() const { return 0.5f * length(face_normal()); }

  bool intersect(const Ray& ray, float& th, Vec2& uv) const {
    return intersect_triangle(ray.o, RayShear(ray.d), ray.t_max, p[0], p[1], p[2], th, uv);
  }

  SurfacePoint surface(const Ray&, const Hit& h) const {
    float b1 = h.uv.x, b2 = h.uv.y, b0 = 1 - b1 - b2;
    SurfacePoint s;
    s.p = p[0] * b0 + p[1] * b1 + p[2] * b2;
    // From a local, not by reading s.ng back: that load would straddle two stores of s.
    const Vec3 ng = unit_normal();
    s.ng = ng;
    s.ns = ng;
    if (has_normals) {
      Vec3 ns = n[0] * b0 + n[1] * b1 + n[2] * b2;
      float l = length(ns);
      if (l > 0) s.ns = ns / l;
      if (dot(s.ns, s.ng) < 0) s.ng = -s.ng;  // the vertex normals define the front side
    }
    s.uv = t[0] * b0 + t[1] * b1 + t[2] * b2;
    return s;
  }

  Vec3 dpdu(const Hit&) const { return triangle_dpdu(p[0], p[1], p[2], t[0], t[1], t[2]); }
  Vec3 dpdv(const Hit&) const { return triangle_dpdv(p[0], p[1], p[2], t[0], t[1], t[2]); }

  AreaSample sample_area(Vec2 u) const {
    Vec2 b = square_to_triangle(u);
    Vec3 q = p[0] * (1 - b.x - b.y) + p[1] * b.x + p[2] * b.y;
    return {q, unit_normal(), 1.0f / area(), t[0] * (1 - b.x - b.y) + t[1] * b.x + t[2] * b.y};
  }
};

}  // namespace tray
