// Axis-aligned bounding boxes.
#pragma once
#include <cmath>

#include "core/ray.h"
#include "core/vec.h"

namespace tray {

struct Bounds3 {
  Vec3 lo{kInfinity, kInfinity, kInfinity};
  Vec3 hi{-kInfinity, -kInfinity, -kInfinity};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void expand(Vec3 p) { lo = min(lo, p); hi = max(hi, p); }
  void expand(const Bounds3& b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
  // Halves first, so that the centre of a box near the float range stays finite.
  Vec3 center() const { return lo * 0.5f + hi * 0.5f; }
  Vec3 extent() const { return hi - lo; }
  float surface_area() const {
    if (empty()) return 0;
    Vec3 e = extent();
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
};

inline Bounds3 merge(Bounds3 a, const Bounds3& b) { a.expand(b); return a; }

// Scene geometry must lie within |x|, |y|, |z| <= kMaxCoordinate (docs/scene-format.md), so that
// the differences, sums and areas the BVH builder and the intersection tests form stay finite.
constexpr float kMaxCoordinate = 1e30f;
inline bool within_coordinate_limit(const Bounds3& b) {
  auto ok = [](Vec3 v) {
    return std::fabs(v.x) <= kMaxCoordinate && std::fabs(v.y) <= kMaxCoordinate && std::fabs(v.z) <= kMaxCoordinate;
  };
  return !b.empty() && ok(b.lo) && ok(b.hi);  // NaN fails every comparison
}

}  // namespace tray
