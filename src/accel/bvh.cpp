#include "accel/bvh.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>

#include "accel/bvh_build.h"
#include "core/huge_pages.h"
#include "geometry/watertight.h"

#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#define TRAY_BVH_AVX2 1
#endif

namespace tray {

namespace {

constexpr uint32_t kMaxLeaves = 1u << 29;


void set_empty(Bvh::Node& n, int i) {
  n.lo_x[i] = n.lo_y[i] = n.lo_z[i] = kInfinity;
  n.hi_x[i] = n.hi_y[i] = n.hi_z[i] = -kInfinity;
  n.child[i] = Bvh::kEmpty;
}

void set_box(Bvh::Node& n, int i, const Bounds3& b) {
  n.lo_x[i] = b.lo.x, n.lo_y[i] = b.lo.y, n.lo_z[i] = b.lo.z;
  n.hi_x[i] = b.hi.x, n.hi_y[i] = b.hi.y, n.hi_z[i] = b.hi.z;
}

// shrink_to_fit into storage that asks for huge pages as the first did: traversal reads the
// nodes and leaves all over, and with 4 KiB pages a large mesh's rays miss the TLB.
template <typename T>
void shrink_to_size(std::vector<T>& v) {
  if (v.capacity() == v.size()) return;
  std::vector<T> fitted;
  fitted.reserve(v.size());
  advise_huge_pages(fitted.data(), v.size() * sizeof(T));
  fitted.assign(v.begin(), v.end());
  v.swap(fitted);
}

// Turns the binary tree into 8-wide nodes: a node's children are found by opening, while
// there is room, the inner child of largest surface area.
template <typename MakeLeaf>
uint32_t collapse(const BuildNode* bn, std::vector<Bvh::Node>& nodes, MakeLeaf& make_leaf) {
  if (bn->is_leaf()) return make_leaf(bn->begin, bn->count);
  const BuildNode* kids[Bvh::kWidth] = {bn->child[0], bn->child[1]};
  int n = 2;
  while (n < Bvh::kWidth) {
    int best = -1;
    float best_area = -1;
    for (int i = 0; i < n; ++i)
      if (!kids[i]->is_leaf() && kids[i]->box.surface_area() > best_area) {
        best_area = kids[i]->box.surface_area();
        best = i;
      }
    if (best < 0) break;
    const BuildNode* open = kids[best];
    kids[best] = open->child[0];
    kids[n++] = open->child[1];
  }
  uint32_t id = uint32_t(nodes.size());
  nodes.emplace_back();
  uint32_t codes[Bvh::kWidth];
  for (int i = 0; i < n; ++i) codes[i] = collapse(kids[i], nodes, make_leaf);
  Bvh::Node& node = nodes[id];
  for (int i = 0; i < Bvh::kWidth; ++i) {
    if (i < n) {
      set_box(node, i, kids[i]->box);
      node.child[i] = codes[i];
    } else {
      set_empty(node, i);
    }
  }
  return id;
}

// The per-ray constants of the box test.
struct RayBoxes {
  Vec3 o, inv;
  int near_x, near_y, near_z;  // offsets (in floats) of the near planes in a node: 0 = lo, 8 = hi
};

RayBoxes ray_boxes(const Ray& r) {
  RayBoxes rb;
  rb.o = r.o;
  // A zero direction component would give (0 * inf) = NaN for boxes touching the origin's
  // plane; a huge finite reciprocal keeps the test exact in its sign.
#ifdef TRAY_BVH_AVX2
  // The three reciprocals in one division, without branches (the same bits).
  const __m128 d = _mm_setr_ps(r.d.x, r.d.y, r.d.z, 1.0f);
  const __m128 sign = _mm_and_ps(d, _mm_set1_ps(-0.0f));
  const __m128 tiny = _mm_cmplt_ps(_mm_andnot_ps(_mm_set1_ps(-0.0f), d), _mm_set1_ps(1e-30f));
  const __m128 inv = _mm_blendv_ps(_mm_div_ps(_mm_set1_ps(1.0f), d), _mm_or_ps(sign, _mm_set1_ps(1e30f)), tiny);
  alignas(16) float v[4];
  _mm_store_ps(v, inv);
  rb.inv = Vec3(v[0], v[1], v[2]);
  const int negative = ~_mm_movemask_ps(_mm_cmpge_ps(inv, _mm_setzero_ps()));
  rb.near_x = (negative & 1) * Bvh::kWidth;
  rb.near_y = ((negative >> 1) & 1) * Bvh::kWidth;
  rb.near_z = ((negative >> 2) & 1) * Bvh::kWidth;
#else
  auto rcp = [](float d) { return std::fabs(d) < 1e-30f ? std::copysign(1e30f, d) : 1.0f / d; };
  rb.inv = Vec3(rcp(r.d.x), rcp(r.d.y), rcp(r.d.z));
  rb.near_x = rb.inv.x >= 0 ? 0 : Bvh::kWidth;
  rb.near_y = rb.inv.y >= 0 ? 0 : Bvh::kWidth;
  rb.near_z = rb.inv.z >= 0 ? 0 : Bvh::kWidth;
#endif
  return rb;
}

// Robust traversal: the far distances are widened by 1 + 2 gamma(3) (Ize 2013, "Robust BVH Ray
// Traversal"), so rounding never culls a box that the ray touches.
constexpr float kFarScale = 1.0000004f;

inline float fmax_(float a, float b) { return a > b ? a : b; }  // the semantics of maxps
inline float fmin_(float a, float b) { return a < b ? a : b; }

// Tests the 8 boxes of a node; writes their entry distances and returns the hit mask.
inline uint32_t test_boxes_scalar(const Bvh::Node& n, const RayBoxes& rb, float t_max, float* t_near) {
  const float* xs = n.lo_x;  // lo_x, hi_x are adjacent, as are y and z
  const float* ys = n.lo_y;
  const float* zs = n.lo_z;
  uint32_t mask = 0;
  for (int i = 0; i < Bvh::kWidth; ++i) {
    float tnx = (xs[rb.near_x + i] - rb.o.x) * rb.inv.x, tfx = (xs[(Bvh::kWidth - rb.near_x) + i] - rb.o.x) * rb.inv.x;
    float tny = (ys[rb.near_y + i] - rb.o.y) * rb.inv.y, tfy = (ys[(Bvh::kWidth - rb.near_y) + i] - rb.o.y) * rb.inv.y;
    float tnz = (zs[rb.near_z + i] - rb.o.z) * rb.inv.z, tfz = (zs[(Bvh::kWidth - rb.near_z) + i] - rb.o.z) * rb.inv.z;
    float tn = fmax_(fmax_(tnx, tny), fmax_(tnz, 0.0f));
    float tf = fmin_(fmin_(tfx * kFarScale, tfy * kFarScale), fmin_(tfz * kFarScale, t_max));
    t_near[i] = tn;
    mask |= uint32_t(tn <= tf) << i;
  }
  return mask;
}

#ifdef TRAY_BVH_AVX2
inline uint32_t test_boxes_avx2(const Bvh::Node& n, const RayBoxes& rb, float t_max, float* t_near) {
  const float* xs = n.lo_x;
  const float* ys = n.lo_y;
  const float* zs = n.lo_z;
  __m256 ox = _mm256_set1_ps(rb.o.x), oy = _mm256_set1_ps(rb.o.y), oz = _mm256_set1_ps(rb.o.z);
  __m256 ix = _mm256_set1_ps(rb.inv.x), iy = _mm256_set1_ps(rb.inv.y), iz = _mm256_set1_ps(rb.inv.z);
  __m256 scale = _mm256_set1_ps(kFarScale);
  __m256 tnx = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(xs + rb.near_x), ox), ix);
  __m256 tfx = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(xs + Bvh::kWidth - rb.near_x), ox), ix);
  __m256 tny = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(ys + rb.near_y), oy), iy);
  __m256 tfy = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(ys + Bvh::kWidth - rb.near_y), oy), iy);
  __m256 tnz = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(zs + rb.near_z), oz), iz);
  __m256 tfz = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(zs + Bvh::kWidth - rb.near_z), oz), iz);
  __m256 tn = _mm256_max_ps(_mm256_max_ps(tnx, tny), _mm256_max_ps(tnz, _mm256_setzero_ps()));
  __m256 tf = _mm256_min_ps(_mm256_min_ps(_mm256_mul_ps(tfx, scale), _mm256_mul_ps(tfy, scale)),
                            _mm256_min_ps(_mm256_mul_ps(tfz, scale), _mm256_set1_ps(t_max)));
  _mm256_storeu_ps(t_near, tn);
  return uint32_t(_mm256_movemask_ps(_mm256_cmp_ps(tn, tf, _CMP_LE_OQ)));
}
#endif

