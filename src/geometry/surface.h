// What a shape reports about a point on it.
#pragma once
#include "core/vec.h"

namespace tray {

// The raw result of a ray-primitive test: distance and the primitive's own parameters
// (barycentrics b1, b2 for triangles; (u, v) surface parameters for the analytic shapes; for
// an instance, those of the object's primitive that was hit).
struct Hit {
  float t;
  uint32_t prim = ~0u;
  Vec2 uv;
  uint32_t inner = ~0u;  // when prim is an instance (scene/instance.h): the object's primitive
};

// Geometry of a surface point.
struct SurfacePoint {
  Vec3 p;    // position
  Vec3 ng;   // unit geometric normal, on the shape's outward (front) side
  Vec3 ns;   // unit shading normal, in the same hemisphere as ng
  Vec2 uv;   // texture coordinates
};

// A point sampled on a shape's surface with its density per unit area.
struct AreaSample {
  Vec3 p;
  Vec3 n;
  float pdf_area;
  Vec2 uv{0, 0};  // the point's surface coordinates, as SurfacePoint::uv
};

}  // namespace tray
