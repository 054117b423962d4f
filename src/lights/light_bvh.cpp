#include "lights/light_bvh.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tray {

namespace {

constexpr int kBins = 12;
// Past this depth splits are medians, so that no input makes the tree (and the recursion that
// builds it, or a pmf's walk up) deeper than about 48 + log2(entries).
constexpr int kMaxSaohDepth = 48;
constexpr uint32_t kParallelThreshold = 4096;
// Above this many entries a node's split is chosen by power and box area alone: at the top of
// a large tree the boxes decide, and skipping the cones halves the binning's work.
constexpr uint32_t kConeThreshold = 1024;

// The surface area orientation heuristic of a cluster (Conty Estevez and Kulla 2018, sec. 4.4).
double saoh(const LightBounds& b, double kr) {
  if (!(b.phi > 0)) return 0;
  return b.phi * orientation_measure(b.cos_o, b.cos_e) * kr * double(b.box.surface_area());
}

// The children of the node that collapses binary inner node `id`: its two, then, while there is
// room, the inner child of the largest power x bounding sphere area opened into its own two (as
// the scene BVH opens the child of largest area). Returns their number.
template <typename BinaryNode>
int four_children(const std::vector<BinaryNode>& nodes, uint32_t id, uint32_t* kids) {
  kids[0] = id + 1, kids[1] = nodes[id].link;
  int n = 2;
  while (n < 4) {
    int best = -1;
    double best_size = -1;
    for (int k = 0; k < n; ++k) {
      const BinaryNode& c = nodes[kids[k]];
      const double size = c.importance.phi * double(c.importance.r) * double(c.importance.r);
      if (!c.leaf() && size > best_size) best = k, best_size = size;
    }
    if (best < 0) break;
    const uint32_t open = kids[best];
    kids[best] = open + 1;
    kids[n++] = nodes[open].link;
  }
  return n;
}

// How many nodes collapsing the binary subtree at inner node `id` makes.
template <typename BinaryNode>
size_t count_collapsed(const std::vector<BinaryNode>& nodes, uint32_t id) {
  uint32_t kids[4];
  const int n = four_children(nodes, id, kids);
  size_t count = 1;
  for (int k = 0; k < n; ++k)
    if (!nodes[kids[k]].leaf()) count += count_collapsed(nodes, kids[k]);
  return count;
}

}  // namespace

void LightBvh::build(std::vector<LightEntry> entries) {
  m_refs.clear();
  m_nodes.clear();
  m_single = false;
  if (entries.size() >= kLeaf) throw std::length_error("the light BVH holds at most 2^31 lights");
  m_leaf_of.assign(entries.size(), kNone);
  m_refs.reserve(entries.size());
  for (uint32_t i = 0; i < entries.size(); ++i) {
    m_refs.push_back({entries[i].light, entries[i].slot});
    entries[i].light = i;
  }
  auto unused = [](const LightEntry& e) { return !(e.bounds.phi > 0 && std::isfinite(e.bounds.phi) && !e.bounds.box.empty()); };
  entries.erase(std::remove_if(entries.begin(), entries.end(), unused), entries.end());
  if (entries.empty()) return;
  if (entries.size() == 1) {
    m_single = true;
    Node& root = m_nodes.emplace_back();
    root.bounds.set(0, ImportanceBounds(entries[0].bounds));
    root.child[0] = kLeaf | entries[0].light;
    m_leaf_of[entries[0].light] = 0;
    return;
  }
  std::vector<BinaryNode> binary(2 * entries.size() - 1);
  build_node(binary, 0, entries.data(), uint32_t(entries.size()), 0);
  std::vector<LightEntry>().swap(entries);  // the binary tree holds what the nodes need
  // Sized first: growing by doubling would hold up to twice the nodes beside the binary tree.
  m_nodes.reserve(count_collapsed(binary, 0));
  collapse(binary, 0, kNone, 0);
}

uint32_t LightBvh::collapse(const std::vector<BinaryNode>& nodes, uint32_t id, uint32_t parent, uint32_t slot) {
  uint32_t kids[4];
  const int n = four_children(nodes, id, kids);
  const uint32_t node = uint32_t(m_nodes.size());
  m_nodes.emplace_back();
  m_nodes[node].parent = parent;
  m_nodes[node].slot = slot;
  for (int k = 0; k < n; ++k) {
    const BinaryNode& c = nodes[kids[k]];
    uint32_t code;
    if (c.leaf()) {
      code = c.link;
      m_leaf_of[c.link & ~kLeaf] = node << 2 | uint32_t(k);
    } else {
      code = collapse(nodes, kids[k], node, uint32_t(k));
    }
    m_nodes[node].bounds.set(k, c.importance);
    m_nodes[node].child[k] = code;
  }
  return node;
}