// The closest hit among a leaf's triangle lanes, all tested against the same t_max; ties go
// to the lowest lane, so both kernels pick the same primitive. Returns the lane or -1. kFibres:
// fibres' lanes (kFibreLane) are seen from their front only.
template <bool kFibres>
int leaf_triangles_scalar(const Bvh::Leaf4& leaf, Vec3 o, const RayShear& sh, float t_max, float& t_out, Vec2& uv_out) {
  int best = -1;
  for (int lane = 0; lane < 4; ++lane) {
    if (leaf.prim[lane] & Bvh::kShapeLane) continue;  // shapes and empty lanes
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) p[k] = Vec3(leaf.v[3 * k][lane], leaf.v[3 * k + 1][lane], leaf.v[3 * k + 2][lane]);
    float t;
    Vec2 uv;
    const bool front_only = kFibres && (leaf.prim[lane] & Bvh::kFibreLane);
    if (intersect_triangle(o, sh, t_max, p[0], p[1], p[2], t, uv, front_only) && (best < 0 || t < t_out)) {
      best = lane;
      t_out = t;
      uv_out = uv;
    }
  }
  return best;
}

#ifdef TRAY_BVH_AVX2
// The same test on four lanes at once: every operation is the scalar one, in the same order,
// so the results are bit for bit those of intersect_triangle. Lanes whose edge functions have
// an exact zero are redone by the scalar test, which resolves them in double precision.
template <bool kFibres>
int leaf_triangles_sse(const Bvh::Leaf4& leaf, Vec3 o, const RayShear& sh, float t_max, float& t_out, Vec2& uv_out) {
  // The origin's coordinates picked through an array: Vec3's operator[] branches on the index,
  // and the ray's dominant axis, which kz is, is not predictable.
  const int kx = sh.kx, ky = sh.ky, kz = sh.kz;
  const float oa[3] = {o.x, o.y, o.z};
  const __m128 okx = _mm_set1_ps(oa[kx]), oky = _mm_set1_ps(oa[ky]), okz = _mm_set1_ps(oa[kz]);
  const __m128 sx = _mm_set1_ps(sh.sx), sy = _mm_set1_ps(sh.sy), sz = _mm_set1_ps(sh.sz);
  auto load = [&](int vertex, int axis) { return _mm_load_ps(leaf.v[3 * vertex + axis]); };
  __m128 x[3], y[3], z[3];
  for (int k = 0; k < 3; ++k) {
    __m128 pz = _mm_sub_ps(load(k, kz), okz);
    x[k] = _mm_sub_ps(_mm_sub_ps(load(k, kx), okx), _mm_mul_ps(sx, pz));
    y[k] = _mm_sub_ps(_mm_sub_ps(load(k, ky), oky), _mm_mul_ps(sy, pz));
    z[k] = _mm_mul_ps(sz, pz);
  }
  // Edge functions: u for edge bc, v for ca, w for ab (x[0] = a, x[1] = b, x[2] = c).
  __m128 u = _mm_sub_ps(_mm_mul_ps(x[2], y[1]), _mm_mul_ps(y[2], x[1]));
  __m128 v = _mm_sub_ps(_mm_mul_ps(x[0], y[2]), _mm_mul_ps(y[0], x[2]));
  __m128 w = _mm_sub_ps(_mm_mul_ps(x[1], y[0]), _mm_mul_ps(y[1], x[0]));
  const __m128 zero = _mm_setzero_ps();
  __m128 any_zero = _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(u, zero), _mm_cmpeq_ps(v, zero)), _mm_cmpeq_ps(w, zero));
  __m128 any_neg = _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(u, zero), _mm_cmplt_ps(v, zero)), _mm_cmplt_ps(w, zero));
  __m128 any_pos = _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(u, zero), _mm_cmpgt_ps(v, zero)), _mm_cmpgt_ps(w, zero));
  __m128 det = _mm_add_ps(_mm_add_ps(u, v), w);
  __m128 tt = _mm_add_ps(_mm_add_ps(_mm_mul_ps(u, z[0]), _mm_mul_ps(v, z[1])), _mm_mul_ps(w, z[2]));
  __m128 tmax_det = _mm_mul_ps(_mm_set1_ps(t_max), det);
  __m128 det_neg = _mm_cmplt_ps(det, zero);
  // det < 0: reject tt >= 0 or tt < t_max det; det > 0: reject tt <= 0 or tt > t_max det.
  __m128 reject_neg = _mm_or_ps(_mm_cmpge_ps(tt, zero), _mm_cmplt_ps(tt, tmax_det));
  __m128 reject_pos = _mm_or_ps(_mm_cmple_ps(tt, zero), _mm_cmpgt_ps(tt, tmax_det));
  __m128 reject = _mm_or_ps(_mm_and_ps(any_neg, any_pos), _mm_cmpeq_ps(det, zero));
  reject = _mm_or_ps(reject, _mm_blendv_ps(reject_pos, reject_neg, det_neg));
  if constexpr (kFibres) {
    // A fibre's triangle met from behind (det < 0: the side its winding does not face).
    const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(leaf.prim));
    const __m128i flag = _mm_set1_epi32(int(Bvh::kFibreLane));
    const __m128 fibre = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(lanes, flag), flag));
    reject = _mm_or_ps(reject, _mm_and_ps(fibre, det_neg));
  }
  __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), det);
  __m128 t = _mm_mul_ps(tt, inv);
  __m128 ok = _mm_andnot_ps(reject, _mm_and_ps(_mm_cmpgt_ps(t, zero), _mm_cmplt_ps(t, _mm_set1_ps(t_max))));
  // NaN lanes (shapes, empty) fail every ordered comparison: never ok, never any_zero.
  const int redo = _mm_movemask_ps(any_zero);
  ok = _mm_andnot_ps(any_zero, ok);
  if (redo) {
    // Rare: an edge function is exactly zero. Lane by lane, the zero lanes by the scalar test.
    alignas(16) float ts[4], vs[4], ws[4], invs[4];
    _mm_store_ps(ts, t);
    _mm_store_ps(vs, v);
    _mm_store_ps(ws, w);
    _mm_store_ps(invs, inv);
    const int hit_mask = _mm_movemask_ps(ok);
    int best = -1;
    for (int lane = 0; lane < 4; ++lane) {
      float tl;
      Vec2 uvl;
      if (hit_mask & (1 << lane)) {
        tl = ts[lane];
        uvl = {vs[lane] * invs[lane], ws[lane] * invs[lane]};
      } else if (redo & (1 << lane)) {
        Vec3 p[3];
        for (int k = 0; k < 3; ++k) p[k] = Vec3(leaf.v[3 * k][lane], leaf.v[3 * k + 1][lane], leaf.v[3 * k + 2][lane]);
        if (!intersect_triangle(o, sh, t_max, p[0], p[1], p[2], tl, uvl, kFibres && (leaf.prim[lane] & Bvh::kFibreLane))) continue;
      } else {
        continue;
      }
      if (best < 0 || tl < t_out) {
        best = lane;
        t_out = tl;
        uv_out = uvl;
      }
    }
    return best;
  }
  const int hit_mask = _mm_movemask_ps(ok);
  if (!hit_mask) return -1;
  // The nearest hit without branching on lanes: the minimum of t over the hit lanes, then the
  // lowest lane that has it.
  __m128 tm = _mm_blendv_ps(_mm_set1_ps(kInfinity), t, ok);
  __m128 m = _mm_min_ps(tm, _mm_shuffle_ps(tm, tm, _MM_SHUFFLE(2, 3, 0, 1)));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  const int lane = __builtin_ctz(uint32_t(_mm_movemask_ps(_mm_cmpeq_ps(tm, m)) & hit_mask));
  // The lane's values moved to lane 0 in registers, and uv written by one 8-byte store: the
  // caller reads uv as one 8-byte load, which two 4-byte stores could not forward to.
  static_assert(sizeof(Vec2) == 2 * sizeof(float));
  const __m128i pick = _mm_set1_epi32(lane);
  t_out = _mm_cvtss_f32(_mm_permutevar_ps(t, pick));
  const __m128 uv = _mm_unpacklo_ps(_mm_permutevar_ps(_mm_mul_ps(v, inv), pick), _mm_permutevar_ps(_mm_mul_ps(w, inv), pick));
  _mm_storel_pi(reinterpret_cast<__m64*>(&uv_out), uv);
  return lane;
}
#endif

