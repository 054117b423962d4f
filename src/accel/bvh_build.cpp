#include "accel/bvh_build.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <bit>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "core/huge_pages.h"

#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#define TRAY_BUILD_SSE 1
#endif

namespace tray {

namespace {

// Past this depth splits are medians of the widest axis, so every tree stays shallow enough
// for fixed-size traversal stacks whatever the input.
constexpr int kMaxSahDepth = 48;
constexpr uint32_t kParallelThreshold = 8192;
constexpr int kMaxBins = 32;

// A coordinate by member pointer: Vec3's operator[] branches on the index.
inline float Vec3::*axis_member(int axis) {
  static constexpr float Vec3::*kMembers[3] = {&Vec3::x, &Vec3::y, &Vec3::z};
  return kMembers[axis];
}

// The bin of a centre coordinate; NaN and values outside the range land in the end bins.
inline int bin_index(float c, float lo, float scale, int bins) {
  float f = (c - lo) * scale;
  return f > 0 ? (f < float(bins - 1) ? int(f) : bins - 1) : 0;
}

// id's top bit marks a primitive of BuildOptions::scalar, where the binning reads it with the
// box.
constexpr uint32_t kScalarBit = 0x80000000u;
struct PrimRef {
  Bounds3 box;
  Vec3 c;
  uint32_t id;
};
// A reference counted in a bin: the number of references in the low 32 bits, of scalar ones
// in the high 32.
inline uint64_t bin_count(const PrimRef& r) { return 1 + (uint64_t(r.id >> 31) << 32); }

#ifdef TRAY_BUILD_SSE
// A reference's box corners and centre in SSE lanes 0-2. Each load runs on into the fields
// after (box.lo into box.hi, box.hi into c, c into id), always within the PrimRef; the
// centre's fourth lane, the id, is zeroed, so that no denormal enters the arithmetic.
inline __m128 box_lo(const PrimRef& r) { return _mm_loadu_ps(&r.box.lo.x); }
inline __m128 box_hi(const PrimRef& r) { return _mm_loadu_ps(&r.box.hi.x); }
inline __m128 centre(const PrimRef& r) { return _mm_blend_ps(_mm_loadu_ps(&r.c.x), _mm_setzero_ps(), 8); }
static_assert(offsetof(PrimRef, c) == 24 && sizeof(PrimRef) == 40);
#endif

struct Builder {
  std::vector<PrimRef>& refs;
  const BuildOptions& opt;
  tbb::enumerable_thread_specific<std::deque<BuildNode>> nodes;

  // Leaves' blocks, counted by a shift when a block is a power of two: the SAH sweep asks for
  // them at every bin, and an integer division there cost as much as the rest of the sweep.
  const uint32_t block = uint32_t(std::max(opt.block_size, 1));
  const int block_shift = std::has_single_bit(block) ? std::countr_zero(block) : -1;
  float blocks(uint32_t n) const {
    return float(block_shift >= 0 ? (n + block - 1) >> block_shift : (n + block - 1) / block);
  }
  // The SAH cost of a leaf of the references a bin count holds: blocks of lanes, and a block
  // for each scalar reference.
  float leaf_cost(uint64_t count) const {
    const uint32_t all = uint32_t(count), scalar = uint32_t(count >> 32);
    return blocks(all - scalar) + float(scalar);
  }

  // A new node in the calling worker's storage. Looking the storage up costs a thread-id
  // lookup, so subtrees built on one thread look it up once (`local`).
  BuildNode* make(std::deque<BuildNode>*& local) {
    if (!local) local = &nodes.local();
    return &local->emplace_back();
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

  // Per axis and bin: the union of the boxes binned there, as four floats (the fourth unused)
  // so that the SIMD path expands them in one instruction each, and their number. Only the
  // bins in use are cleared: a node's binning touches a few kilobytes, which at the leaves'
  // level of the tree is as much work as the binning itself.
  struct Bins {
    struct alignas(16) Box4 {
      float lo[4], hi[4];
      void clear() {
        for (int c = 0; c < 4; ++c) lo[c] = kInfinity, hi[c] = -kInfinity;
      }
      void expand(const Box4& b) {
#ifdef TRAY_BUILD_SSE
        _mm_store_ps(lo, _mm_min_ps(_mm_load_ps(lo), _mm_load_ps(b.lo)));
        _mm_store_ps(hi, _mm_max_ps(_mm_load_ps(hi), _mm_load_ps(b.hi)));
#else
        for (int c = 0; c < 4; ++c) lo[c] = std::min(lo[c], b.lo[c]), hi[c] = std::max(hi[c], b.hi[c]);
#endif
      }
      // A reference's box, or its centre as a box of no size.
      void add_box(const PrimRef& r) {
#ifdef TRAY_BUILD_SSE
        _mm_store_ps(lo, _mm_min_ps(_mm_load_ps(lo), box_lo(r)));
        _mm_store_ps(hi, _mm_max_ps(_mm_load_ps(hi), box_hi(r)));
#else
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], r.box.lo[c]), hi[c] = std::max(hi[c], r.box.hi[c]);
#endif
      }
      void add_centre(const PrimRef& r) {
#ifdef TRAY_BUILD_SSE
        const __m128 v = centre(r);
        _mm_store_ps(lo, _mm_min_ps(_mm_load_ps(lo), v));
        _mm_store_ps(hi, _mm_max_ps(_mm_load_ps(hi), v));
#else
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], r.c[c]), hi[c] = std::max(hi[c], r.c[c]);
#endif
      }
      Bounds3 bounds() const {
        Bounds3 out;
        out.lo = Vec3(lo[0], lo[1], lo[2]);
        out.hi = Vec3(hi[0], hi[1], hi[2]);
        return out;
      }
    };
    Box4 box[3][kMaxBins];
    uint64_t count[3][kMaxBins];  // bin_count's sums

