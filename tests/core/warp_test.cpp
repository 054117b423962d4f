// Chi-square tests of the warps against their densities, and their closed-form properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/warp.h"
#include "stats/chi2.h"

namespace tray {
namespace {

// Chi-square runs in this file, for the Sidak correction.
constexpr int kRuns = 8;
const double kSignificance = stats::sidak(0.01, kRuns);

stats::SphereGridOptions options() {
  stats::SphereGridOptions o;
  o.significance = kSignificance;
  o.samples = 400000;
  return o;
}

TEST(ChiSquare, CosineHemisphere) {
  auto r = stats::chi2_sphere([](Vec2 u, float) { return std::optional<Vec3>(square_to_cosine_hemisphere(u)); },
                              [](Vec3 w) { return double(cosine_hemisphere_pdf(w)); }, options());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(ChiSquare, UniformSphere) {
  auto r = stats::chi2_sphere([](Vec2 u, float) { return std::optional<Vec3>(square_to_uniform_sphere(u)); },
                              [](Vec3) { return double(uniform_sphere_pdf()); }, options());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(ChiSquare, EqualAreaSquareToSphere) {
  auto r = stats::chi2_sphere([](Vec2 u, float) { return std::optional<Vec3>(square_to_sphere_equal_area(u)); },
                              [](Vec3) { return double(uniform_sphere_pdf()); }, options());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warp, EqualAreaMapsAreInverses) {
  Pcg32 rng(11, 12);
  for (int i = 0; i < 10000; ++i) {
    Vec2 u(rng.next_float(), rng.next_float());
    Vec3 d = square_to_sphere_equal_area(u);
    EXPECT_NEAR(length(d), 1.0f, 1e-5f);
    Vec2 back = sphere_to_square_equal_area(d);
    EXPECT_NEAR(back.x, u.x, 2e-4f) << u.x << " " << u.y;
    EXPECT_NEAR(back.y, u.y, 2e-4f) << u.x << " " << u.y;
  }
}

// sin and cos of 2 pi u against the double-precision functions of the exact angle, at every
// multiple of 2^-20 and at the floats next to the quarter turns, where the turn is chosen.
TEST(Warp, SinCosOfTurnsAreAccurate) {
  double worst = 0;
  auto check = [&](float u) {
    float s, c;
    sincos_2pi(u, s, c);
    const double phi = 2 * M_PI * double(u);
    worst = std::max({worst, std::fabs(double(s) - std::sin(phi)), std::fabs(double(c) - std::cos(phi))});
  };
  for (int i = 0; i <= (1 << 20); ++i) check(float(i) / float(1 << 20));
  for (float q : {0.125f, 0.25f, 0.375f, 0.5f, 0.625f, 0.75f, 0.875f, 1.0f})
    for (float u : {std::nextafter(q, 0.0f), q, std::nextafter(q, 2.0f)}) check(u);
  EXPECT_LT(worst, 0x1p-23);  // the spacing of floats just above 1
}

TEST(ChiSquare, UniformHemisphere) {
  auto r = stats::chi2_sphere([](Vec2 u, float) { return std::optional<Vec3>(square_to_uniform_hemisphere(u)); },
                              [](Vec3 w) { return double(uniform_hemisphere_pdf(w)); }, options());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(ChiSquare, UniformCone) {
  for (float cos_max : {0.3f, 0.9f}) {
    auto r = stats::chi2_sphere(
        [&](Vec2 u, float) { return std::optional<Vec3>(square_to_uniform_cone(u, cos_max)); },
        [&](Vec3 w) { return w.z >= cos_max ? double(uniform_cone_pdf(cos_max)) : 0.0; }, options());
    EXPECT_TRUE(r.passed) << "cos_max " << cos_max << ": " << r.message;
  }
}

// 2D domains: bin the square [-1,1]^2 or the unit triangle and compare with area fractions.
stats::Chi2Result chi2_planar(const std::function<Vec2(Vec2)>& warp, const std::function<double(double, double)>& density,
                              double lo, double hi, int bins = 25, long n = 400000) {
  std::vector<double> obs(size_t(bins) * bins, 0.0), exp(size_t(bins) * bins, 0.0);
  Pcg32 rng(11, 3);
  for (long i = 0; i < n; ++i) {
    Vec2 p = warp(Vec2(rng.next_float(), rng.next_float()));
    int bx = std::clamp(int((p.x - lo) / (hi - lo) * bins), 0, bins - 1);
    int by = std::clamp(int((p.y - lo) / (hi - lo) * bins), 0, bins - 1);
    obs[size_t(by) * bins + bx] += 1;
  }
  const int k = 10;
  double cell = (hi - lo) / bins;
  for (int by = 0; by < bins; ++by)
    for (int bx = 0; bx < bins; ++bx) {
      double s = 0;
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) s += density(lo + (bx + (i + 0.5) / k) * cell, lo + (by + (j + 0.5) / k) * cell);
      exp[size_t(by) * bins + bx] = s / (k * k) * cell * cell * double(n);
    }
  return stats::chi2_test(obs, exp, kSignificance);
}

TEST(ChiSquare, ConcentricDisc) {
  auto r = chi2_planar(square_to_disc_concentric, [](double x, double y) { return x * x + y * y <= 1 ? 1 / M_PI : 0.0; },
                       -1, 1);
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(ChiSquare, UniformTriangle) {
  auto r = chi2_planar(square_to_triangle, [](double x, double y) { return x >= 0 && y >= 0 && x + y <= 1 ? 2.0 : 0.0; },
                       0, 1);
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warp, MapsStayInTheirDomains) {
  Pcg32 rng(5, 6);
  for (int i = 0; i < 10000; ++i) {
    Vec2 u(rng.next_float(), rng.next_float());
    Vec2 d = square_to_disc_concentric(u);
    EXPECT_LE(d.x * d.x + d.y * d.y, 1.0f + 1e-6f);
    Vec3 h = square_to_cosine_hemisphere(u);
    EXPECT_GE(h.z, 0.0f);
    EXPECT_NEAR(length(h), 1.0f, 1e-5f);
    Vec2 b = square_to_triangle(u);
    EXPECT_GE(b.x, 0.0f);
    EXPECT_GE(b.y, 0.0f);
    EXPECT_LE(b.x + b.y, 1.0f + 1e-6f);
  }
  // The corners of the square map to the boundary of the disc.
  Vec2 c = square_to_disc_concentric(Vec2(1, 1));
  EXPECT_NEAR(c.x * c.x + c.y * c.y, 1.0f, 1e-5f);
}

// A deliberately wrong density must be rejected: the test has power.
TEST(ChiSquare, RejectsAWrongDensity) {
  auto o = options();
  auto r = stats::chi2_sphere([](Vec2 u, float) { return std::optional<Vec3>(square_to_cosine_hemisphere(u)); },
                              [](Vec3 w) { return double(uniform_hemisphere_pdf(w)); }, o);
  EXPECT_FALSE(r.passed) << r.message;
}

}  // namespace
}  // namespace tray
