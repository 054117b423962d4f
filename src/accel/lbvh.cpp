#include "accel/lbvh.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "geometry/watertight.h"

#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#define TRAY_LBVH_SSE 1
#endif

namespace tray {

namespace {

void set_lane(Lbvh::Group& g, int k, const Bounds3& b) {
  g.lo_x[k] = b.lo.x, g.lo_y[k] = b.lo.y, g.lo_z[k] = b.lo.z;
  g.hi_x[k] = b.hi.x, g.hi_y[k] = b.hi.y, g.hi_z[k] = b.hi.z;
}

Bounds3 lane(const Lbvh::Group& g, int k) {
  Bounds3 b;
  b.lo = Vec3(g.lo_x[k], g.lo_y[k], g.lo_z[k]);
  b.hi = Vec3(g.hi_x[k], g.hi_y[k], g.hi_z[k]);
  return b;
}

Lbvh::Group empty_group() {
  Lbvh::Group g;
  for (int k = 0; k < 4; ++k) set_lane(g, k, Bounds3{});
  return g;
}

// Spreads the low 10 bits of x to every third bit: b9..b0 -> b9 0 0 b8 0 0 ... b0.
uint32_t spread_bits(uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

// 30-bit Morton code of p quantized to a 1024^3 grid over `box`.
uint32_t morton_code(Vec3 p, const Bounds3& box) {
  auto cell = [](float v, float lo, float hi) -> uint32_t {
    float e = hi - lo;
    if (!(e > 0)) return 0;
    float s = (v - lo) / e * 1024.0f;
    if (!(s > 0)) return 0;  // also catches NaN
    return s >= 1023.0f ? 1023u : uint32_t(s);
  };
  uint32_t x = cell(p.x, box.lo.x, box.hi.x), y = cell(p.y, box.lo.y, box.hi.y), z = cell(p.z, box.lo.z, box.hi.z);
  return (spread_bits(x) << 2) | (spread_bits(y) << 1) | spread_bits(z);
}

uint64_t pow4(int l) { return uint64_t(1) << (2 * l); }

// The per-ray constants of the box test, as in accel/bvh.cpp.
struct RayBoxes {
  Vec3 o, inv;
  int near_x, near_y, near_z;  // offsets (in floats) of the near planes in a group: 0 = lo, 4 = hi
};

RayBoxes ray_boxes(const Ray& r) {
  RayBoxes rb;
  rb.o = r.o;
  // A zero direction component would give 0 * inf = NaN for boxes touching the origin's plane;
  // a huge finite reciprocal keeps the sign of the test exact.
  auto rcp = [](float d) { return std::fabs(d) < 1e-30f ? std::copysign(1e30f, d) : 1.0f / d; };
  rb.inv = Vec3(rcp(r.d.x), rcp(r.d.y), rcp(r.d.z));
  rb.near_x = rb.inv.x >= 0 ? 0 : 4;
  rb.near_y = rb.inv.y >= 0 ? 0 : 4;
  rb.near_z = rb.inv.z >= 0 ? 0 : 4;
  return rb;
}

// Far distances widened by 1 + 2 gamma(3) (Ize 2013, "Robust BVH Ray Traversal"), so rounding
// never culls a box that the ray touches.
constexpr float kFarScale = 1.0000004f;

#ifndef TRAY_LBVH_SSE
inline float fmax_(float a, float b) { return a > b ? a : b; }  // the semantics of maxps
inline float fmin_(float a, float b) { return a < b ? a : b; }
#endif

// Tests the four boxes of a group for t in [0, t_max]; writes their entry distances and returns
// the hit mask. Empty boxes give an entry of +inf and an exit of -inf, so they are never hit.
inline uint32_t test_group(const Lbvh::Group& g, const RayBoxes& rb, float t_max, float* t_near) {
  const float* xs = g.lo_x;  // lo_x, hi_x are adjacent, as are y and z
  const float* ys = g.lo_y;
  const float* zs = g.lo_z;
#ifdef TRAY_LBVH_SSE
  __m128 ox = _mm_set1_ps(rb.o.x), oy = _mm_set1_ps(rb.o.y), oz = _mm_set1_ps(rb.o.z);
  __m128 ix = _mm_set1_ps(rb.inv.x), iy = _mm_set1_ps(rb.inv.y), iz = _mm_set1_ps(rb.inv.z);
  __m128 scale = _mm_set1_ps(kFarScale);
  __m128 tnx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(xs + rb.near_x), ox), ix);
  __m128 tfx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(xs + 4 - rb.near_x), ox), ix);
  __m128 tny = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(ys + rb.near_y), oy), iy);
  __m128 tfy = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(ys + 4 - rb.near_y), oy), iy);
  __m128 tnz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(zs + rb.near_z), oz), iz);
  __m128 tfz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(zs + 4 - rb.near_z), oz), iz);
  __m128 tn = _mm_max_ps(_mm_max_ps(tnx, tny), _mm_max_ps(tnz, _mm_setzero_ps()));
  __m128 tf = _mm_min_ps(_mm_min_ps(_mm_mul_ps(tfx, scale), _mm_mul_ps(tfy, scale)),
                         _mm_min_ps(_mm_mul_ps(tfz, scale), _mm_set1_ps(t_max)));
  _mm_storeu_ps(t_near, tn);
  return uint32_t(_mm_movemask_ps(_mm_cmple_ps(tn, tf)));