    void clear(int bins) {
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < bins; ++k) {
          box[a][k].clear();
          count[a][k] = 0;
        }
    }
    void add(const Bins& o, int bins) {
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < bins; ++k) {
          box[a][k].expand(o.box[a][k]);
          count[a][k] += o.count[a][k];
        }
    }
  };

  // Bins the references' centres along all three axes (in parallel for large ranges). The bin
  // of a centre is bin_index's, computed for the three axes at once where SIMD is built in.
  void bin(uint32_t begin, uint32_t end, const Bounds3& cbox, int bins, Bins& out) {
    Vec3 ext = cbox.extent();
    float scale[3], lo[3];
    for (int a = 0; a < 3; ++a) {
      scale[a] = ext[a] > 0 && ext[a] < kInfinity ? float(bins) / ext[a] : 0.0f;
      lo[a] = cbox.lo[a];
    }
    auto body = [&](const tbb::blocked_range<uint32_t>& r, Bins& b) {
#ifdef TRAY_BUILD_SSE
      const __m128 lo4 = _mm_setr_ps(lo[0], lo[1], lo[2], 0.0f), scale4 = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
      const __m128 zero = _mm_setzero_ps(), last = _mm_set1_ps(float(bins - 1));
      for (uint32_t i = r.begin(); i != r.end(); ++i) {
        const PrimRef& ref = refs[i];
        const __m128 c = centre(ref);
        // max(f, 0) is 0 for NaN f, as bin_index's f > 0 test; then the same clamp and truncation.
        const __m128 f = _mm_min_ps(_mm_max_ps(_mm_mul_ps(_mm_sub_ps(c, lo4), scale4), zero), last);
        alignas(16) int32_t k[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(k), _mm_cvttps_epi32(f));
        const __m128 blo = box_lo(ref), bhi = box_hi(ref);
        for (int a = 0; a < 3; ++a) {
          Bins::Box4& x = b.box[a][k[a]];
          _mm_store_ps(x.lo, _mm_min_ps(_mm_load_ps(x.lo), blo));
          _mm_store_ps(x.hi, _mm_max_ps(_mm_load_ps(x.hi), bhi));
          b.count[a][k[a]] += bin_count(ref);
        }
      }
#else
      for (uint32_t i = r.begin(); i != r.end(); ++i)
        for (int a = 0; a < 3; ++a) {
          int k = bin_index(refs[i].c[a], lo[a], scale[a], bins);
          Bins::Box4& x = b.box[a][k];
          const Bounds3& box = refs[i].box;
          for (int c = 0; c < 3; ++c) x.lo[c] = std::min(x.lo[c], box.lo[c]), x.hi[c] = std::max(x.hi[c], box.hi[c]);
          b.count[a][k] += bin_count(refs[i]);
        }
#endif
    };
    out.clear(bins);
    if (end - begin < kParallelThreshold) {
      body(tbb::blocked_range<uint32_t>(begin, end), out);
      return;
    }
    tbb::enumerable_thread_specific<Bins> local([bins] {
      Bins b;
      b.clear(bins);
      return b;
    });
    tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, 4096),
                      [&](const tbb::blocked_range<uint32_t>& r) { body(r, local.local()); });
    for (const Bins& l : local) out.add(l, bins);
  }

  // The bin count of all the references binned (every reference lands in one bin of each axis).
  static uint64_t node_count(const Bins& binned, int bins) {
    uint64_t c = 0;
    for (int k = 0; k < bins; ++k) c += binned.count[0][k];
    return c;
  }

  // Whether refs[begin, end), more than one, hold a primitive that wants a leaf of its own.
  bool holds_one_alone(uint32_t begin, uint32_t end) const {
    if (opt.alone.empty() || end - begin < 2) return false;
    for (uint32_t i = begin; i < end; ++i)
      if (opt.alone[refs[i].id & ~kScalarBit]) return true;
    return false;
  }

  // The subtree over refs[begin, end), whose boxes and centres span box and cbox; `local` is
  // the storage of the thread building it, or null when not yet known.
  BuildNode* build(uint32_t begin, uint32_t end, int depth, const Bounds3& box, const Bounds3& cbox,
                   std::deque<BuildNode>* local = nullptr) {
    BuildNode* node = make(local);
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
      const uint64_t* bcount = binned.count[axis];
      float right_area[kMaxBins];
      uint64_t right_count[kMaxBins];
      Bins::Box4 acc;
      acc.clear();
      uint64_t cnt = 0;
      // A split after an empty bin costs exactly what the split after the nonempty bin before
      // it costs, and loses to it (ties go to the lowest bin): only splits after nonempty bins
      // are evaluated, and only the right sides those need. Most nodes are small, and most of
      // their bins empty.
      for (int b = bins - 1; b > 0; --b) {
        if (!bcount[b] && !bcount[b - 1]) continue;
        acc.expand(binned.box[axis][b]);
        cnt += bcount[b];
        if (!bcount[b - 1]) continue;
        right_area[b] = acc.bounds().surface_area();
        right_count[b] = cnt;
      }
      acc.clear();
      cnt = 0;
      for (int b = 0; b < bins - 1; ++b) {
        if (!bcount[b]) continue;
        acc.expand(binned.box[axis][b]);
        cnt += bcount[b];
        if (right_count[b + 1] == 0) continue;
        float cost = acc.bounds().surface_area() * leaf_cost(cnt) + right_area[b + 1] * leaf_cost(right_count[b + 1]);
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = b;
        }
      }
    }
    float area = std::max(box.surface_area(), 1e-30f);
    float split_cost = opt.traversal_cost + best_cost / area;
    if (n <= uint32_t(opt.max_leaf_size) && (best_axis < 0 || leaf_cost(node_count(binned, bins)) <= split_cost) &&
        !holds_one_alone(begin, end))
      return leaf();

    // The two halves' bounds are gathered as the partition tests each reference (exactly once,
    // by the standard), which saves each child a pass over its references.
    uint32_t mid = begin;
    Bounds3 bl, cl, br, cr;
    if (best_axis >= 0 && depth < kMaxSahDepth) {
      float Vec3::*coord = axis_member(best_axis);
      float scale = float(bins) / ext[best_axis], lo = cbox.lo[best_axis];
      Bins::Box4 side[2][2];  // [left, right][boxes, centres]
      for (auto& a : side)
        for (auto& b : a) b.clear();
      auto it = std::partition(refs.begin() + begin, refs.begin() + end, [&](const PrimRef& r) {
        const bool left = bin_index(r.c.*coord, lo, scale, bins) <= best_bin;
        Bins::Box4* to = side[left ? 0 : 1];
        to[0].add_box(r);
        to[1].add_centre(r);
        return left;
      });
      bl = side[0][0].bounds(), cl = side[0][1].bounds(), br = side[1][0].bounds(), cr = side[1][1].bounds();
      mid = uint32_t(it - refs.begin());
    }
    if (mid == begin || mid == end) {
      float Vec3::*coord = axis_member(max_dimension(ext));
      mid = begin + n / 2;
      std::nth_element(refs.begin() + begin, refs.begin() + mid, refs.begin() + end,
                       [&](const PrimRef& a, const PrimRef& b) { return a.c.*coord < b.c.*coord; });
      range_bounds(begin, mid, bl, cl);
      range_bounds(mid, end, br, cr);
    }
    if (n >= kParallelThreshold) {
      tbb::parallel_invoke([&] { node->child[0] = build(begin, mid, depth + 1, bl, cl); },
                           [&] { node->child[1] = build(mid, end, depth + 1, br, cr); });
    } else {
      node->child[0] = build(begin, mid, depth + 1, bl, cl, local);
      node->child[1] = build(mid, end, depth + 1, br, cr, local);
    }
    return node;
  }
};

}  // namespace

