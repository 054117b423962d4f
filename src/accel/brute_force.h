// Tests every primitive for every ray: slow, obviously right, the reference for the others.
#pragma once
#include "accel/scene_geometry.h"

namespace tray {

class BruteForce {
 public:
  void build(const SceneGeometry& g) { m_geometry = g; }
  bool intersect(const Ray& ray, Hit& hit) const {
    bool found = false;
    Ray r = ray;
    for (uint32_t i = 0; i < m_geometry.count(); ++i)
      if (m_geometry.intersect(i, r, hit)) {
        r.t_max = hit.t;
        found = true;
      }
    return found;
  }
  bool occluded(const Ray& ray) const {
    for (uint32_t i = 0; i < m_geometry.count(); ++i)
      if (m_geometry.occludes(i, ray)) return true;
    return false;
  }
  size_t memory_bytes() const { return 0; }

 private:
  SceneGeometry m_geometry;
};

}  // namespace tray
