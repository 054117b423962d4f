// Stratified, Latin hypercube and padded-Sobol sampling (see samplers/sampler.h): one class,
// since all three differ only in where sample i of a pixel falls within each dimension.
#pragma once
#include <cstdint>

#include "core/hash_permute.h"
#include "core/vec.h"

namespace tray {

// Sobol's second dimension with its bits reversed: the index's bits times the Pascal matrix
// mod 2 (column k: c_0 = 2^31, c_k+1 = c_k ^ (c_k >> 1)), from one table per index byte.
struct SobolDim1Tables {
  uint32_t t[4][256];
};
constexpr SobolDim1Tables make_sobol_dim1_tables() {
  SobolDim1Tables tables{};
  uint32_t c = 0x80000000u, column[32] = {};
  for (int k = 0; k < 32; ++k, c ^= c >> 1) column[k] = reverse_bits(c);
  for (int b = 0; b < 4; ++b)
    for (uint32_t x = 0; x < 256; ++x)
      for (int k = 0; k < 8; ++k)
        if (x & (1u << k)) tables.t[b][x] ^= column[8 * b + k];
  return tables;
}
inline constexpr SobolDim1Tables kSobolDim1 = make_sobol_dim1_tables();
inline uint32_t sobol_dim1_reversed(uint32_t j) {
  const auto& t = kSobolDim1.t;
  if (j < 256) return t[0][j];
  return t[0][j & 255] ^ t[1][(j >> 8) & 255] ^ t[2][(j >> 16) & 255] ^ t[3][j >> 24];
}

class StratifiedSampler {
 public:
  enum class Pattern : uint8_t { kJittered, kLatinHypercube, kSobol };

  StratifiedSampler(uint64_t seed, uint32_t spp, Pattern pattern);

  void start_pixel_sample(uint32_t px, uint32_t py, uint64_t index) {
    uint64_t pixel = (uint64_t(py) << 32) | px;
    if (pixel != m_pixel || m_cached < 0) {
      m_pixel = pixel;
      m_pixel_hash = hash_combine(m_seed, pixel);
      m_cached = 0;
    }
    m_index = uint32_t(index);
    m_dim = 0;
    m_block_end = 0;
  }

  // Sobol: the sample index shuffled per dimension, then the radical inverse (and for 2D
  // also Sobol's second dimension) Owen-scrambled per dimension. With AVX2 the numbers come
  // from a block of sixteen dimensions computed side by side (fill_block): the camera's two
  // dimensions and the first two path vertices' share one, and so on along the path.
  float get_1d() {
    if (m_pattern != Pattern::kSobol) return get_1d_strata();
    if (m_dim < m_block_end || (m_simd && fill_block())) return m_block_first[m_dim++ - m_block_begin];
    return get_1d_sobol();
  }
  Vec2 get_2d() {
    if (m_pattern != Pattern::kSobol) return get_2d_strata();
    if (m_dim < m_block_end || (m_simd && fill_block())) {
      const uint32_t lane = m_dim++ - m_block_begin;
      return {m_block_first[lane], m_block_second[lane]};
    }
    return get_2d_sobol();
  }

  // The numbers of the next n dimensions at once, as get_1d (width 1) and get_2d (width 2)
  // would give them one after the other: dimension i's first number in first[i] and, for width
  // 2, its second in second[i]. Both arrays need room for n + kDimsSlack numbers: runs of the
  // SIMD block are copied whole, past n (and second[i] of a width-1 dimension may be written).
  static constexpr int kDimsSlack = 16;
  void get_dims(const uint8_t* widths, int n, float* first, float* second);

  // Whether Sobol numbers are computed eight dimensions at a time in AVX2 lanes (the default
  // when built for x86-64-v3) or one by one; the integer arithmetic, and so every bit, is the
  // same.
  void use_simd(bool on) {
    m_simd = on && kSimd;
    m_block_end = 0;
  }

  Pattern pattern() const { return m_pattern; }