BinaryBvh build_binary_bvh(std::span<const Bounds3> boxes, const BuildOptions& opt) {
  BinaryBvh out;
  if (boxes.size() > kScalarBit) throw std::length_error("the bvh builder holds at most 2^31 primitives");
  std::vector<PrimRef> refs;
  refs.reserve(boxes.size());
  advise_huge_pages(refs.data(), boxes.size() * sizeof(PrimRef));
  refs.resize(boxes.size());
  tbb::parallel_for(size_t(0), boxes.size(), [&](size_t i) {
    Vec3 c = boxes[i].center();
    for (int a = 0; a < 3; ++a)
      if (!(std::fabs(c[a]) < kInfinity)) c[a] = 0;  // the sorts below need ordered keys
    refs[i] = {boxes[i], c, uint32_t(i) | (!opt.scalar.empty() && opt.scalar[i] ? kScalarBit : 0u)};
  });
  if (refs.empty()) return out;
  Builder b{refs, opt, {}};
  Bounds3 box, cbox;
  b.range_bounds(0, uint32_t(refs.size()), box, cbox);
  out.root = b.build(0, uint32_t(refs.size()), 0, box, cbox);
  for (const auto& d : b.nodes) out.node_count += d.size();
  out.order.resize(refs.size());
  for (size_t i = 0; i < refs.size(); ++i) out.order[i] = refs[i].id & ~kScalarBit;
  for (auto& d : b.nodes) out.storage.push_back(std::move(d));
  return out;
}

}  // namespace tray
