// How next-event estimation picks lights: every light at each vertex ("all", as the t-ray
// report), one light chosen with probability proportional to its power ("power") or uniformly
// ("uniform"), or one light (or one emissive triangle of a mesh) chosen by a light BVH in
// proportion to a bound on what it sends to the shading point ("bvh", lights/light_bvh.h),
// with the infinite lights sharing the probability of the tree's root equally, as pbrt-v4's
// BVH light sampler does. The probability of each light is what MIS weights need.
#pragma once
#include <string>
#include <vector>

#include "core/distribution.h"
#include "lights/light.h"
#include "lights/light_bvh.h"

namespace tray {

enum class LightSelection { kAll, kPower, kUniform, kBvh };

// Parses "all", "power", "uniform" or "bvh"; throws std::invalid_argument otherwise.
LightSelection parse_light_selection(const std::string& s);

// One light chosen for a shadow ray: with the bvh selection, a mesh light's single triangle
// (slot >= 0, an index in MeshLight::triangles); otherwise the whole light (slot -1).
struct LightPick {
  uint32_t light = 0;
  int32_t slot = -1;
  float prob = 0;
};

class LightSampler {
 public:
  // Mesh lights with more emissive triangles than this are one entry of the light BVH, their
  // triangles picked by area: the tree takes about 240 bytes a triangle while it is built.
  static constexpr size_t kMaxTriangleEntries = size_t(1) << 21;

  // Call once the lights are in world space (mesh lights finished). With bvh, mesh lights of
  // more than max_triangle_entries emissive triangles are one entry of the tree.
  void build(const std::vector<Light>& lights, LightSelection mode, size_t max_triangle_entries = kMaxTriangleEntries);
  LightSelection mode() const { return m_mode; }
  // Picks a light for the shading point p with geometric normal n, with u in [0, 1) (not for
  // kAll): false when no light can reach p.
  bool pick(Vec3 p, Vec3 n, float u, LightPick& out) const;
  // The probability that one pick at (p, n) chooses light i (1 for kAll); with slot >= 0, that
  // it chooses that emissive triangle of mesh light i (bvh only).
  float probability(uint32_t i, int32_t slot, Vec3 p, Vec3 n) const;
  // Whether picks choose single triangles of light i (a mesh light with the bvh selection).
  bool per_triangle(uint32_t i) const { return i < m_per_triangle.size() && m_per_triangle[i]; }


  // The solid-angle density with which next-event estimation from (ref, ref_n) reaches the
  // point p (normal n) of light i, triangle `tri` of its mesh, picking included: what MIS
  // weighs a BRDF sample that hit the light against.
  float surface_pdf(const std::vector<Light>& lights, uint32_t i, uint32_t tri, Vec3 ref, Vec3 ref_n, Vec3 p, Vec3 n) const {
    if (m_single >= 0 && m_single_slot < 0) return surface_pdf_li(lights[i], ref, p, n);  // the only light
    return surface_pdf_general(lights, i, tri, ref, ref_n, p, n);
  }
  // The same for infinite light i, reached by a ray that left the scene in a direction that the
  // light's own sample_li picks with density pdf_li (escaped_emitted gives both).
  float escaped_pdf(uint32_t i, Vec3 ref, Vec3 ref_n, float pdf_li) const { return probability(i, -1, ref, ref_n) * pdf_li; }

 private:
  LightSelection m_mode = LightSelection::kAll;
  std::vector<float> m_prob;
  Distribution1D m_dist;
  // bvh: the tree over the lights with a position, each light's first entry in it (a mesh
  // light's triangles follow one another), and the infinite lights with their equal share.
  LightBvh m_bvh;
  std::vector<uint32_t> m_first_entry;
  std::vector<bool> m_per_triangle;
  std::vector<uint32_t> m_infinite;
  float m_infinite_each = 0;
  double m_tree_share = 0;
  // The only light when there is one (with bvh: one leaf and no infinite light): every pick
  // is it, with probability 1, at no cost.
  int32_t m_single = -1, m_single_slot = -1;
  float surface_pdf_general(const std::vector<Light>& lights, uint32_t i, uint32_t tri, Vec3 ref, Vec3 ref_n, Vec3 p, Vec3 n) const;
};

}  // namespace tray