// The leaf tests of leaves with fibres' triangles, out of line: only hair scenes have them, and
// inlined beside the plain test they would swell every traversal loop.
[[gnu::noinline]] int fibre_leaf_triangles(bool simd, const Bvh::Leaf4& leaf, Vec3 o, const RayShear& sh, float t_max, float& t_out,
                                           Vec2& uv_out) {
#ifdef TRAY_BVH_AVX2
  if (simd) return leaf_triangles_sse<true>(leaf, o, sh, t_max, t_out, uv_out);
#endif
  (void)simd;
  return leaf_triangles_scalar<true>(leaf, o, sh, t_max, t_out, uv_out);
}

struct StackEntry {
  uint32_t code;
  float t;
};

// The slots of `mask` ordered by their entry distances t_near (insertion sort of at most 8),
// ties in slot order, as keys (t's bits above the slot: t >= +0, whose bits order as the
// floats do). Sorting integers keeps the entries in registers, where moving 8- and 4-byte
// halves of structures around made loads wait on stores they could not be forwarded from.
// Returns the number of slots.
inline int sorted_slots(uint32_t mask, const float* t_near, uint64_t* keys) {
  int n = 0;
  for (; mask; mask &= mask - 1) {
    const uint32_t slot = uint32_t(__builtin_ctz(mask));
    const uint64_t key = uint64_t(std::bit_cast<uint32_t>(t_near[slot])) << 32 | slot;
    int j = n++;
    while (j > 0 && keys[j - 1] > key) {
      keys[j] = keys[j - 1];
      --j;
    }
    keys[j] = key;
  }
  return n;
}
// The same keys in slot order, for queries that take any hit.
inline int slots_in_order(uint32_t mask, uint64_t* keys) {
  int n = 0;
  for (; mask; mask &= mask - 1) keys[n++] = uint32_t(__builtin_ctz(mask));
  return n;
}

}  // namespace

