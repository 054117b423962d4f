// Renders through the orthographic and spherical cameras of a JSON scene: the silhouette of a
// sphere has its parallel projection's area, and a panorama shows an emitter where it lies
// and as large as the solid angle it subtends.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace tray {
namespace {

// The mean over the image of the red channel, and over all samples of it as a Bernoulli
// variable's: its standard error.
TEST(CameraRender, OrthographicSilhouetteHasTheProjectedArea) {
  const int n = 64, spp = 16;
  Film film = test::render_json(R"({
    "render": {"resolution": [64, 64], "spp": 16, "max_depth": 1},
    "camera": {"type": "orthographic", "view_size": 4, "look_at": {"eye": [0, 0, 2], "target": [0, 0, 0]}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "emission": {"radiance": 1}}]
  })");
  double sum = 0;
  for (const FilmPixel& p : film.pixels()) sum += p.sum[0].value() / double(p.count);
  const double mean = sum / (n * n), expected = kPi / 16;  // the unit disc in a 4 x 4 window
  const double sd = std::sqrt(expected * (1 - expected) / (n * n * spp));
  EXPECT_NEAR(mean, expected, 5 * sd);
  // A pinhole seeing the same window at the sphere's centre sees a disc a third larger.
  EXPECT_GT(std::fabs(kPi * 4 / 3 / 16 - expected), 20 * sd);
}

TEST(CameraRender, PanoramaShowsAnEmitterWhereItIsAndAsLargeAsItLooks) {
  const int w = 256, h = 128;
  // A sphere of radius 1 at distance 10 to the camera's right (looking along +z with +y up,
  // right is -x).
  Film film = test::render_json(R"({
    "render": {"resolution": [256, 128], "spp": 16, "max_depth": 1},
    "camera": {"type": "spherical", "look_at": {"eye": [0, 0, 0], "target": [0, 0, 1]}},
    "shapes": [{"type": "sphere", "center": [-10, 0, 0], "radius": 1, "emission": {"radiance": 1}}]
  })");
  double sum = 0, sx = 0, sy = 0, solid_angle = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const FilmPixel& p = film.at(x, y);
      double v = p.sum[0].value() / double(p.count);
      sum += v;
      sx += v * (x + 0.5);
      sy += v * (y + 0.5);
      // A pixel's solid angle: dphi dtheta sin(theta) at its centre.
      solid_angle += v * (2 * kPi / w) * (kPi / h) * std::sin(kPi * (y + 0.5) / h);
    }
  ASSERT_GT(sum, 0);
  EXPECT_NEAR(sx / sum, 0.75 * w, 0.25);  // a quarter turn right of the centre
  EXPECT_NEAR(sy / sum, 0.5 * h, 0.25);
  // The cone of half-angle asin(1/10): 2 pi (1 - cos), about 52 pixels. Only the ~25 pixels
  // on its edge are uncertain, each by at most sd 1/8 of a pixel at 16 independent samples:
  // sd 0.6 pixels, 1.2 % (5 % is four of them); the midpoint rule in theta adds far less.
  const double cone = 2 * kPi * (1 - std::sqrt(1 - 0.01));
  EXPECT_NEAR(solid_angle, cone, 0.05 * cone);
}

}  // namespace
}  // namespace tray
