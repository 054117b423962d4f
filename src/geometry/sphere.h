// Sphere of centre c and radius r. Its front side is the outside (or the inside when flipped).
// Parameters (u, v) = (phi / 2pi, theta / pi) with theta measured from +z.
#pragma once
#include "core/bounds.h"
#include "core/math.h"
#include "core/ray.h"
#include "core/warp.h"
#include "geometry/surface.h"

namespace tray {

struct Sphere {
  Vec3 c;
  float r;
  bool flip = false;

  Bounds3 bounds() const { return {c - Vec3(r), c + Vec3(r)}; }
  float area() const { return 4.0f * kPi * r * r; }

  bool intersect(const Ray& ray, float& t, Vec2& uv) const {
    // Solved with the numerically careful form of pbrt-v4 (after Haines et al. 2019, "Precision
    // Improvements for Ray/Sphere Intersection"), in double precision for the discriminant.
    Vec3 oc = ray.o - c;
    double a = dot(ray.d, ray.d);
    double b = dot(oc, ray.d);
    Vec3 f = oc - ray.d * float(b / a);  // foot of the perpendicular from c, relative to c
    double disc = double(r) * r - dot(f, f);
    if (disc < 0) return false;
    double root = std::sqrt(disc * a);
    double q = b < 0 ? -b + root : -b - root;  // avoids cancellation
    double c_ = dot(oc, oc) - double(r) * r;
    double t0 = c_ / q, t1 = q / a;
    if (t0 > t1) std::swap(t0, t1);
    double th = t0;
    if (!(th > 0 && th < ray.t_max)) {
      th = t1;
      if (!(th > 0 && th < ray.t_max)) return false;
    }
    t = float(th);
    uv = param(ray.at(t));
    return true;
  }

  Vec2 param(Vec3 p) const {
    Vec3 d = (p - c) / r;
    float phi = fast_atan2(d.y, d.x);
    if (phi < 0) phi += 2 * kPi;
    return {phi * kInv2Pi, safe_acos(d.z) * kInvPi};
  }

  SurfacePoint surface(const Ray& ray, const Hit& h) const {
    // Re-project onto the sphere to remove the error of the ray equation.
    Vec3 n = normalize(ray.at(h.t) - c);
    SurfacePoint s;
    s.p = c + n * r;
    s.ng = s.ns = flip ? -n : n;
    s.uv = h.uv;
    return s;
  }

  // u = phi / 2 pi around z: dp/du is tangent to the circle of latitude (zero at the poles).
  Vec3 dpdu(const Hit& h) const {
    float phi = 2 * kPi * h.uv.x;
    return Vec3(-std::sin(phi), std::cos(phi), 0) * (2 * kPi * r);
  }
  // v = theta / pi from the +z pole: dp/dv runs along the meridian.
  Vec3 dpdv(const Hit& h) const {
    float phi = 2 * kPi * h.uv.x, theta = kPi * h.uv.y;
    return Vec3(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), -std::sin(theta)) * (kPi * r);
  }

  AreaSample sample_area(Vec2 u) const { return sample_area(u, true); }
  // Without with_uv the sample's (u, v) is left 0 (two arc tangents spared).
  AreaSample sample_area(Vec2 u, bool with_uv) const {
    Vec3 n = square_to_uniform_sphere(u);
    return {c + n * r, flip ? -n : n, 1.0f / area(), with_uv ? param(c + n * r) : Vec2()};
  }
};

}  // namespace tray
