// Perlin noise and its octave sums: zero on the lattice, bounded, smooth, of mean zero and
// period 256; fbm and turbulence as sums of it.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/rng.h"
#include "textures/noise.h"

namespace tray {
namespace {

TEST(PerlinNoise, IsZeroOnTheLatticeAndBoundedBetween) {
  for (int x = -300; x <= 300; x += 7)
    for (int y = -5; y <= 5; ++y)
      for (int z = -3; z <= 3; ++z) EXPECT_EQ(perlin_noise(Vec3(float(x), float(y), float(z))), 0.0f);
  Pcg32 rng(1, 1);
  float lo = 0, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const float v = perlin_noise(Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 200.0f - Vec3(100.0f));
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  // Improved noise reaches about +-1 (each gradient has two unit components).
  EXPECT_GT(hi, 0.6f);
  EXPECT_LT(lo, -0.6f);
  EXPECT_LE(hi, 1.1f);
  EXPECT_GE(lo, -1.1f);
}

// The x86-64-v3 build computes the eight corners in AVX2 lanes: every bit as the scalar noise,
// at random points of every sign and scale, near lattice planes, and past the exact integers.
TEST(PerlinNoise, EightLanesGiveTheScalarBits) {
  Pcg32 rng(7, 3);
  auto same = [](Vec3 p) { return std::bit_cast<uint32_t>(perlin_noise(p)) == std::bit_cast<uint32_t>(perlin_noise_scalar(p)); };
  for (int i = 0; i < 200000; ++i) {
    const float scale = std::ldexp(1.0f, int(rng.next_below(24)) - 8);
    const Vec3 p = (Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 2.0f - Vec3(1.0f)) * scale;
    ASSERT_TRUE(same(p)) << p.x << " " << p.y << " " << p.z;
  }
  for (float x : {-256.0f, -1.0f, -1e-7f, 0.0f, 1e-7f, 0.5f, 255.999f, 256.0f, 1e8f, -1e8f})
    for (float y : {-3.25f, 0.0f, 17.5f}) EXPECT_TRUE(same(Vec3(x, y, 0.75f))) << x << " " << y;
}

// Mean zero: the gradients' signs are symmetric. Points far apart are nearly independent, so
// the sample mean's standard error comes from the sample variance.
TEST(PerlinNoise, AveragesZero) {
  Pcg32 rng(2, 1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = perlin_noise(Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 256.0f);
    sum += v, sum2 += v * v;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_GT(var, 0.01);
  EXPECT_LT(std::fabs(mean), 4 * std::sqrt(var / n));
}

TEST(PerlinNoise, IsSmoothAndRepeatsEvery256) {
  Pcg32 rng(3, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 50.0f;
    // Its gradient is at most a few units: a step of 1e-3 moves it by less than 1e-2.
    EXPECT_LT(std::fabs(perlin_noise(p + Vec3(1e-3f, 0, 0)) - perlin_noise(p)), 1e-2f);
    EXPECT_NEAR(perlin_noise(p + Vec3(256, -512, 256)), perlin_noise(p), 1e-4f);
  }
  // Far beyond float's integers, and not finite: no fraction is left, 0.
  EXPECT_EQ(perlin_noise(Vec3(1e30f, 0.5f, 0.5f)), 0.0f);
  EXPECT_EQ(perlin_noise(Vec3(std::nanf(""), 0.5f, 0.5f)), 0.0f);
}

// The analytic gradient against central differences (double-sided steps of 1e-3).
TEST(PerlinNoise, ItsGradientIsTheDerivative) {
  Pcg32 rng(5, 1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 30.0f - Vec3(15.0f);
    const Vec3 g = perlin_noise_gradient(p);
    const float h = 1e-3f;
    for (int k = 0; k < 3; ++k) {
      Vec3 e(0.0f);
      e[k] = h;
      const float fd = (perlin_noise(p + e) - perlin_noise(p - e)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 2e-2f) << k;
    }
  }
  EXPECT_EQ(perlin_noise_gradient(Vec3(1e30f, 0, 0)), Vec3(0.0f));
}

TEST(PerlinNoise, FbmAndTurbulenceSumOctaves) {
  Pcg32 rng(4, 1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 20.0f;
    EXPECT_EQ(fbm(p, 0.5f, 1), perlin_noise(p));
    EXPECT_FLOAT_EQ(fbm(p, 0.3f, 2), perlin_noise(p) + 0.3f * perlin_noise(p * 1.99f));
    EXPECT_FLOAT_EQ(turbulence(p, 0.3f, 2), std::fabs(perlin_noise(p)) + 0.3f * std::fabs(perlin_noise(p * 1.99f)) + 0.09f * 0.2f);
  }
}

}  // namespace
}  // namespace tray
