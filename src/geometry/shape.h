// The closed set of shapes, dispatched statically. A new shape is a new struct with bounds,
// area, intersect, surface and sample_area, checked by the ShapeLike concept, and one entry in
// ShapeGeometry.
#pragma once
#include <concepts>
#include <cstdint>
#include <variant>

#include "geometry/disc.h"
#include "geometry/quad.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "media/medium.h"

namespace tray {

template <typename S>
concept ShapeLike = requires(const S& s, const Ray& r, float& t, Vec2& uv, const Hit& h, Vec2 u) {
  { s.bounds() } -> std::same_as<Bounds3>;
  { s.area() } -> std::convertible_to<float>;
  { s.intersect(r, t, uv) } -> std::same_as<bool>;
  { s.surface(r, h) } -> std::same_as<SurfacePoint>;
  { s.dpdu(h) } -> std::same_as<Vec3>;
  { s.sample_area(u) } -> std::same_as<AreaSample>;
};
static_assert(ShapeLike<Sphere> && ShapeLike<Disc> && ShapeLike<Quad> && ShapeLike<Triangle>);

using ShapeGeometry = std::variant<Sphere, Disc, Quad, Triangle>;

// A shape placed in the scene: geometry, material index, when it emits its light index, and
// the media on its two sides.
struct Shape {
  ShapeGeometry geometry;
  uint32_t material = 0;
  int32_t light = -1;
  MediumInterface media{};

  Bounds3 bounds() const { return std::visit([](const auto& g) { return g.bounds(); }, geometry); }
  float area() const { return std::visit([](const auto& g) { return g.area(); }, geometry); }
  bool intersect(const Ray& r, float& t, Vec2& uv) const {
    return std::visit([&](const auto& g) { return g.intersect(r, t, uv); }, geometry);
  }
  SurfacePoint surface(const Ray& r, const Hit& h) const {
    return std::visit([&](const auto& g) { return g.surface(r, h); }, geometry);
  }
  AreaSample sample_area(Vec2 u) const {
    return std::visit([&](const auto& g) { return g.sample_area(u); }, geometry);
  }
  // The direction in which the surface parameter u grows at a hit (not normalised).
  Vec3 dpdu(const Hit& h) const {
    return std::visit([&](const auto& g) { return g.dpdu(h); }, geometry);
  }
  Vec3 dpdv(const Hit& h) const {
    return std::visit([&](const auto& g) { return g.dpdv(h); }, geometry);
  }
};

}  // namespace tray
