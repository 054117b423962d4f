// The demo scene renders without NaN or negative pixels and looks like the Cornell box: a red
// wall on the left, a green one on the right, a bright light in the ceiling, lit white walls.
#include <gtest/gtest.h>

#include "test_util.h"

namespace tray {
namespace {

TEST(CornellBox, RendersCleanAndLooksRight) {
  Scene scene = load_scene_json(std::string(TRAY_SOURCE_DIR) + "/scenes/cornell-box.json");
  RenderStats st;
  Film film = test::render_square(scene, 64, 16, &st);
  EXPECT_EQ(st.rejected, 0u);
  auto mean = film.mean_rgb();
  for (float v : mean) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
  }
  auto region = [&](int x0, int y0, int x1, int y1) {
    Rgb s(0.0f);
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x, ++n) s += Rgb(mean[3 * (y * 64 + x)], mean[3 * (y * 64 + x) + 1], mean[3 * (y * 64 + x) + 2]);
    return s / float(n);
  };
  Rgb left = region(2, 20, 8, 44), right = region(56, 20, 62, 44), back = region(24, 12, 40, 20);
  Rgb light = region(28, 8, 36, 10);
  EXPECT_GT(left.r, 2 * left.g) << "left wall is red";
  EXPECT_GT(right.g, 2 * right.r) << "right wall is green";
  EXPECT_GT(back.r, 0.1f);
  EXPECT_NEAR(back.r / back.b, 0.725f / 0.68f * 17.0f / 4.0f, 2.5f) << "white wall lit by a warm light";
  EXPECT_GT(light.average(), 5.0f) << "the light is visible in the ceiling";
}

}  // namespace
}  // namespace tray
