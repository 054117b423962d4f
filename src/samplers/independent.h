// Independent uniform random samples: each dimension of each pixel sample is a fresh PCG32
// number from the generator of (seed, pixel, sample index).
#pragma once
#include "core/rng.h"
#include "core/vec.h"

namespace tray {

class IndependentSampler {
 public:
  explicit IndependentSampler(uint64_t seed) : m_seed(seed) {}
  void start_pixel_sample(uint32_t px, uint32_t py, uint64_t index) {
    m_rng = pixel_sample_rng(m_seed, px, py, index);
  }
  float get_1d() { return m_rng.next_float(); }
  Vec2 get_2d() {
    float a = m_rng.next_float();
    return {a, m_rng.next_float()};
  }
  // get_1d (width 1) and get_2d (width 2) for n dimensions, in order, dimension i's numbers in
  // first[i] and second[i] (see StratifiedSampler).
  void get_dims(const uint8_t* widths, int n, float* first, float* second) {
    for (int i = 0; i < n; ++i) {
      first[i] = m_rng.next_float();
      if (widths[i] == 2) second[i] = m_rng.next_float();
    }
  }
  void use_simd(bool) {}  // one PCG32 stream: nothing to compute side by side

 private:
  uint64_t m_seed;
  Pcg32 m_rng;
};

}  // namespace tray
