// Hash-based randomisation for samplers: uniform floats from hashes, random permutations of
// [0, n) evaluated one element at a time (cycle-walking a bijective hash on the next power of
// two, after Kensler 2013, "Correlated Multi-Jittered Sampling"), and Owen scrambling of 32-bit
// fixed-point values by the hash-based nested uniform scramble of Burley 2020, "Practical
// Hash-based Owen Scrambling" (JCGT 9(4)).
#pragma once
#include <cstdint>

#include "core/math.h"
#include "core/rng.h"

namespace tray {

inline float hash_to_float(uint64_t h) { return float(uint32_t(h >> 40)) * 0x1p-24f; }

constexpr uint32_t reverse_bits(uint32_t v) {
  v = __builtin_bswap32(v);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  return ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
}

// One round of a bijection of the `bits`-bit integers (mask = 2^bits - 1): xor, odd
// multiply, xorshift.
constexpr uint32_t permute_round(uint32_t i, uint32_t bits, uint32_t mask, uint32_t s0, uint32_t s1) {
  i ^= s0;
  i &= mask;
  i *= s1;
  i &= mask;
  i ^= i >> (bits / 2 + 1);
  i *= 0x2c1b3c6du | 1u;
  i &= mask;
  i ^= (s0 >> 7) & mask;
  i ^= i >> (bits / 3 + 1);
  i *= 0x297a2d39u;
  i &= mask;
  i ^= i >> (bits / 2 + 1);
  return i;
}

// The element at position i of a random permutation of [0, n), chosen by `seed`.
inline uint32_t permute(uint32_t i, uint32_t n, uint64_t seed) {
  if (n <= 1) return 0;
  uint32_t bits = 32 - uint32_t(__builtin_clz(n - 1));
  uint32_t mask = bits >= 32 ? 0xffffffffu : (1u << bits) - 1;
  uint32_t s0 = uint32_t(seed), s1 = uint32_t(seed >> 32) | 1u;
  do i = permute_round(i, bits, mask, s0, s1);
  while (i >= n);  // cycle-walking: at most a few steps, since n > mask / 2
  return i;
}

// permute(i, 2^bits, seed) for i < 2^bits: one round, no cycle-walking.
constexpr uint32_t permute_pow2(uint32_t i, uint32_t bits, uint64_t seed) {
  uint32_t mask = bits >= 32 ? 0xffffffffu : (1u << bits) - 1;
  return bits == 0 ? 0 : permute_round(i, bits, mask, uint32_t(seed), uint32_t(seed >> 32) | 1u);
}

// The Laine-Karras permutation: each bit is flipped by a hash of the bits below it.
constexpr uint32_t laine_karras_permute(uint32_t v, uint32_t seed) {
  v ^= v * 0x3d20adeau;
  v += seed;
  v *= (seed >> 16) | 1u;
  v ^= v * 0x05526c56u;
  v ^= v * 0x53a22864u;
  return v;
}

// Nested uniform (Owen) scrambling of the bits of v, most significant first.
constexpr uint32_t owen_scramble(uint32_t v, uint32_t seed) { return reverse_bits(laine_karras_permute(reverse_bits(v), seed)); }

// owen_scramble(reverse_bits(v), seed), the radical inverse of v scrambled, without reversing twice.
constexpr uint32_t owen_scramble_reversed(uint32_t v, uint32_t seed) { return reverse_bits(laine_karras_permute(v, seed)); }

// The top 24 bits as a float in [0, 1): at most 1 - 2^-24, so never 1.
inline float u32_to_float(uint32_t v) { return float(v >> 8) * 0x1p-24f; }

}  // namespace tray
