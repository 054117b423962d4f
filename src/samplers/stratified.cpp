#include "samplers/stratified.h"

#include <algorithm>
#include <cmath>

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

}  // namespace tray
