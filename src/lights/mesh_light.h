// The emissive triangles of one mesh as a single light: a triangle is picked with probability
// proportional to its area, then a point uniformly on it, so the area density is 1 / A_total
// everywhere on the emitter; converted to solid angle as pdf_w = d^2 / (|cos_l| A_total).
#pragma once
#include <optional>
#include <vector>

#include "lights/light_sample.h"
#include "scene/mesh.h"

namespace tray {

struct MeshLight {
  uint32_t mesh = 0;                  // index in Scene::meshes
  const Mesh* geometry = nullptr;     // set by Scene::prepare
  std::vector<uint32_t> triangles;    // the emissive triangles
  std::vector<Rgb> radiance;          // per entry of `triangles`
  std::vector<int32_t> slot;          // per mesh triangle: its entry in `triangles`, or -1
  std::vector<float> cdf;             // by area, over `triangles`; back() == 1
  std::vector<float> area;            // per entry of `triangles`
  float total_area = 0;
  bool two_sided = false;

  // Fills cdf and total_area from the mesh (call once the mesh is in world space).
  void finish(const Mesh& m);

  Rgb emitted(uint32_t tri, Vec3 n, Vec3 w) const {
    int32_t s = slot_of(tri);
    if (s < 0) return Rgb(0.0f);
    return (two_sided || dot(n, w) > 0) ? radiance[size_t(s)] : Rgb(0.0f);
  }

  // The entry of mesh triangle tri in `triangles` (-1 when it does not emit).
  int32_t slot_of(uint32_t tri) const { return slot.empty() ? int32_t(tri) : slot[tri]; }

  // A point of the emitter: a triangle picked by area, then a uniform point on it.
  std::optional<LightSample> sample_li(Vec3 ref, Vec2 u) const;
  // A uniform point on the triangle of entry s alone (its density is 1 / area[s]).
  std::optional<LightSample> sample_triangle_li(uint32_t s, Vec3 ref, Vec2 u) const;
  double power() const;

 private:
  std::optional<LightSample> sample_point(size_t i, Vec3 ref, Vec2 u, float area_norm) const;
};

}  // namespace tray