#else
  uint32_t mask = 0;
  for (int k = 0; k < 4; ++k) {
    float tnx = (xs[rb.near_x + k] - rb.o.x) * rb.inv.x, tfx = (xs[(4 - rb.near_x) + k] - rb.o.x) * rb.inv.x;
    float tny = (ys[rb.near_y + k] - rb.o.y) * rb.inv.y, tfy = (ys[(4 - rb.near_y) + k] - rb.o.y) * rb.inv.y;
    float tnz = (zs[rb.near_z + k] - rb.o.z) * rb.inv.z, tfz = (zs[(4 - rb.near_z) + k] - rb.o.z) * rb.inv.z;
    float tn = fmax_(fmax_(tnx, tny), fmax_(tnz, 0.0f));
    float tf = fmin_(fmin_(tfx * kFarScale, tfy * kFarScale), fmin_(tfz * kFarScale, t_max));
    t_near[k] = tn;
    mask |= uint32_t(tn <= tf) << k;
  }
  return mask;
#endif
}

// A node waiting on the stack: index j within its level, and its entry distance.
struct StackEntry {
  uint32_t j;
  int level;
  float t;
};

}  // namespace

void Lbvh::build(const SceneGeometry& g) {
  m_geometry = g;
  m_groups.clear();
  m_order.clear();
  m_depth = 0;
  std::fill(std::begin(m_group_offset), std::end(m_group_offset), 0u);
  const uint32_t n = g.count();
  if (n == 0) return;

  // Level l has ceil(n / 4^(D-l)) non-empty nodes; it stores whole groups of siblings, one
  // group per non-empty node of the level above (the root's level has one group).
  while (pow4(m_depth) < n) ++m_depth;
  const int depth = m_depth;
  auto non_empty = [&](int l) { return uint32_t((uint64_t(n) + pow4(depth - l) - 1) >> (2 * (depth - l))); };
  m_group_offset[0] = 0;
  m_group_offset[1] = 1;
  for (int l = 1; l <= depth; ++l) m_group_offset[l + 1] = m_group_offset[l] + non_empty(l - 1);
  m_groups.assign(m_group_offset[depth + 1], empty_group());

  // Primitives sorted by the Morton code of their box centres; the id breaks ties, so the
  // order does not depend on the sort.
  std::vector<Bounds3> boxes(n);
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t i) { boxes[i] = g.bounds(i); });
  Bounds3 centres;
  for (const Bounds3& b : boxes) {
    Vec3 c = b.center();
    if (is_finite(c)) centres.expand(c);
  }
  std::vector<uint64_t> keys(n);
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t i) {
    keys[i] = (uint64_t(morton_code(boxes[i].center(), centres)) << 32) | i;
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  m_order.resize(n);
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t j) { m_order[j] = uint32_t(keys[j]); });

  // Boxes bottom-up: the leaves, then each node as the union of its four children.
  const uint32_t leaf_groups = m_group_offset[depth];
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t j) {
    set_lane(m_groups[leaf_groups + j / 4], int(j % 4), boxes[m_order[j]]);
  });
  for (int l = depth - 1; l >= 0; --l) {
    const uint32_t first = m_group_offset[l], children = m_group_offset[l + 1];
    tbb::parallel_for(uint32_t(0), non_empty(l), [&](uint32_t j) {
      const Group& c = m_groups[children + j];
      Bounds3 b;
      for (int k = 0; k < 4; ++k) b.expand(lane(c, k));
      set_lane(m_groups[first + j / 4], int(j % 4), b);
    });
  }
}