bool Bvh::simd_available() {
#ifdef TRAY_BVH_AVX2
  return true;
#else
  return false;
#endif
}

// A new leaf's code: its index, and whether some of its lanes are not triangles. Its lanes are
// filled by fill_leaf once the tree is laid out, all leaves in parallel: gathering the
// triangles' vertices is most of the time of a large mesh's layout.
uint32_t Bvh::make_leaf(const uint32_t* prims, uint32_t count) {
  if (count == 0 || count > 4) throw std::logic_error("bvh: a leaf holds 1 to 4 primitives");
  if (m_leaves.size() >= kMaxLeaves) throw std::length_error("the bvh holds at most 2^29 leaves");
  m_leaves.emplace_back();
  uint32_t code = kLeaf | uint32_t(m_leaves.size() - 1);
  for (uint32_t lane = 0; lane < count; ++lane)
    if (m_geometry.is_fibre_triangle(prims[lane])) code |= kHasFibres;
    else if (!m_geometry.is_triangle(prims[lane])) code |= kHasShapes;
  return code;
}

void Bvh::fill_leaf(Leaf4& leaf, const uint32_t* prims, uint32_t count) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (uint32_t lane = 0; lane < 4; ++lane) {
    for (auto& coord : leaf.v) coord[lane] = nan;
    leaf.prim[lane] = kNoPrim;
    if (lane >= count) continue;
    uint32_t prim = prims[lane];
    const bool fibre = m_geometry.is_fibre_triangle(prim);
    if (fibre || m_geometry.is_triangle(prim)) {
      Vec3 p[3];
      m_geometry.triangle(prim, p[0], p[1], p[2]);
      for (int k = 0; k < 9; ++k) leaf.v[k][lane] = p[k / 3][k % 3];
      leaf.prim[lane] = fibre ? prim | kFibreLane : prim;
    } else {
      leaf.prim[lane] = prim | kShapeLane;
    }
  }
}

