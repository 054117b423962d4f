// A binary tree over the lights of a scene that have a position (every light but the infinite
// ones; each emissive triangle of a mesh on its own), for choosing the light of a shadow ray
// in proportion to what it may send to the shading point (Conty Estevez and Kulla 2018,
// "Importance Sampling of Many Lights with Adaptive Tree Splitting"; pbrt-v4 sec. 12.6.3).
// A pick descends from the root, entering each child with probability proportional to its
// importance (lights/light_bounds.h); the probability of a given light is the product of
// those choices along its path, which pmf() recomputes from the leaf up, as MIS needs for
// lights hit by BRDF-sampled rays. The tree is built top-down by binning, minimising the
// surface area orientation heuristic (power x orientation measure x box area).
#pragma once
#include <cstdint>
#include <vector>

#include "lights/light_bounds.h"

namespace tray {

struct LightEntry {
  uint32_t light = 0;  // index in Scene::lights
  int32_t slot = -1;   // the emissive triangle of a mesh light (its index in MeshLight::triangles)
  LightBounds bounds;
};

class LightBvh {
 public:
  struct Ref {
    uint32_t light;
    int32_t slot;
  };

  // Entries without power are left out: they are never picked and have probability 0. The
  // entries' storage is reused for the build.
  void build(std::vector<LightEntry> entries);
  bool empty() const { return m_nodes.empty(); }
  bool single_leaf() const { return m_nodes.size() == 1; }
  size_t size() const { return m_refs.size(); }
  const Ref& entry(uint32_t i) const { return m_refs[i]; }
  size_t memory_bytes() const { return m_nodes.size() * sizeof(Node) + m_refs.size() * (sizeof(Ref) + sizeof(uint32_t)); }

  // Picks an entry for point p with unit surface normal n (zero for none) with u in [0, 1):
  // false when no entry can light p. pmf is the probability of the entry picked.
  bool pick(Vec3 p, Vec3 n, float u, uint32_t& entry, double& pmf) const;
  // The probability with which pick chooses entry i at (p, n).
  double pmf(Vec3 p, Vec3 n, uint32_t i) const;

 private:
  // Nodes in depth-first order: an inner node's first child follows it, its second is `right`.
  // A subtree of k leaves takes 2k - 1 consecutive nodes, so subtrees build in parallel.
  // One cache line a node.
  struct Node {
    ImportanceBounds importance;
    uint32_t link = 0;  // inner nodes: the second child; leaves: kLeaf | the entry
    uint32_t parent = kNone;
    bool leaf() const { return link & kLeaf; }
  };
  static constexpr uint32_t kNone = 0xffffffffu, kLeaf = 0x80000000u;
  // Builds the subtree of entries[0, count) at node id; returns its bounds. During the build an
  // entry's `light` holds its index in the caller's list.
  LightBounds build_node(uint32_t id, uint32_t parent, LightEntry* entries, uint32_t count, int depth);

  std::vector<Ref> m_refs;
  std::vector<Node> m_nodes;        // m_nodes[0] is the root
  std::vector<uint32_t> m_leaf_of;  // per entry: its leaf, or kNone
};

}  // namespace tray
