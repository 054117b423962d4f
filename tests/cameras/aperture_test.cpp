// Shaped aperture stops: the built-in shapes against their areas, images as transmission maps
// (a lens with a shaped stop is tested in lens_system_test.cpp).
#include "cameras/aperture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>


namespace tray {
namespace {

using std::numbers::pi;

// The mean of weight() over an n x n grid of the square [-1, 1]^2.
double mean_weight(const Aperture& a, int n = 800) {
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sum += a.weight(-1 + (i + 0.5) * 2 / n, -1 + (j + 0.5) * 2 / n);
  return sum / (double(n) * n);
}

TEST(Aperture, BuiltinShapesLetThroughWhatTheCircleDoes) {
  // A shape of area S (the square [-1, 1]^2 having area 4) scaled to the circle's mean pi/4
  // holds pi / S inside. The gaussian exp(-r^2) - exp(-1) has mean (pi/4)(1 - 2/e) over the
  // square, so its centre holds (1 - 1/e) / (1 - 2/e).
  const double inner = std::cos(0.4 * pi) / std::cos(0.2 * pi);
  const struct {
    const char* name;
    double centre, extent;  // the centre's weight; the distance of the farthest lit point
  } shapes[] = {
      {"square", pi / 1.0, 0.5 * std::sqrt(2.0)},
      {"pentagon", pi / (2.5 * 0.64 * std::sin(0.4 * pi)), 0.8},
      {"star", pi / (5 * inner * std::sin(0.2 * pi)), 1.0},
      {"gaussian", (1 - std::exp(-1.0)) / (1 - 2 * std::exp(-1.0)), 1.0},
  };
  for (const auto& s : shapes) {
    auto a = Aperture::builtin(s.name);
    ASSERT_TRUE(a) << s.name;
    EXPECT_NEAR(mean_weight(*a), pi / 4, 0.002) << s.name;
    EXPECT_NEAR(a->weight(0, 0), s.centre, 0.01 * s.centre) << s.name;
    // Lit no farther than the shape plus the reach of a texel (2/256) and its bilinear
    // neighbour; dark at the support radius.
    EXPECT_GT(a->support_radius(), s.extent) << s.name;
    EXPECT_LT(a->support_radius(), s.extent + 0.03) << s.name;
    for (int k = 0; k < 360; ++k) {
      const double t = 2 * pi * k / 360, r = a->support_radius();
      EXPECT_EQ(a->weight(r * std::cos(t), r * std::sin(t)), 0) << s.name << " " << k;
    }
  }
  EXPECT_FALSE(Aperture::builtin("hexagon"));
  EXPECT_FALSE(Aperture::builtin("circle"));  // the round stop needs no map
}

TEST(Aperture, ShapesLieAsInPbrt) {
  // pbrt-v4's pentagon has a corner toward -y of lens space and a flat side toward +y (at
  // 0.8 cos 36 = 0.65); its star a point toward -x and a notch toward +x.
  const auto pentagon = *Aperture::builtin("pentagon");
  EXPECT_GT(pentagon.weight(0, -0.75), 1.0);
  EXPECT_EQ(pentagon.weight(0, 0.72), 0);
  EXPECT_GT(pentagon.weight(0, 0.6), 1.0);
  const auto star = *Aperture::builtin("star");
  EXPECT_GT(star.weight(-0.9, 0), 1.0);
  EXPECT_EQ(star.weight(0.9, 0), 0);
  EXPECT_GT(star.weight(0.3, 0), 1.0);
}

TEST(Aperture, ImagesAreTransmissionMaps) {
  // 4 x 2 pixels: the top row's right half lit, one pixel twice the other's grey.
  std::vector<float> rgb(24, 0.0f);
  for (int c = 0; c < 3; ++c) rgb[size_t(2 * 3 + c)] = 0.5f, rgb[size_t(3 * 3 + c)] = 1.0f;
  const Aperture a = Aperture::from_image(4, 2, rgb);
  // Texel centres at x = +-0.25, +-0.75 and y = +-0.5; the mean of the texels is pi/4, so the
  // two lit ones hold 8 (pi/4) / 1.5 times their values.
  const double unit = 8 * (pi / 4) / 1.5;
  EXPECT_NEAR(a.weight(0.25, 0.5), 0.5 * unit, 1e-5);
  EXPECT_NEAR(a.weight(0.75, 0.5), unit, 1e-5);
  EXPECT_NEAR(a.weight(0.5, 0.5), 0.75 * unit, 1e-5);   // bilinear between them
  EXPECT_NEAR(a.weight(0.75, 0.0), 0.5 * unit, 1e-5);   // halfway to the dark row
  EXPECT_EQ(a.weight(0.75, -0.5), 0);
  EXPECT_EQ(a.weight(-0.25, 0.5), 0);
  EXPECT_NEAR(a.weight(1.0, 0.5), 0.5 * unit, 1e-5);    // half a texel past the last centre
  EXPECT_EQ(a.weight(1.26, 0.5), 0);
  // The lit texels' reach: to (0.75 + 0.5, 0.5 + 1).
  EXPECT_NEAR(a.support_radius(), std::hypot(1.25, 1.5), 1e-9);
  // A colour image: the channels' mean.
  std::vector<float> red(3, 0.0f);
  red[0] = 3;
  EXPECT_NEAR(Aperture::from_image(1, 1, red).weight(0, 0), pi / 4, 1e-6);
  EXPECT_THROW(Aperture::from_image(2, 2, std::vector<float>(12, 0.0f)), std::invalid_argument);
  EXPECT_THROW(Aperture::from_image(0, 0, {}), std::invalid_argument);
  EXPECT_THROW(Aperture::from_image(2, 1, {1, 1, 1, 1, -1, 1}), std::invalid_argument);
  EXPECT_THROW(Aperture::from_image(1, 1, {1, NAN, 1}), std::invalid_argument);
  EXPECT_THROW(Aperture::from_image(2, 1, {1, 1, 1}), std::invalid_argument);  // too few values
}

}  // namespace
}  // namespace tray