void Bvh::build(const SceneGeometry& g) {
  m_geometry = g;
  m_nodes.clear();
  m_leaves.clear();
  m_simd = simd_available();
  const uint32_t n = g.count();
  if (n == 0) return;
  if (n >= kFibreLane) throw std::length_error("the bvh holds at most 2^30 primitives");
  std::vector<Bounds3> boxes;
  boxes.reserve(n);
  advise_huge_pages(boxes.data(), n * sizeof(Bounds3));
  boxes.resize(n);
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t i) { boxes[i] = g.bounds(i); });
  BuildOptions opt;
  opt.max_leaf_size = kMaxLeafSize;
  opt.block_size = 4;
  opt.traversal_cost = 0.25;  // an 8-wide node test against a 4-wide leaf test (measured)
  // Instances in leaves of their own: in leaves of four, a ray traversed every instance of a
  // leaf it entered. On 1,600 instanced bunnies (bench/instances.sh) that cut the instructions
  // of traversal by 39 % (callgrind), with the same image.
  std::vector<uint8_t> alone;
  if (g.instance_count() > 0) {
    alone.assign(n, 0);
    for (uint32_t i = n - g.instance_count(); i < n; ++i) alone[i] = 1;
    opt.alone = alone;
  }
  // Shapes and cut-outs are tested one by one, each about as costly as a leaf's four triangle
  // lanes together: counted as a block each, they leave the leaves of triangles. In the Cornell
  // box the quad light shared the ceiling's leaf, and every ray toward the ceiling tested it.
  std::vector<uint8_t> scalar;
  for (uint32_t i = 0; i < n && !g.is_instance(i); ++i)  // instances have leaves of their own
    if (!g.is_triangle(i) && !g.is_fibre_triangle(i)) {
      if (scalar.empty()) scalar.assign(n, 0);
      scalar[i] = 1;
    }
  opt.scalar = scalar;
  BinaryBvh bin = build_binary_bvh(boxes, opt);
  m_nodes.reserve(bin.node_count / 4 + 2);
  m_leaves.reserve(bin.node_count / 2 + 1);
  advise_huge_pages(m_nodes.data(), m_nodes.capacity() * sizeof(Node));
  advise_huge_pages(m_leaves.data(), m_leaves.capacity() * sizeof(Leaf4));
  std::vector<std::pair<uint32_t, uint32_t>> ranges;  // each leaf's range of bin.order
  ranges.reserve(bin.node_count / 2 + 1);
  auto leaf = [&](uint32_t begin, uint32_t count) {
    ranges.emplace_back(begin, count);
    return make_leaf(bin.order.data() + begin, count);
  };
  if (bin.root->is_leaf()) {
    // A single leaf still gets a node, so traversal always starts at node 0.
    m_nodes.emplace_back();
    set_box(m_nodes[0], 0, bin.root->box);
    m_nodes[0].child[0] = leaf(bin.root->begin, bin.root->count);
    for (int i = 1; i < kWidth; ++i) set_empty(m_nodes[0], i);
  } else {
    collapse(bin.root, m_nodes, leaf);
  }
  tbb::parallel_for(size_t(0), m_leaves.size(),
                    [&](size_t i) { fill_leaf(m_leaves[i], bin.order.data() + ranges[i].first, ranges[i].second); });
  shrink_to_size(m_nodes);
  shrink_to_size(m_leaves);
}

