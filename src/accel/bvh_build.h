// Binned-SAH construction of a binary BVH over primitive boxes (Wald 2007, "On fast
// Construction of SAH-based Bounding Volume Hierarchies"), in parallel with oneTBB. The result
// is a tree of BuildNodes over a permutation of the primitives, to be turned into the layout an
// accelerator traverses.
#pragma once
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "core/bounds.h"

namespace tray {

struct BuildNode {
  Bounds3 box;
  BuildNode* child[2] = {nullptr, nullptr};  // both null for a leaf
  uint32_t begin = 0, count = 0;             // leaf: range in BinaryBvh::order
  bool is_leaf() const { return child[0] == nullptr; }
};

struct BinaryBvh {
  BuildNode* root = nullptr;
  std::vector<uint32_t> order;   // primitive ids, leaves' ranges index into it
  std::deque<std::deque<BuildNode>> storage;  // owns the nodes (one deque per worker)
  size_t node_count = 0;
};

struct BuildOptions {
  int max_leaf_size = 4;
  // Primitives a leaf tests at once (SIMD lanes): the SAH counts a leaf's cost in blocks of
  // this many, so leaves fill their lanes (as Embree's builders do).
  int block_size = 1;
  float traversal_cost = 1.0f;      // relative to the cost of one primitive (block) test
  int bins = 16;
  // Primitives (by index, nonzero) that get a leaf of their own: object instances, whose test
  // is a traversal of their own, so that a ray tests only those whose boxes it enters. Empty:
  // none.
  std::span<const uint8_t> alone;
  // Primitives (by index, nonzero) that a leaf tests one by one rather than in its lanes
  // (analytic shapes, cut-outs): each costs a whole block in the SAH, so that rays meet them
  // only where they enter their own boxes. Empty: none.
  std::span<const uint8_t> scalar;
};

BinaryBvh build_binary_bvh(std::span<const Bounds3> boxes, const BuildOptions& options);

}  // namespace tray
