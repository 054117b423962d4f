#include "accel/bvh_build.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <mutex>
#include <numeric>

namespace tray {

namespace {

// Past this depth splits are medians of the widest axis, so every tree stays shallow enough
// for fixed-size traversal stacks whatever the input.
constexpr int kMaxSahDepth = 48;
constexpr uint32_t kParallelThreshold = 8192;
constexpr int kMaxBins = 32;

// The bin of a centre coordinate; NaN and values outside the range land in the end bins.
inline int bin_index(float c, float lo, float scale, int bins) {
  float f = (c - lo) * scale;
  return f > 0 ? (f < float(bins - 1) ? int(f) : bins - 1) : 0;
}

struct PrimRef {
  Bounds3 box;
  Vec3 c;
  uint32_t id;
};

struct Builder {
  std::vector<PrimRef>& refs;
  const BuildOptions& opt;
  tbb::enumerable_thread_specific<std::deque<BuildNode>> nodes;
  std::atomic<size_t> count{0};

  float blocks(uint32_t n) const {
    uint32_t b = uint32_t(std::max(opt.block_size, 1));
    return float((n + b - 1) / b);
  }

  BuildNode* make() {
    ++count;
    return &nodes.local().emplace_back();
  }

  // The boxes of a range of references and of their centres, in parallel for large ranges.
  void range_bounds(uint32_t begin, uint32_t end, Bounds3& box, Bounds3& cbox) {
    struct B {
      Bounds3 box, cbox;
    };
    auto body = [&](const tbb::blocked_range<uint32_t>& r, B b) {
      for (uint32_t i = r.begin(); i != r.end(); ++i) {
        b.box.expand(refs[i].box);
        b.cbox.expand(refs[i].c);
      }
      return b;
    };
    B b;
    if (end - begin >= kParallelThreshold)
      b = tbb::parallel_reduce(tbb::blocked_range<uint32_t>(begin, end, 4096), B{}, body,
                               [](B a, const B& c) { return B{merge(a.box, c.box), merge(a.cbox, c.cbox)}; });
    else
      b = body(tbb::blocked_range<uint32_t>(begin, end), B{});
    box = b.box;
    cbox = b.cbox;
  }

  struct Bins {
    Bounds3 box[3][kMaxBins];
    uint32_t count[3][kMaxBins] = {};
  };