template <bool kSimd, bool kAnyHit>
bool Bvh::traverse(const Ray& ray, Hit* hit) const {
  if (m_nodes.empty()) return false;
  const RayBoxes rb = ray_boxes(ray);
  const RayShear shear(ray.d);
  float t_max = ray.t_max;
  bool found = false;
  StackEntry stack[kWidth * 64];
  int sp = 0;
  uint32_t code = 0;
  for (;;) {
    // Descend through inner nodes, nearest child first.
    while (!(code & kLeaf)) {
      const Node& node = m_nodes[code];
      alignas(32) float t_near[kWidth];
      uint32_t mask;
#ifdef TRAY_BVH_AVX2
      if constexpr (kSimd)
        mask = test_boxes_avx2(node, rb, t_max, t_near);
      else
#endif
        mask = test_boxes_scalar(node, rb, t_max, t_near);
      if (mask == 0) goto pop;
      if ((mask & (mask - 1)) == 0) {
        code = node.child[__builtin_ctz(mask)];
        continue;
      }
      // Several children: visit the nearest and push the others, farthest first (any-hit
      // queries in slot order).
      uint64_t keys[kWidth];
      const int nh = kAnyHit ? slots_in_order(mask, keys) : sorted_slots(mask, t_near, keys);
      for (int i = nh - 1; i > 0; --i) {
        const int slot = int(keys[i] & 7);
        stack[sp++] = {node.child[slot], t_near[slot]};
      }
      code = node.child[keys[0] & 7];
    }
    if (test_leaf<kSimd, kAnyHit>(code, ray, shear, t_max, hit)) {
      if constexpr (kAnyHit) return true;
      found = true;
    }
  pop:
    for (;;) {
      if (sp == 0) return found;
      StackEntry e = stack[--sp];
      if (kAnyHit || e.t <= t_max) {
        code = e.code;
        break;
      }
    }
  }
}

