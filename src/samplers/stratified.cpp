#include "samplers/stratified.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#define TRAY_SAMPLER_AVX2 1
#endif

namespace tray {

StratifiedSampler::StratifiedSampler(uint64_t seed, uint32_t spp, Pattern pattern)
    : m_seed(mix64(seed ^ 0x5f0b3c2d1e4a6978ull)), m_spp(std::max(spp, 1u)), m_pattern(pattern) {
  // The most square factorisation kx * ky = spp.
  m_ky = uint32_t(std::sqrt(double(m_spp)));
  while (m_spp % m_ky) --m_ky;
  m_kx = m_spp / m_ky;
  m_pow2 = 1;
  m_log2 = 0;
  while (m_pow2 < m_spp && m_pow2 < (1u << 31)) m_pow2 <<= 1, ++m_log2;
}

float StratifiedSampler::get_1d_strata() {
  uint32_t s = permute(m_index % m_spp, m_spp, dim_hash(0));
  float v = std::min((float(s) + jitter(1)) / float(m_spp), kOneMinusEpsilon);
  ++m_dim;
  return v;
}

Vec2 StratifiedSampler::get_2d_strata() {
  Vec2 v;
  if (m_pattern == Pattern::kJittered) {
    uint32_t s = permute(m_index % m_spp, m_spp, dim_hash(0));
    uint32_t sx = s % m_kx, sy = s / m_kx;
    v = {(float(sx) + jitter(1)) / float(m_kx), (float(sy) + jitter(2)) / float(m_ky)};
  } else {  // Latin hypercube
    uint32_t sx = permute(m_index % m_spp, m_spp, dim_hash(0));
    uint32_t sy = permute(m_index % m_spp, m_spp, dim_hash(3));
    v = {(float(sx) + jitter(1)) / float(m_spp), (float(sy) + jitter(2)) / float(m_spp)};
  }
  ++m_dim;
  return {std::min(v.x, kOneMinusEpsilon), std::min(v.y, kOneMinusEpsilon)};
}

namespace {

#ifdef TRAY_SAMPLER_AVX2
// reverse_bits on eight lanes: the byte swap by a shuffle, then each byte's bits reversed by
// two look-ups of its nibbles in a table of sixteen (a shuffle each).
inline __m256i reverse_bits8(__m256i v) {
  const __m256i bswap = _mm256_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12,  //
                                         3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
  // A nibble's four bits reversed, as the byte's low nibble (for its high one) and high nibble.
  alignas(16) static constexpr uint8_t kReversed[16] = {0x0, 0x8, 0x4, 0xc, 0x2, 0xa, 0x6, 0xe, 0x1, 0x9, 0x5, 0xd, 0x3, 0xb, 0x7, 0xf};
  const __m256i to_low = _mm256_broadcastsi128_si256(_mm_load_si128(reinterpret_cast<const __m128i*>(kReversed)));
  const __m256i to_high = _mm256_slli_epi16(to_low, 4);  // entries below 16: no bit crosses a byte
  const __m256i nibble = _mm256_set1_epi8(0x0f);
  v = _mm256_shuffle_epi8(v, bswap);
  const __m256i lo = _mm256_and_si256(v, nibble), hi = _mm256_and_si256(_mm256_srli_epi16(v, 4), nibble);
  return _mm256_or_si256(_mm256_shuffle_epi8(to_high, lo), _mm256_shuffle_epi8(to_low, hi));
}

inline __m256i mul8(__m256i a, uint32_t b) { return _mm256_mullo_epi32(a, _mm256_set1_epi32(int(b))); }

// permute_pow2(i, bits, seed) for the eight seeds (s0, s1) of the lanes.
inline __m256i permute_pow2_8(uint32_t i, uint32_t bits, __m256i s0, __m256i s1) {
  if (bits == 0) return _mm256_setzero_si256();
  const __m256i mask = _mm256_set1_epi32(int(bits >= 32 ? 0xffffffffu : (1u << bits) - 1));
  const __m128i half = _mm_cvtsi32_si128(int(bits / 2 + 1)), third = _mm_cvtsi32_si128(int(bits / 3 + 1));
  __m256i v = _mm256_xor_si256(_mm256_set1_epi32(int(i)), s0);
  v = _mm256_and_si256(v, mask);
  v = _mm256_and_si256(_mm256_mullo_epi32(v, s1), mask);
  v = _mm256_xor_si256(v, _mm256_srl_epi32(v, half));
  v = _mm256_and_si256(mul8(v, 0x2c1b3c6du | 1u), mask);
  v = _mm256_xor_si256(v, _mm256_and_si256(_mm256_srli_epi32(s0, 7), mask));
  v = _mm256_xor_si256(v, _mm256_srl_epi32(v, third));
  v = _mm256_and_si256(mul8(v, 0x297a2d39u), mask);
  return _mm256_xor_si256(v, _mm256_srl_epi32(v, half));
}

// u32_to_float(owen_scramble_reversed(v, seed)) on eight lanes.
inline __m256 scramble_to_float8(__m256i v, __m256i seed) {
  v = _mm256_xor_si256(v, mul8(v, 0x3d20adeau));
  v = _mm256_add_epi32(v, seed);
  v = _mm256_mullo_epi32(v, _mm256_or_si256(_mm256_srli_epi32(seed, 16), _mm256_set1_epi32(1)));
  v = _mm256_xor_si256(v, mul8(v, 0x05526c56u));
  v = _mm256_xor_si256(v, mul8(v, 0x53a22864u));
  v = _mm256_srli_epi32(reverse_bits8(v), 8);
  return _mm256_mul_ps(_mm256_cvtepi32_ps(v), _mm256_set1_ps(0x1p-24f));
}
// sobol_dim1_reversed on eight lanes, without tables: bit i of the result is the parity of the
// index bits k with k & i == i (Lucas's theorem: C(k, i) is odd exactly then), a transform of
// five shift-and-xor steps, of which indices below 256 need three. Gathers from the tables
// would be fewer instructions but take longer.
inline __m256i sobol_dim1_reversed8(__m256i j, uint32_t pow2) {
  auto step = [](__m256i r, int shift, uint32_t mask) {
    return _mm256_xor_si256(r, _mm256_and_si256(_mm256_srli_epi32(r, shift), _mm256_set1_epi32(int(mask))));
  };
  j = step(j, 1, 0x55555555u);
  j = step(j, 2, 0x33333333u);
  j = step(j, 4, 0x0f0f0f0fu);
  if (pow2 <= 256) return j;
  j = step(j, 8, 0x00ff00ffu);
  return step(j, 16, 0x0000ffffu);
}
#endif

}  // namespace

bool StratifiedSampler::fill_block() {
#ifdef TRAY_SAMPLER_AVX2
  if (m_dim >= uint32_t(kCachedDims)) return false;
  // Lanes past the cached seeds read the arrays' zero padding and are never handed out.
  const uint32_t end = std::min(m_dim + kBlock, uint32_t(kCachedDims));
  cache_seeds(end);
  // Two groups of eight lanes: their chains of dependent multiplications are independent, so
  // the CPU runs them side by side.
  auto load = [&](const uint32_t* a, uint32_t k) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + m_dim + k)); };
  const uint32_t index = m_index & (m_pow2 - 1);
  const __m256i one = _mm256_set1_epi32(1);
  const __m256i j0 = permute_pow2_8(index, m_log2, load(m_shuffle_lo, 0), _mm256_or_si256(load(m_shuffle_hi, 0), one));
  const __m256i j1 = permute_pow2_8(index, m_log2, load(m_shuffle_lo, 8), _mm256_or_si256(load(m_shuffle_hi, 8), one));
  _mm256_store_ps(m_block_first, scramble_to_float8(j0, load(m_scramble_lo, 0)));
  _mm256_store_ps(m_block_first + 8, scramble_to_float8(j1, load(m_scramble_lo, 8)));
  _mm256_store_ps(m_block_second, scramble_to_float8(sobol_dim1_reversed8(j0, m_pow2), load(m_scramble_hi, 0)));
  _mm256_store_ps(m_block_second + 8, scramble_to_float8(sobol_dim1_reversed8(j1, m_pow2), load(m_scramble_hi, 8)));
  m_block_begin = m_dim;
  m_block_end = end;
  return true;