namespace {

// What binning keeps of the entries in one bin: their box, power and the cone about the mean
// of their axes that holds all their cones (wider than their exact union, found without
// inverse cosines; it only guides the choice of a split).
struct Bin {
  Bounds3 box;
  double phi = 0;
  double wx = 0, wy = 0, wz = 0;
  double cos_o = 1;
  float cos_e = 1;
  bool two_sided = false;
  uint32_t count = 0;
  Vec3 axis() const {
    const double l = std::sqrt(wx * wx + wy * wy + wz * wz);
    return l > 1e-6 * double(count) ? Vec3(float(wx / l), float(wy / l), float(wz / l)) : Vec3(0.0f);
  }
  LightBounds bounds() const {
    LightBounds b;
    if (count == 0) return b;
    b.box = box;
    b.phi = phi;
    Vec3 a = axis();
    b.w = a == Vec3(0.0f) ? Vec3(0, 0, 1) : a;
    b.cos_o = a == Vec3(0.0f) ? -1.0f : float(cos_o);
    b.cos_e = cos_e;
    b.two_sided = two_sided;
    return b;
  }
};

}  // namespace

LightBounds LightBvh::build_node(std::vector<BinaryNode>& nodes, uint32_t id, LightEntry* refs, uint32_t count, int depth) {
  if (count == 1) {
    const LightBounds& b = refs[0].bounds;
    nodes[id].importance = ImportanceBounds(b);
    nodes[id].link = kLeaf | refs[0].light;
    return b;
  }
  Bounds3 box, cbox;
  for (uint32_t i = 0; i < count; ++i) {
    box.expand(refs[i].bounds.box);
    cbox.expand(refs[i].bounds.box.center());
  }
  const Vec3 ext = box.extent(), cext = cbox.extent();
  const float longest = std::max(ext.x, std::max(ext.y, ext.z));
  bool axis_ok[3];
  float scale[3];
  for (int a = 0; a < 3; ++a) {
    axis_ok[a] = cext[a] > 0 && cext[a] < INFINITY;
    scale[a] = axis_ok[a] ? float(kBins) / cext[a] : 0.0f;
  }
  auto bin_of = [&](const Vec3& c, int axis) {
    float f = (c[axis] - cbox.lo[axis]) * scale[axis];
    return f > 0 ? std::min(int(f), kBins - 1) : 0;
  };
  // The best binned split over the three axes (two entries need no search).
  double best_cost = INFINITY;
  int best_axis = -1, best_bin = -1;
  if (count > 2 && depth < kMaxSaohDepth && (axis_ok[0] || axis_ok[1] || axis_ok[2])) {
    Bin bins[3][kBins];
    for (uint32_t i = 0; i < count; ++i) {
      const LightBounds& e = refs[i].bounds;
      const Vec3 c = e.box.center();
      for (int a = 0; a < 3; ++a) {
        if (!axis_ok[a]) continue;
        Bin& b = bins[a][bin_of(c, a)];
        b.box.expand(e.box);
        b.phi += e.phi;
        b.wx += double(e.w.x), b.wy += double(e.w.y), b.wz += double(e.w.z);
        b.cos_e = std::min(b.cos_e, e.cos_e);
        b.two_sided = b.two_sided || e.two_sided;
        ++b.count;
      }
    }
    const bool cones = count <= kConeThreshold;
    Vec3 axes[3][kBins];
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < kBins; ++k) axes[a][k] = bins[a][k].axis();
    for (uint32_t i = 0; cones && i < count; ++i) {
      const LightBounds& e = refs[i].bounds;
      const Vec3 c = e.box.center();
      const double co = double(e.cos_o), so = std::sqrt(std::max(0.0, 1 - co * co));
      for (int a = 0; a < 3; ++a) {
        if (!axis_ok[a]) continue;
        const int k = bin_of(c, a);
        const double cd = std::clamp(double(dot(axes[a][k], e.w)), -1.0, 1.0);
        bins[a][k].cos_o = std::min(bins[a][k].cos_o, cos_of_sum(cd, std::sqrt(1 - cd * cd), co, so));
      }
    }
    if (!cones)
      for (auto& axis_bins : bins)
        for (Bin& b : axis_bins) b.wx = b.wy = b.wz = 0;  // every bin: any direction
    for (int axis = 0; axis < 3; ++axis) {
      if (!axis_ok[axis]) continue;
      const double kr = double(longest) / double(std::max(ext[axis], 1e-30f));
      // Sweeps from both ends; empty bins change neither side, so they are skipped (most bins
      // of small nodes are empty).
      double right[kBins];
      LightBounds acc;
      double cost_acc = 0;
      for (int k = kBins - 1; k > 0; --k) {
        if (bins[axis][k].count) {
          acc = merge(acc, bins[axis][k].bounds());
          cost_acc = saoh(acc, kr);
        }
        right[k] = cost_acc;
      }
      acc = LightBounds{};
      uint32_t left_count = 0;
      for (int k = 0; k < kBins - 1; ++k) {
        if (!bins[axis][k].count) continue;
        acc = merge(acc, bins[axis][k].bounds());
        left_count += bins[axis][k].count;
        if (left_count == count) break;
        double cost = saoh(acc, kr) + right[k + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = k;
        }
      }
    }
  }
  uint32_t mid = 0;
  if (best_axis >= 0)
    mid = uint32_t(std::partition(refs, refs + count, [&](const LightEntry& r) { return bin_of(r.bounds.box.center(), best_axis) <= best_bin; }) - refs);
  if (mid == 0 || mid == count) {
    // The median of the widest spread of centres (or, when every centre is the same, halves).
    mid = count / 2;
    int axis = cext.y > cext.x ? (cext.z > cext.y ? 2 : 1) : (cext.z > cext.x ? 2 : 0);
    if (cext[axis] > 0)
      std::nth_element(refs, refs + mid, refs + count, [&](const LightEntry& a, const LightEntry& b) {
        return a.bounds.box.center()[axis] < b.bounds.box.center()[axis];
      });
  }
  const uint32_t left = id + 1, right = id + 2 * mid;  // the left subtree takes 2 mid - 1 nodes
  nodes[id].link = right;
  LightBounds lb, rb;
  auto build_left = [&] { lb = build_node(nodes, left, refs, mid, depth + 1); };
  auto build_right = [&] { rb = build_node(nodes, right, refs + mid, count - mid, depth + 1); };
  if (count >= kParallelThreshold)
    tbb::parallel_invoke(build_left, build_right);
  else
    build_left(), build_right();
  LightBounds b = merge(lb, rb);
  nodes[id].importance = ImportanceBounds(b);
  return b;
}