template <bool kSimd, bool kAnyHit>
inline bool Bvh::test_leaf(uint32_t code, const Ray& ray, const RayShear& shear, float& t_max, Hit* hit) const {
  // The triangles four at a time, then any other shapes one by one.
  const Leaf4& leaf = m_leaves[code & (kMaxLeaves - 1)];
  float t;
  Vec2 uv;
  int lane;
  const bool fibres = code & kHasFibres;
  if (fibres) [[unlikely]] {
    lane = fibre_leaf_triangles(kSimd, leaf, ray.o, shear, t_max, t, uv);
  } else {
#ifdef TRAY_BVH_AVX2
    if constexpr (kSimd)
      lane = leaf_triangles_sse<false>(leaf, ray.o, shear, t_max, t, uv);
    else
#endif
      lane = leaf_triangles_scalar<false>(leaf, ray.o, shear, t_max, t, uv);
  }
  bool found = false;
  if (lane >= 0) {
    if constexpr (kAnyHit) return true;
    found = true;
    t_max = t;
    *hit = {t, fibres ? leaf.prim[lane] & ~kFibreLane : leaf.prim[lane], uv};
  }
  if (code & kHasShapes)
    for (int l = 0; l < 4; ++l) {
      uint32_t prim = leaf.prim[l];
      if (prim == kNoPrim || !(prim & kShapeLane)) continue;
      prim &= ~kShapeLane;
      if constexpr (kAnyHit) {
        if (m_geometry.occludes(prim, Ray{ray.o, ray.d, t_max})) return true;
      } else if (m_geometry.intersect(prim, Ray{ray.o, ray.d, t_max}, *hit)) {
        found = true;
        t_max = hit->t;
      }
    }
  return found;
}

namespace {

// A node or leaf still to visit in a pair traversal: its entry distance along the closest-hit
// ray and which of the two rays (bit 0: closest-hit, bit 1: shadow) entered its box.
struct PairEntry {
  uint32_t code;
  float t;
  uint32_t rays;
};

}  // namespace