 private:
  // The k-th hash of a dimension (the current one by default): a splitmix64 stream from the
  // pixel's hash.
  uint64_t dim_hash(uint32_t k) const { return dim_hash(m_dim, k); }
  uint64_t dim_hash(uint32_t dim, uint32_t k) const { return mix64(m_pixel_hash + (uint64_t(dim) * 4 + k) * 0x9e3779b97f4a7c15ull); }
  float jitter(uint32_t k) const { return hash_to_float(mix64(dim_hash(k) ^ m_index)); }
  float get_1d_strata();
  Vec2 get_2d_strata();
  float get_1d_sobol() {
    const DimSeeds d = seeds();
    uint32_t j = permute_pow2(m_index & (m_pow2 - 1), m_log2, d.shuffle);
    ++m_dim;
    return u32_to_float(owen_scramble_reversed(j, uint32_t(d.scramble)));
  }
  Vec2 get_2d_sobol() {
    const DimSeeds d = seeds();
    uint32_t j = permute_pow2(m_index & (m_pow2 - 1), m_log2, d.shuffle);
    ++m_dim;
    return {u32_to_float(owen_scramble_reversed(j, uint32_t(d.scramble))),
            u32_to_float(owen_scramble_reversed(sobol_dim1_reversed(j), uint32_t(d.scramble >> 32)))};
  }
  // Computes the numbers of dimensions m_dim to m_dim + kBlock - 1 (fewer past the cached
  // seeds) of the current sample into the block (with m_simd only); false when m_dim is past
  // the cached seeds.
  bool fill_block();

  // A dimension's seeds depend on the pixel, not on the sample: the samples of a pixel, which
  // are taken one after the other, share them. They are cached as four arrays of 32-bit
  // halves, which fill_block loads eight dimensions at a time (the arrays have room for the
  // lanes of a block past the last cached dimension).
  struct DimSeeds {
    uint64_t shuffle, scramble;
  };
  static constexpr int kCachedDims = 64;
  static constexpr uint32_t kBlock = 16;  // two groups of eight AVX2 lanes
  static_assert(kDimsSlack >= int(kBlock));
  void cache_seeds(uint32_t dims) {
    for (; m_cached < int(dims); ++m_cached) {
      uint64_t shuffle = dim_hash(uint32_t(m_cached), 0), scramble = dim_hash(uint32_t(m_cached), 1);
      m_shuffle_lo[m_cached] = uint32_t(shuffle);
      m_shuffle_hi[m_cached] = uint32_t(shuffle >> 32);
      m_scramble_lo[m_cached] = uint32_t(scramble);
      m_scramble_hi[m_cached] = uint32_t(scramble >> 32);
    }
  }
  DimSeeds seeds() {
    if (m_dim >= uint32_t(kCachedDims)) return {dim_hash(0), dim_hash(1)};
    cache_seeds(m_dim + 1);
    return {m_shuffle_lo[m_dim] | uint64_t(m_shuffle_hi[m_dim]) << 32, m_scramble_lo[m_dim] | uint64_t(m_scramble_hi[m_dim]) << 32};
  }

  uint64_t m_seed;
  uint32_t m_spp, m_kx, m_ky;  // 2D strata grid, m_kx * m_ky == m_spp
  uint32_t m_pow2, m_log2;     // the power of two at or above spp, for the Sobol indices
  Pattern m_pattern;
  uint64_t m_pixel = 0, m_pixel_hash = 0;
  uint32_t m_index = 0, m_dim = 0;
  int m_cached = -1;  // dimensions of m_pixel whose seeds are cached; -1 before any pixel
#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
  static constexpr bool kSimd = true;
#else
  static constexpr bool kSimd = false;
#endif
  bool m_simd = kSimd;
  // The block: dimensions [m_block_begin, m_block_end) of the current sample, each dimension's
  // first number and, for pairs, its second.
  // Each holds kBlock numbers and as many of padding, so that get_dims copies a whole block's
  // width from any lane.
  uint32_t m_block_begin = 0, m_block_end = 0;
  alignas(32) float m_block_first[2 * kBlock] = {}, m_block_second[2 * kBlock] = {};
  alignas(32) uint32_t m_shuffle_lo[kCachedDims + kBlock] = {}, m_shuffle_hi[kCachedDims + kBlock] = {};
  alignas(32) uint32_t m_scramble_lo[kCachedDims + kBlock] = {}, m_scramble_hi[kCachedDims + kBlock] = {};
};

}  // namespace tray
