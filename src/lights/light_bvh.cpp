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

}  // namespace

void LightBvh::build(std::vector<LightEntry> entries) {
  m_refs.clear();
  m_nodes.clear();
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
  m_nodes.resize(2 * entries.size() - 1);
  build_node(0, kNone, entries.data(), uint32_t(entries.size()), 0);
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

LightBounds LightBvh::build_node(uint32_t id, uint32_t parent, LightEntry* refs, uint32_t count, int depth) {
  m_nodes[id].parent = parent;
  if (count == 1) {
    const LightBounds& b = refs[0].bounds;
    m_nodes[id].importance = ImportanceBounds(b);
    m_nodes[id].link = kLeaf | refs[0].light;
    m_leaf_of[refs[0].light] = id;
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
  m_nodes[id].link = right;
  LightBounds lb, rb;
  auto build_left = [&] { lb = build_node(left, id, refs, mid, depth + 1); };
  auto build_right = [&] { rb = build_node(right, id, refs + mid, count - mid, depth + 1); };
  if (count >= kParallelThreshold)
    tbb::parallel_invoke(build_left, build_right);
  else
    build_left(), build_right();
  LightBounds b = merge(lb, rb);
  m_nodes[id].importance = ImportanceBounds(b);
  return b;
}

bool LightBvh::pick(Vec3 p, Vec3 n, float u_in, uint32_t& entry, double& pmf) const {
  if (m_nodes.empty()) return false;
  double u = double(u_in);
  pmf = 1;
  uint32_t id = 0;
  while (!m_nodes[id].leaf()) {
    const uint32_t l = id + 1, r = m_nodes[id].link;
    const double il = m_nodes[l].importance.eval(p, n), ir = m_nodes[r].importance.eval(p, n);
    if (!(il + ir > 0)) return false;
    const double pl = il / (il + ir);
    if (u < pl) {
      id = l;
      pmf *= pl;
      u = std::min(u / pl, 1.0 - 0x1p-53);
    } else {
      id = r;
      pmf *= 1 - pl;
      u = std::min((u - pl) / (1 - pl), 1.0 - 0x1p-53);
    }
  }
  entry = m_nodes[id].link & ~kLeaf;
  return pmf > 0;
}

double LightBvh::pmf(Vec3 p, Vec3 n, uint32_t i) const {
  if (i >= m_leaf_of.size() || m_leaf_of[i] == kNone) return 0;
  double pmf = 1;
  uint32_t id = m_leaf_of[i];
  for (uint32_t parent = m_nodes[id].parent; parent != kNone; id = parent, parent = m_nodes[id].parent) {
    const uint32_t l = parent + 1, r = m_nodes[parent].link;
    const double il = m_nodes[l].importance.eval(p, n), ir = m_nodes[r].importance.eval(p, n);
    if (!(il + ir > 0)) return 0;
    const double pl = il / (il + ir);
    pmf *= id == l ? pl : 1 - pl;
  }
  return pmf;
}

}  // namespace tray
