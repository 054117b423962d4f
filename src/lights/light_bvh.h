// A tree over the lights of a scene that have a position (every light but the infinite ones;
// each emissive triangle of a mesh on its own), for choosing the light of a shadow ray in
// proportion to what it may send to the shading point (Conty Estevez and Kulla 2018,
// "Importance Sampling of Many Lights with Adaptive Tree Splitting"; pbrt-v4 sec. 12.6.3).
// A pick descends from the root, entering each child with probability proportional to its
// importance (lights/light_bounds.h); the probability of a given light is the product of
// those choices along its path, which pmf() recomputes from the leaf up, as MIS needs for
// lights hit by BRDF-sampled rays. The tree is built top-down as a binary tree by binning,
// minimising the surface area orientation heuristic (power x orientation measure x box area),
// then collapsed into nodes of up to four children, whose importances are evaluated together
// (ImportanceBounds4): a pick takes half the steps, each one evaluation in four AVX2 lanes.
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
  bool single_leaf() const { return m_single; }
  size_t size() const { return m_refs.size(); }
  const Ref& entry(uint32_t i) const { return m_refs[i]; }
  size_t memory_bytes() const { return m_nodes.size() * sizeof(Node) + m_refs.size() * (sizeof(Ref) + sizeof(uint32_t)); }
  size_t node_count() const { return m_nodes.size(); }

  // Picks an entry for point p with unit surface normal n (zero for none) with u in [0, 1):
  // false when no entry can light p. pmf is the probability of the entry picked.
  bool pick(Vec3 p, Vec3 n, float u, uint32_t& entry, double& pmf) const;
  // The probability with which pick chooses entry i at (p, n).
  double pmf(Vec3 p, Vec3 n, uint32_t i) const;

  // Evaluates the nodes' importances in AVX2 lanes (the default when built for x86-64-v3) or
  // lane by lane; the picks and probabilities are the same bits either way.
  void use_simd(bool on) { m_simd = on && ImportanceBounds4::simd_available(); }

 private:
  static constexpr uint32_t kNone = 0xffffffffu, kLeaf = 0x80000000u;
  // Up to four children each: an inner node's index, or kLeaf | an entry, or kNone. Nodes are
  // in depth-first order, the root first.
  struct alignas(64) Node {
    ImportanceBounds4 bounds;
    uint32_t child[4] = {kNone, kNone, kNone, kNone};
    uint32_t parent = kNone;  // kNone for the root
    uint32_t slot = 0;        // this node's lane in its parent
  };
  // The binary tree while it is built: a subtree of k leaves takes 2k - 1 consecutive nodes
  // (an inner node's first child follows it, its second is `link`), so subtrees build in
  // parallel.
  struct BinaryNode {
    ImportanceBounds importance;
    uint32_t link = 0;  // inner nodes: the second child; leaves: kLeaf | the entry
    bool leaf() const { return link & kLeaf; }
  };
  // Builds the binary subtree of entries[0, count) at node id; returns its bounds. During the
  // build an entry's `light` holds its index in the caller's list.
  LightBounds build_node(std::vector<BinaryNode>& nodes, uint32_t id, LightEntry* entries, uint32_t count, int depth);
  // Makes the node of up to four children under binary inner node `id`; returns its index.
  uint32_t collapse(const std::vector<BinaryNode>& nodes, uint32_t id, uint32_t parent, uint32_t slot);

  std::vector<Ref> m_refs;
  std::vector<Node> m_nodes;        // m_nodes[0] is the root
  std::vector<uint32_t> m_leaf_of;  // per entry: its node << 2 | its lane there, or kNone
  bool m_single = false;            // one entry, the root's only child: picked with probability 1
  bool m_simd = true;
};

}  // namespace tray