bool LightBvh::pick(Vec3 p, Vec3 n, float u_in, uint32_t& entry, double& pmf) const {
  if (m_nodes.empty()) return false;
  if (m_single) {
    entry = m_nodes[0].child[0] & ~kLeaf;
    pmf = 1;
    return true;
  }
  double u = double(u_in);
  pmf = 1;
  uint32_t code = 0;
  do {
    const Node& node = m_nodes[code];
    alignas(32) double imp[4];
    node.bounds.eval(p, n, imp, m_simd);
    const double total = ((imp[0] + imp[1]) + imp[2]) + imp[3];
    if (!(total > 0)) return false;
    // The child whose share of [0, total) holds u total (the last one with importance when
    // rounding puts u total at the end), entered with its share; u is rescaled to that share.
    // Lanes without importance add nothing to the sums, which are total's own.
    const double ut = u * total;
    int k = -1;
    double below = 0, below_k = 0;
    for (int j = 0; j < 4; ++j) {
      if (!(imp[j] > 0)) continue;
      k = j;
      below_k = below;
      below += imp[j];
      if (ut < below) break;
    }
    pmf *= imp[k] / total;
    u = std::clamp((ut - below_k) / imp[k], 0.0, 1.0 - 0x1p-53);
    code = node.child[k];
  } while (!(code & kLeaf));
  entry = code & ~kLeaf;
  return pmf > 0;
}

double LightBvh::pmf(Vec3 p, Vec3 n, uint32_t i) const {
  if (i >= m_leaf_of.size() || m_leaf_of[i] == kNone) return 0;
  if (m_single) return 1;
  double pmf = 1;
  for (uint32_t node = m_leaf_of[i] >> 2, slot = m_leaf_of[i] & 3; node != kNone; slot = m_nodes[node].slot, node = m_nodes[node].parent) {
    alignas(32) double imp[4];
    m_nodes[node].bounds.eval(p, n, imp, m_simd);
    const double total = ((imp[0] + imp[1]) + imp[2]) + imp[3];
    if (!(total > 0)) return 0;
    pmf *= imp[slot] / total;
  }
  return pmf;
}

}  // namespace tray