// The closest-hit ray visits the children it enters nearest first, exactly as traverse does;
// children only the shadow ray enters go after them. A ray whose box entry lies beyond its
// nearest hit (or a shadow ray already blocked) drops out of an entry when it is popped.
template <bool kSimd>
Bvh::PairResult Bvh::traverse_pair(const Ray& ray, Hit& hit, const Ray& shadow) const {
  if (m_nodes.empty()) return {false, false};
  const RayBoxes ra = ray_boxes(ray), rs = ray_boxes(shadow);
  const RayShear sha(ray.d), shs(shadow.d);
  float t_max = ray.t_max, t_shadow = shadow.t_max;
  bool found = false, blocked = false;
  PairEntry stack[kWidth * 64];
  int sp = 0;
  uint32_t code = 0, rays = 3;
  for (;;) {
    while (!(code & kLeaf)) {
      const Node& node = m_nodes[code];
      alignas(32) float t_near[kWidth], t_near_s[kWidth];
      uint32_t ma = 0, ms = 0;
#ifdef TRAY_BVH_AVX2
      if constexpr (kSimd) {
        if (rays & 1) ma = test_boxes_avx2(node, ra, t_max, t_near);
        if (rays & 2) ms = test_boxes_avx2(node, rs, t_shadow, t_near_s);
      } else
#endif
      {
        if (rays & 1) ma = test_boxes_scalar(node, ra, t_max, t_near);
        if (rays & 2) ms = test_boxes_scalar(node, rs, t_shadow, t_near_s);
      }
      uint32_t mask = ma | ms;
      if (mask == 0) goto pop;
      auto rays_of = [&](int i) { return ((ma >> i) & 1u) | (((ms >> i) & 1u) << 1); };
      int first = __builtin_ctz(mask);
      if ((mask & (mask - 1)) == 0) {
        code = node.child[first];
        rays = rays_of(first);
        continue;
      }
      // The children the closest-hit ray enters, by entry distance (as in traverse), then
      // those only the shadow ray enters, pushed first so that they are visited last.
      for (uint32_t m = ms & ~ma; m;) {
        const int slot = 31 - __builtin_clz(m);  // the highest first, as they are popped last
        m &= ~(1u << slot);
        stack[sp++] = {node.child[slot], kInfinity, 2u};
      }
      uint64_t keys[kWidth];
      const int nh = sorted_slots(ma, t_near, keys);
      if (nh == 0) {
        // Only the shadow ray goes on: visit the last child pushed, its lowest slot.
        const PairEntry& e = stack[--sp];
        code = e.code;
        rays = 2u;
        continue;
      }
      for (int i = nh - 1; i > 0; --i) {
        const int slot = int(keys[i] & 7);
        stack[sp++] = {node.child[slot], t_near[slot], rays_of(slot)};
      }
      const int slot = int(keys[0] & 7);
      code = node.child[slot];
      rays = rays_of(slot);
    }
    if ((rays & 1) && test_leaf<kSimd, false>(code, ray, sha, t_max, &hit)) found = true;
    if ((rays & 2) && test_leaf<kSimd, true>(code, shadow, shs, t_shadow, nullptr)) blocked = true;
  pop:
    for (;;) {
      if (sp == 0) return {found, blocked};
      const PairEntry& e = stack[--sp];
      rays = e.rays;
      if (e.t > t_max) rays &= ~1u;
      if (blocked) rays &= ~2u;
      if (rays) {
        code = e.code;
        break;
      }
    }
  }
}

template Bvh::PairResult Bvh::traverse_pair<true>(const Ray&, Hit&, const Ray&) const;
template Bvh::PairResult Bvh::traverse_pair<false>(const Ray&, Hit&, const Ray&) const;

template bool Bvh::traverse<true, true>(const Ray&, Hit*) const;
template bool Bvh::traverse<true, false>(const Ray&, Hit*) const;
template bool Bvh::traverse<false, true>(const Ray&, Hit*) const;
template bool Bvh::traverse<false, false>(const Ray&, Hit*) const;

}  // namespace tray
