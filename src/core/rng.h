// PCG32 random numbers (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient
// Statistically Good Algorithms for Random Number Generation") and the hashing that seeds one
// generator per (seed, pixel, sample index), which makes renders independent of scheduling.
#pragma once
#include <cmath>
#include <cstdint>

#include "core/math.h"

namespace tray {

// A 64-bit finaliser (the "splitmix64" mixer of Steele, Lea, Flood 2014).
constexpr uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

constexpr uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ (mix64(b) + 0x9e3779b97f4a7c15ull)); }

class Pcg32 {
 public:
  Pcg32() { seed(0x853c49e6748fea9bull, 0xda3e39cb94b95bdbull); }
  Pcg32(uint64_t state, uint64_t stream) { seed(state, stream); }

  void seed(uint64_t init_state, uint64_t stream) {
    m_state = 0;
    m_inc = (stream << 1u) | 1u;
    next_u32();
    m_state += init_state;
    next_u32();
  }

  uint32_t next_u32() {
    uint64_t old = m_state;
    m_state = old * 6364136223846793005ull + m_inc;
    uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32 - rot) & 31));
  }

  // Uniform in [0, 1): the top 24 bits, so every value is exactly representable.
  float next_float() { return static_cast<float>(next_u32() >> 8) * 0x1p-24f; }
  // An exponential variate of rate 1, -log(1 - u): 1 - u is exact for these u (multiples of
  // 2^-24), so logf is as accurate as log1pf here (within 8e-8 relative over all 2^24 values)
  // and takes less than half its time.
  float next_exponential() { return -std::log(1.0f - next_float()); }

  // Uniform integer in [0, n) without modulo bias (Lemire 2019).
  uint32_t next_below(uint32_t n) {
    uint64_t m = uint64_t(next_u32()) * n;
    uint32_t l = static_cast<uint32_t>(m);
    if (l < n) {
      uint32_t t = (0u - n) % n;
      while (l < t) {
        m = uint64_t(next_u32()) * n;
        l = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }

 private:
  uint64_t m_state, m_inc;
};

// The generator for one pixel sample: a pure function of (seed, pixel, sample index).
inline Pcg32 pixel_sample_rng(uint64_t seed, uint32_t px, uint32_t py, uint64_t sample_index) {
  uint64_t pixel = (uint64_t(py) << 32) | px;
  uint64_t h = hash_combine(hash_combine(mix64(seed), pixel), sample_index);
  return Pcg32(h, mix64(h ^ 0x5851f42d4c957f2dull));
}

}  // namespace tray
