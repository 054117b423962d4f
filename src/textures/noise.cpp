#include "textures/noise.h"

#include <cmath>
#include <cstdint>

#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#define TRAY_NOISE_AVX2 1
#endif

namespace tray {
namespace {

// Perlin's permutation of 0..255 (the table of his reference implementation), repeated so
// that a lattice coordinate plus one plus an earlier hash stays inside.
constexpr uint8_t kPerm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

int perm(int i) { return kPerm[i & 255]; }

// The gradient at lattice point (x, y, z), one of 12 edge directions of a cube (4 twice),
// dotted with the offset (dx, dy, dz) from that point.
float grad(int x, int y, int z, float dx, float dy, float dz) {
  const int h = perm(perm(perm(x) + y) + z) & 15;
  const float u = h < 8 || h == 12 || h == 13 ? dx : dy;
  const float v = h < 4 || h == 12 || h == 13 ? dy : dz;
  return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

// The corner's gradient itself (the derivative of grad with respect to the offset).
Vec3 grad_vector(int x, int y, int z) {
  const int h = perm(perm(perm(x) + y) + z) & 15;
  const int u = h < 8 || h == 12 || h == 13 ? 0 : 1;
  const int v = h < 4 || h == 12 || h == 13 ? 1 : 2;
  float c[3] = {0, 0, 0};
  c[u] += (h & 1) ? -1.0f : 1.0f;
  c[v] += (h & 2) ? -1.0f : 1.0f;
  return Vec3(c[0], c[1], c[2]);
}

float weight(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
float weight_derivative(float t) { return 30 * t * t * (t * (t - 2) + 1); }
float lerp(float t, float a, float b) { return a + t * (b - a); }

// The blend of the eight corners' values w[c] (corner c = x + 2y + 4z offsets) by the weights
// of the fraction (dx, dy, dz).
float blend(const float* w, float dx, float dy, float dz) {
  const float wx = weight(dx), wy = weight(dy), wz = weight(dz);
  const float y0 = lerp(wy, lerp(wx, w[0], w[1]), lerp(wx, w[2], w[3]));
  const float y1 = lerp(wy, lerp(wx, w[4], w[5]), lerp(wx, w[6], w[7]));
  return lerp(wz, y0, y1);
}

// The lattice cell of p: its corner (each coordinate & 255) and p's fraction within it; false
// when a coordinate is beyond float's exact integers (or not finite), which has no fraction.
bool lattice_cell(Vec3 p, int* i, float* d) {
  const double fx = std::floor(double(p.x)), fy = std::floor(double(p.y)), fz = std::floor(double(p.z));
  if (!(std::fabs(fx) < 1e7 && std::fabs(fy) < 1e7 && std::fabs(fz) < 1e7)) return false;
  d[0] = float(double(p.x) - fx), d[1] = float(double(p.y) - fy), d[2] = float(double(p.z) - fz);
  i[0] = int(fx) & 255, i[1] = int(fy) & 255, i[2] = int(fz) & 255;
  return true;
}

}  // namespace

float perlin_noise_scalar(Vec3 p) {
  int i[3];
  float d[3];
  if (!lattice_cell(p, i, d)) return 0;
  const int ix = i[0], iy = i[1], iz = i[2];
  const float dx = d[0], dy = d[1], dz = d[2];
  const float w[8] = {grad(ix, iy, iz, dx, dy, dz),
                      grad(ix + 1, iy, iz, dx - 1, dy, dz),
                      grad(ix, iy + 1, iz, dx, dy - 1, dz),
                      grad(ix + 1, iy + 1, iz, dx - 1, dy - 1, dz),
                      grad(ix, iy, iz + 1, dx, dy, dz - 1),
                      grad(ix + 1, iy, iz + 1, dx - 1, dy, dz - 1),
                      grad(ix, iy + 1, iz + 1, dx, dy - 1, dz - 1),
                      grad(ix + 1, iy + 1, iz + 1, dx - 1, dy - 1, dz - 1)};
  return blend(w, dx, dy, dz);
}

float perlin_noise(Vec3 p) {
#ifdef TRAY_NOISE_AVX2
  // The eight corners' gradients side by side, with the scalar grad's operations on each lane
  // (so the same bits): its branches on the hash were a coin toss per corner.
  int i[3];
  float d[3];
  if (!lattice_cell(p, i, d)) return 0;
  const int px0 = perm(i[0]), px1 = perm(i[0] + 1);
  const int pxy[4] = {perm(px0 + i[1]), perm(px1 + i[1]), perm(px0 + i[1] + 1), perm(px1 + i[1] + 1)};
  alignas(32) int32_t hashes[8];
  for (int c = 0; c < 8; ++c) hashes[c] = perm(pxy[c & 3] + i[2] + (c >> 2)) & 15;
  const __m256i h = _mm256_load_si256(reinterpret_cast<const __m256i*>(hashes));
  const __m256 ox = _mm256_sub_ps(_mm256_set1_ps(d[0]), _mm256_setr_ps(0, 1, 0, 1, 0, 1, 0, 1));
  const __m256 oy = _mm256_sub_ps(_mm256_set1_ps(d[1]), _mm256_setr_ps(0, 0, 1, 1, 0, 0, 1, 1));
  const __m256 oz = _mm256_sub_ps(_mm256_set1_ps(d[2]), _mm256_setr_ps(0, 0, 0, 0, 1, 1, 1, 1));
  auto below = [&](int n) { return _mm256_cmpgt_epi32(_mm256_set1_epi32(n), h); };
  auto equals = [&](int n) { return _mm256_cmpeq_epi32(h, _mm256_set1_epi32(n)); };
  const __m256i twelve_or_13 = _mm256_or_si256(equals(12), equals(13));
  const __m256 u = _mm256_blendv_ps(oy, ox, _mm256_castsi256_ps(_mm256_or_si256(below(8), twelve_or_13)));
  const __m256 v = _mm256_blendv_ps(oz, oy, _mm256_castsi256_ps(_mm256_or_si256(below(4), twelve_or_13)));
  // Negation flips the sign bit: bit 0 of the hash negates u, bit 1 negates v.
  const __m256 su = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_and_si256(h, _mm256_set1_epi32(1)), 31));
  const __m256 sv = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_and_si256(h, _mm256_set1_epi32(2)), 30));
  alignas(32) float w[8];
  _mm256_store_ps(w, _mm256_add_ps(_mm256_xor_ps(u, su), _mm256_xor_ps(v, sv)));
  return blend(w, d[0], d[1], d[2]);
