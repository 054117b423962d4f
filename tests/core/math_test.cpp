// Scalar helpers: the fast arc tangent against the exact angle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/math.h"
#include "core/rng.h"

namespace tray {
namespace {

// fast_atan2 within 3e-7 of atan2 in double precision, over the whole circle at magnitudes
// from 1e-30 to 1e30 (ratios near 0, 1 and infinity included), and std::atan2's values at
// the signed zeros, the infinities and NaN.
TEST(MathTest, FastAtan2) {
  Pcg32 rng(7, 1);
  double worst = 0;
  auto check = [&](float y, float x) {
    const double exact = std::atan2(double(y), double(x));
    const double err = std::fabs(double(fast_atan2(y, x)) - exact);
    worst = std::max(worst, err);
    ASSERT_LE(err, 3e-7) << y << " " << x;
  };
  for (int i = 0; i < 2000000; ++i) {
    const float angle = 2 * kPi * rng.next_float() - kPi;
    const float r = std::pow(10.0f, 60 * rng.next_float() - 30);
    check(r * std::sin(angle), r * std::cos(angle));
  }
  // Near the octants' edges: |y| = |x| and one just beside, and very unequal magnitudes.
  for (float v : {1e-30f, 1e-3f, 1.0f, 7.5f, 1e30f})
    for (float sy : {-1.0f, 1.0f})
      for (float sx : {-1.0f, 1.0f}) {
        check(sy * v, sx * v);
        check(sy * std::nextafter(v, 0.0f), sx * v);
        check(sy * v, sx * std::nextafter(v, 0.0f));
        check(sy * v, sx * v * 1e-20f);
        check(sy * v * 1e-20f, sx * v);
      }
  EXPECT_GT(worst, 0);
  const float inf = kInfinity, nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<std::pair<float, float>> special = {{0.0f, 0.0f},  {-0.0f, 0.0f}, {0.0f, -0.0f}, {-0.0f, -0.0f}, {0.0f, 1.0f},
                                                        {-0.0f, 1.0f}, {0.0f, -1.0f}, {-0.0f, -1.0f}, {1.0f, 0.0f},  {-1.0f, -0.0f},
                                                        {inf, inf},    {-inf, inf},   {inf, -inf},   {-inf, -inf},  {1.0f, inf},
                                                        {1.0f, -inf},  {-1.0f, -inf}, {inf, 1.0f},   {-inf, -3.0f}};
  for (auto [y, x] : special) {
    const float f = fast_atan2(y, x), e = std::atan2(y, x);
    EXPECT_NEAR(f, e, 3e-7f) << y << " " << x;
    EXPECT_EQ(std::signbit(f), std::signbit(e)) << y << " " << x;
  }
  EXPECT_TRUE(std::isnan(fast_atan2(nan, 1.0f)));
  EXPECT_TRUE(std::isnan(fast_atan2(1.0f, nan)));
}

}  // namespace
}  // namespace tray
