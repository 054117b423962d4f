// Closest-hit and occlusion queries over every primitive of a scene through one interface, with
// the implementation chosen by name:
//   "bvh"    (default) wide SAH BVH over the whole scene (accel/bvh.h)
//   "lbvh"   the t-ray structure: 4-ary implicit-heap BVH, one triangle per leaf (accel/lbvh.h)
//   "embree" Intel Embree 3, when tray is built with it (accel/embree.h)
//   "brute"  every primitive tested for every ray: the reference in tests
// Each implementation has build(const SceneGeometry&), intersect(const Ray&, Hit&),
// occluded(const Ray&) and memory_bytes(); Hit.uv holds barycentrics (b1, b2) for triangles.
#pragma once
#include <string>
#include <variant>

#include "accel/brute_force.h"
#include "accel/bvh.h"
#include "accel/embree.h"
#include "accel/lbvh.h"
#include "accel/scene_geometry.h"

namespace tray {

enum class AccelKind { kBvh, kLbvh, kEmbree, kBruteForce };

// Parses "bvh", "lbvh", "embree" or "brute"; throws std::invalid_argument otherwise.
AccelKind parse_accel_kind(const std::string& name);
const char* accel_name(AccelKind kind);

class Accelerator {
 public:
  // Throws std::runtime_error when the implementation is not available (Embree not built in).
  void build(const SceneGeometry& geometry, AccelKind kind);

  bool intersect(const Ray& ray, Hit& hit) const {
    return std::visit([&](const auto& a) { return a.intersect(ray, hit); }, m_impl);
  }
  bool occluded(const Ray& ray) const {
    return std::visit([&](const auto& a) { return a.occluded(ray); }, m_impl);
  }
  // The closest hit of `ray` and the occlusion of `shadow`, as intersect and occluded give
  // them; in one traversal where the implementation has one (the bvh).
  using PairResult = Bvh::PairResult;
  PairResult intersect_and_occluded(const Ray& ray, Hit& hit, const Ray& shadow) const {
    return std::visit(
        [&](const auto& a) -> PairResult {
          if constexpr (requires { a.intersect_and_occluded(ray, hit, shadow); }) {
            return a.intersect_and_occluded(ray, hit, shadow);
          } else {
            bool h = a.intersect(ray, hit);
            return {h, a.occluded(shadow)};
          }
        },
        m_impl);
  }
  size_t memory_bytes() const {
    return std::visit([](const auto& a) { return a.memory_bytes(); }, m_impl);
  }

 private:
  std::variant<BruteForce, Bvh, Lbvh, EmbreeAccel> m_impl;
};

}  // namespace tray