Bounds3 Lbvh::node_bounds(uint64_t i) const {
  if (m_groups.empty()) return {};
  // Level l of the heap spans indices (4^l - 1) / 3 .. (4^(l+1) - 1) / 3 - 1.
  int l = (std::bit_width(3 * i + 1) - 1) / 2;
  if (l > m_depth) return {};
  uint64_t j = i - (pow4(l) - 1) / 3;
  uint64_t group = m_group_offset[l] + j / 4;
  if (group >= m_group_offset[l + 1]) return {};
  return lane(m_groups[group], int(j % 4));
}

template <bool kAnyHit>
bool Lbvh::traverse(const Ray& ray, Hit* hit) const {
  if (m_groups.empty()) return false;
  const RayBoxes rb = ray_boxes(ray);
  const RayShear shear(ray.d);
  float t_max = ray.t_max;
  bool found = false;
  StackEntry stack[3 * kMaxDepth + 4];
  int sp = 0;
  // The group being tested: the children of node (level - 1, base / 4), or the root's group.
  int level = 0;
  uint32_t base = 0;
  for (;;) {
    alignas(16) float t_near[4];
    uint32_t mask = test_group(m_groups[m_group_offset[level] + base / 4], rb, t_max, t_near);
    // The hit lanes, nearest first (insertion sort of at most four).
    int lanes[4], nh = 0;
    while (mask) {
      int k = __builtin_ctz(mask);
      mask &= mask - 1;
      int i = nh++;
      if constexpr (!kAnyHit)
        while (i > 0 && t_near[lanes[i - 1]] > t_near[k]) {
          lanes[i] = lanes[i - 1];
          --i;
        }
      lanes[i] = k;
    }
    if (nh > 0 && level == m_depth) {
      // Leaves: one primitive each.
      for (int i = 0; i < nh; ++i) {
        if (!kAnyHit && t_near[lanes[i]] > t_max) break;
        const uint32_t prim = m_order[base + uint32_t(lanes[i])];
        float t;
        Vec2 uv;
        if (m_geometry.is_triangle(prim)) {
          Vec3 a, b, c;
          m_geometry.triangle(prim, a, b, c);
          if (intersect_triangle(ray.o, shear, t_max, a, b, c, t, uv)) {
            if constexpr (kAnyHit) return true;
            found = true;
            t_max = t;
            *hit = {t, prim, uv};
          }
        } else if constexpr (kAnyHit) {
          if (m_geometry.occludes(prim, Ray{ray.o, ray.d, t_max})) return true;
        } else if (m_geometry.intersect(prim, Ray{ray.o, ray.d, t_max}, *hit)) {
          found = true;
          t_max = hit->t;
        }
      }
    } else if (nh > 0) {
      // Inner nodes: descend into the nearest, keep the others for later, farthest deepest.
      for (int i = nh - 1; i > 0; --i) stack[sp++] = {base + uint32_t(lanes[i]), level, t_near[lanes[i]]};
      base = 4 * (base + uint32_t(lanes[0]));
      ++level;
      continue;
    }
    for (;;) {
      if (sp == 0) return found;
      const StackEntry& e = stack[--sp];
      if (kAnyHit || e.t <= t_max) {
        base = 4 * e.j;
        level = e.level + 1;
        break;
      }
    }
  }
}

template bool Lbvh::traverse<true>(const Ray&, Hit*) const;
template bool Lbvh::traverse<false>(const Ray&, Hit*) const;

}  // namespace tray
