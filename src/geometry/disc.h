// Disc of centre c, unit normal n and radius r; its front side is the side of n.
// Parameters (u, v) = (radius fraction, angle / 2pi).
#pragma once
#include "core/bounds.h"
#include "core/frame.h"
#include "core/math.h"
#include "core/ray.h"
#include "core/warp.h"
#include "geometry/surface.h"

namespace tray {

struct Disc {
  Vec3 c;
  Frame frame;  // frame.n is the normal
  float r;

  Disc() = default;
  Disc(Vec3 centre, Vec3 normal, float radius) : c(centre), frame(Frame::from_normal(normalize(normal))), r(radius) {}

  Bounds3 bounds() const {
    // Exact box of a disc: per axis the half extent is r * sqrt(1 - n_i^2).
    Vec3 n = frame.n;
    Vec3 e(r * safe_sqrt(1 - n.x * n.x), r * safe_sqrt(1 - n.y * n.y), r * safe_sqrt(1 - n.z * n.z));
    return {c - e, c + e};
  }
  float area() const { return kPi * r * r; }

  bool intersect(const Ray& ray, float& t, Vec2& uv) const {
    float dn = dot(ray.d, frame.n);
    if (dn == 0) return false;
    float th = dot(c - ray.o, frame.n) / dn;
    if (!(th > 0 && th < ray.t_max)) return false;
    Vec3 q = ray.at(th) - c;
    float x = dot(q, frame.s), y = dot(q, frame.t);
    float d2 = x * x + y * y;
    if (d2 > r * r) return false;
    float phi = fast_atan2(y, x);
    if (phi < 0) phi += 2 * kPi;
    t = th;
    uv = {std::sqrt(d2) / r, phi * kInv2Pi};
    return true;
  }

  SurfacePoint surface(const Ray& ray, const Hit& h) const {
    SurfacePoint s;
    Vec3 q = ray.at(h.t) - c;
    // Project onto the plane to remove the error of the ray equation.
    s.p = c + frame.s * dot(q, frame.s) + frame.t * dot(q, frame.t);
    s.ng = s.ns = frame.n;
    s.uv = h.uv;
    return s;
  }

  // u = distance from the centre / r: dp/du points outward along the radius.
  Vec3 dpdu(const Hit& h) const {
    float phi = 2 * kPi * h.uv.y;
    return (frame.s * std::cos(phi) + frame.t * std::sin(phi)) * r;
  }
  // v = phi / 2 pi: dp/dv runs around the circle through the point.
  Vec3 dpdv(const Hit& h) const {
    float phi = 2 * kPi * h.uv.y;
    return (frame.t * std::cos(phi) - frame.s * std::sin(phi)) * (2 * kPi * r * h.uv.x);
  }

  AreaSample sample_area(Vec2 u) const { return sample_area(u, true); }
  // Without with_uv the sample's (u, v) is left 0: a square root and an arc tangent that only
  // a textured emitter needs.
  AreaSample sample_area(Vec2 u, bool with_uv) const {
    Vec2 d = square_to_disc_concentric(u);
    AreaSample s{c + frame.s * (d.x * r) + frame.t * (d.y * r), frame.n, 1.0f / area(), Vec2()};
    if (with_uv) {
      float phi = fast_atan2(d.y, d.x);
      if (phi < 0) phi += 2 * kPi;
      s.uv = Vec2(std::sqrt(d.x * d.x + d.y * d.y), phi * kInv2Pi);
    }
    return s;
  }
};

}  // namespace tray
