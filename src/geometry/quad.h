// Parallelogram p + a*eu + b*ev for a, b in [0, 1] (a rectangle when eu and ev are orthogonal).
// Its front side is the side of cross(eu, ev). Parameters (u, v) = (a, b).
#pragma once
#include "core/bounds.h"
#include "core/ray.h"
#include "geometry/surface.h"

namespace tray {

struct Quad {
  Vec3 p, eu, ev;
  Vec3 n;       // unit normal
  Vec3 du, dv;  // dual vectors: dot(q - p, du) = a, dot(q - p, dv) = b for q in the plane
  float area_;

  Quad() = default;
  Quad(Vec3 origin, Vec3 edge_u, Vec3 edge_v) : p(origin), eu(edge_u), ev(edge_v) {
    Vec3 w = cross(eu, ev);
    float w2 = dot(w, w);
    area_ = std::sqrt(w2);
    n = w / area_;
    du = cross(ev, w) / w2;
    dv = cross(w, eu) / w2;
  }

  Bounds3 bounds() const {
    Bounds3 b;
    b.expand(p);
    b.expand(p + eu);
    b.expand(p + ev);
    b.expand(p + eu + ev);
    return b;
  }
  float area() const { return area_; }

  bool intersect(const Ray& ray, float& t, Vec2& uv) const {
    float dn = dot(ray.d, n);
    if (dn == 0) return false;
    float th = dot(p - ray.o, n) / dn;
    if (!(th > 0 && th < ray.t_max)) return false;
    Vec3 q = ray.at(th) - p;
    float a = dot(q, du), b = dot(q, dv);
    if (a < 0 || a > 1 || b < 0 || b > 1) return false;
    t = th;
    uv = {a, b};
    return true;
  }

  SurfacePoint surface(const Ray&, const Hit& h) const {
    SurfacePoint s;
    s.p = p + eu * h.uv.x + ev * h.uv.y;
    s.ng = s.ns = n;
    s.uv = h.uv;
    return s;
  }

  Vec3 dpdu(const Hit&) const { return eu; }
  Vec3 dpdv(const Hit&) const { return ev; }

  AreaSample sample_area(Vec2 u) const { return {p + eu * u.x + ev * u.y, n, 1.0f / area_, u}; }
};

}  // namespace tray