#else
  return perlin_noise_scalar(p);
#endif
}

Vec3 perlin_noise_gradient(Vec3 p) {
  int i[3];
  float d[3];
  if (!lattice_cell(p, i, d)) return Vec3(0.0f);
  const float w[3] = {weight(d[0]), weight(d[1]), weight(d[2])};
  const float dw[3] = {weight_derivative(d[0]), weight_derivative(d[1]), weight_derivative(d[2])};
  Vec3 g(0.0f);
  for (int c = 0; c < 8; ++c) {
    const int b[3] = {c & 1, c >> 1 & 1, c >> 2};
    const float o[3] = {d[0] - float(b[0]), d[1] - float(b[1]), d[2] - float(b[2])};
    const float value = grad(i[0] + b[0], i[1] + b[1], i[2] + b[2], o[0], o[1], o[2]);
    const Vec3 gv = grad_vector(i[0] + b[0], i[1] + b[1], i[2] + b[2]);
    float s[3], ds[3];  // the corner's blend weight along each axis and its derivative
    for (int k = 0; k < 3; ++k) s[k] = b[k] ? w[k] : 1 - w[k], ds[k] = b[k] ? dw[k] : -dw[k];
    const float weight_c = s[0] * s[1] * s[2];
    g += Vec3(ds[0] * s[1] * s[2], s[0] * ds[1] * s[2], s[0] * s[1] * ds[2]) * value + gv * weight_c;
  }
  return g;
}

float fbm(Vec3 p, float omega, int octaves) {
  float sum = 0, lambda = 1, o = 1;
  for (int i = 0; i < octaves; ++i) {
    sum += o * perlin_noise(p * lambda);
    lambda *= 1.99f;
    o *= omega;
  }
  return sum;
}

float turbulence(Vec3 p, float omega, int octaves) {
  float sum = 0, lambda = 1, o = 1;
  for (int i = 0; i < octaves; ++i) {
    sum += o * std::fabs(perlin_noise(p * lambda));
    lambda *= 1.99f;
    o *= omega;
  }
  return sum + o * 0.2f;
}

}  // namespace tray
