// The default accelerator: an 8-wide BVH over every primitive of the scene.
//
// Built in two steps: a binary tree by the binned surface area heuristic (Wald 2007), in
// parallel with oneTBB, then collapsed into nodes of up to 8 children, always opening the
// child of largest surface area (as Embree's wide BVHs; Wald, Benthin, Boulos 2008). Nodes are
// stored as structures of arrays (lower_x[8], upper_x[8], ...), so one ray is tested against
// all 8 boxes at once with AVX2; a scalar kernel does the same work without SIMD. A leaf holds
// up to 4 primitives in the lanes of one Leaf4: triangles keep their vertices there, as
// structures of arrays, and are tested four at a time with the watertight algorithm of Woop,
// Benthin and Wald 2013 (the ray's shear computed once per ray); other shapes and instances
// are tested through the scene geometry. The SAH counts leaves in blocks of four, so leaves fill up,
// and each shape or cut-out tested one by one as a block of its own, so they leave the triangles' leaves.
// The triangles of fibre tubes (SceneGeometry::is_fibre_triangle) are triangle lanes too, seen
// from their front only.
#pragma once
#include <cstdint>
#include <vector>

#include "accel/scene_geometry.h"
#include "geometry/watertight.h"

namespace tray {

class Bvh {
 public:
  static constexpr int kWidth = 8;
  static constexpr int kMaxLeafSize = 4;

  struct alignas(32) Node {
    // Left uninitialised: the builder sets every slot, and zeroing each new node first cost a
    // measurable share of building a large mesh.
    Node() {}
    float lo_x[kWidth], hi_x[kWidth], lo_y[kWidth], hi_y[kWidth], lo_z[kWidth], hi_z[kWidth];
    uint32_t child[kWidth];  // see kLeaf / kEmpty
  };
  // A child entry with the top bit set is a leaf: bits 0..28 hold its Leaf4, bit 30 says that
  // some of its lanes are not triangles, bit 29 that some are fibres' triangles.
  static constexpr uint32_t kLeaf = 0x80000000u;
  static constexpr uint32_t kHasShapes = 0x40000000u;
  static constexpr uint32_t kHasFibres = 0x20000000u;
  static constexpr uint32_t kEmpty = 0xffffffffu;

  // The primitives of one leaf, one per lane. A triangle lane holds its vertices; lanes of
  // other shapes (their prim with kShapeLane set) and empty lanes (kNoPrim) hold NaN vertices,
  // which no ray hits.
  struct alignas(16) Leaf4 {
    Leaf4() {}  // uninitialised, as Node: fill_leaf sets every lane
    float v[9][4];  // p0.x, p0.y, p0.z, p1.x, ..., p2.z of each lane
    uint32_t prim[4];
  };
  static constexpr uint32_t kShapeLane = 0x80000000u;
  static constexpr uint32_t kFibreLane = 0x40000000u;  // a triangle lane seen from its front only
  static constexpr uint32_t kNoPrim = 0xffffffffu;

  void build(const SceneGeometry& geometry);
  bool intersect(const Ray& ray, Hit& hit) const { return m_simd ? traverse<true, false>(ray, &hit) : traverse<false, false>(ray, &hit); }
  bool occluded(const Ray& ray) const { return m_simd ? traverse<true, true>(ray, nullptr) : traverse<false, true>(ray, nullptr); }
  // Both queries of a path vertex in one traversal: the closest hit of `ray` and whether
  // `shadow` is blocked. The two rays share the node loads and the loop's branches, and their
  // independent arithmetic interleaves. Each answer is bit for bit that of the single query:
  // `ray` visits its nodes in the same order as intersect does.
  struct PairResult {
    bool hit, occluded;
  };
  PairResult intersect_and_occluded(const Ray& ray, Hit& hit, const Ray& shadow) const {
    return m_simd ? traverse_pair<true>(ray, hit, shadow) : traverse_pair<false>(ray, hit, shadow);
  }
  size_t memory_bytes() const { return m_nodes.size() * sizeof(Node) + m_leaves.size() * sizeof(Leaf4); }

  // Chooses the AVX2 kernel (the default when built for x86-64-v3) or the scalar one.
  void use_simd(bool on) { m_simd = on && simd_available(); }
  static bool simd_available();
  size_t node_count() const { return m_nodes.size(); }

 private:
  template <bool kSimd, bool kAnyHit>
  bool traverse(const Ray& ray, Hit* hit) const;
  template <bool kSimd>
  PairResult traverse_pair(const Ray& ray, Hit& hit, const Ray& shadow) const;
  // A leaf's primitives against one ray: returns whether one was hit, and for closest-hit
  // queries narrows t_max and writes the hit.
  template <bool kSimd, bool kAnyHit>
  bool test_leaf(uint32_t code, const Ray& ray, const RayShear& shear, float& t_max, Hit* hit) const;
  uint32_t make_leaf(const uint32_t* prims, uint32_t count);
  void fill_leaf(Leaf4& leaf, const uint32_t* prims, uint32_t count) const;

  SceneGeometry m_geometry;
  std::vector<Node> m_nodes;
  std::vector<Leaf4> m_leaves;
  uint32_t m_root = kEmpty;  // a leaf or node 0
  bool m_simd = true;
};

}  // namespace tray