#else
  return false;
#endif
}

void StratifiedSampler::get_dims(const uint8_t* widths, int n, float* first, float* second) {
  int i = 0;
  if (m_pattern == Pattern::kSobol) {
    // Whole runs of dimensions out of the block at once, without get_1d's checks per dimension
    // or a branch on each width: a block's width of both arrays, from the run's first lane.
    while (i < n && (m_dim < m_block_end || (m_simd && fill_block()))) {
      const int run = std::min(n - i, int(m_block_end - m_dim));
      const uint32_t lane = m_dim - m_block_begin;
#ifdef TRAY_SAMPLER_AVX2
      static_assert(kBlock == 16);
      for (uint32_t k = 0; k < kBlock; k += 8) {
        _mm256_storeu_ps(first + i + k, _mm256_loadu_ps(m_block_first + lane + k));
        _mm256_storeu_ps(second + i + k, _mm256_loadu_ps(m_block_second + lane + k));
      }
#else
      std::copy_n(m_block_first + lane, kBlock, first + i);
      std::copy_n(m_block_second + lane, kBlock, second + i);
#endif
      m_dim += uint32_t(run);
      i += run;
    }
  }
  for (; i < n; ++i) {
    if (widths[i] == 1) {
      first[i] = get_1d();
    } else {
      Vec2 v = get_2d();
      first[i] = v.x;
      second[i] = v.y;
    }
  }
}

}  // namespace tray