  // Bins the references' centres along all three axes (in parallel for large ranges).
  void bin(uint32_t begin, uint32_t end, const Bounds3& cbox, int bins, Bins& out) {
    Vec3 ext = cbox.extent();
    float scale[3], lo[3];
    for (int a = 0; a < 3; ++a) {
      scale[a] = ext[a] > 0 && ext[a] < kInfinity ? float(bins) / ext[a] : 0.0f;
      lo[a] = cbox.lo[a];
    }
    auto body = [&](const tbb::blocked_range<uint32_t>& r, Bins& b) {
      for (uint32_t i = r.begin(); i != r.end(); ++i)
        for (int a = 0; a < 3; ++a) {
          int k = bin_index(refs[i].c[a], lo[a], scale[a], bins);
          b.count[a][k]++;
          b.box[a][k].expand(refs[i].box);
        }
    };
    if (end - begin < kParallelThreshold) {
      body(tbb::blocked_range<uint32_t>(begin, end), out);
      return;
    }
    tbb::enumerable_thread_specific<Bins> local;
    tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, 4096),
                      [&](const tbb::blocked_range<uint32_t>& r) { body(r, local.local()); });
    for (const Bins& l : local)
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < bins; ++k) {
          out.count[a][k] += l.count[a][k];
          out.box[a][k].expand(l.box[a][k]);
        }
  }

  BuildNode* build(uint32_t begin, uint32_t end, int depth) {
    BuildNode* node = make();
    Bounds3 box, cbox;
    range_bounds(begin, end, box, cbox);
    node->box = box;
    uint32_t n = end - begin;
    auto leaf = [&] {
      node->begin = begin;
      node->count = n;
      return node;
    };
    if (n == 1) return leaf();

    // Best binned split over the three axes.
    const int bins = std::min(opt.bins, kMaxBins);
    float best_cost = kInfinity;
    int best_axis = -1, best_bin = -1;
    Vec3 ext = cbox.extent();
    Bins binned;
    bin(begin, end, cbox, bins, binned);
    for (int axis = 0; axis < 3; ++axis) {
      if (!(ext[axis] > 0 && ext[axis] < kInfinity)) continue;
      const Bounds3* bbox = binned.box[axis];
      const uint32_t* bcount = binned.count[axis];
      float right_area[kMaxBins];
      uint32_t right_count[kMaxBins];
      Bounds3 acc;
      uint32_t cnt = 0;
      for (int b = bins - 1; b > 0; --b) {
        acc.expand(bbox[b]);
        cnt += bcount[b];
        right_area[b] = acc.surface_area();
        right_count[b] = cnt;
      }
      acc = Bounds3{};
      cnt = 0;
      for (int b = 0; b < bins - 1; ++b) {
        acc.expand(bbox[b]);
        cnt += bcount[b];
        if (cnt == 0 || right_count[b + 1] == 0) continue;
        float cost = acc.surface_area() * blocks(cnt) + right_area[b + 1] * blocks(right_count[b + 1]);
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = b;
        }
      }
    }
    float area = std::max(box.surface_area(), 1e-30f);
    float split_cost = opt.traversal_cost + best_cost / area;
    if (n <= uint32_t(opt.max_leaf_size) && (best_axis < 0 || blocks(n) <= split_cost)) return leaf();

    uint32_t mid = begin;
    if (best_axis >= 0 && depth < kMaxSahDepth) {
      int axis = best_axis;
      float scale = float(bins) / ext[axis], lo = cbox.lo[axis];
      auto it = std::partition(refs.begin() + begin, refs.begin() + end, [&](const PrimRef& r) {
        return bin_index(r.c[axis], lo, scale, bins) <= best_bin;
      });
      mid = uint32_t(it - refs.begin());
    }
    if (mid == begin || mid == end) {
      int axis = max_dimension(ext);
      mid = begin + n / 2;
      std::nth_element(refs.begin() + begin, refs.begin() + mid, refs.begin() + end,
                       [&](const PrimRef& a, const PrimRef& b) { return a.c[axis] < b.c[axis]; });
    }
    if (n >= kParallelThreshold) {
      tbb::parallel_invoke([&] { node->child[0] = build(begin, mid, depth + 1); },
                           [&] { node->child[1] = build(mid, end, depth + 1); });
    } else {
      node->child[0] = build(begin, mid, depth + 1);
      node->child[1] = build(mid, end, depth + 1);
    }
    return node;
  }
};

}  // namespace

BinaryBvh build_binary_bvh(std::span<const Bounds3> boxes, const BuildOptions& opt) {
  BinaryBvh out;
  std::vector<PrimRef> refs(boxes.size());
  tbb::parallel_for(size_t(0), boxes.size(), [&](size_t i) {
    Vec3 c = boxes[i].center();
    for (int a = 0; a < 3; ++a)
      if (!(std::fabs(c[a]) < kInfinity)) c[a] = 0;  // the sorts below need ordered keys
    refs[i] = {boxes[i], c, uint32_t(i)};
  });
  if (refs.empty()) return out;
  Builder b{refs, opt, {}, {}};
  out.root = b.build(0, uint32_t(refs.size()), 0);
  out.node_count = b.count;
  out.order.resize(refs.size());
  for (size_t i = 0; i < refs.size(); ++i) out.order[i] = refs[i].id;
  for (auto& d : b.nodes) out.storage.push_back(std::move(d));
  return out;
}

}  // namespace tray
