// Every JSON scene of scenes/ loads and renders (small, few samples) to finite, non-negative
// pixels with no sample rejected, and has pixels that are not black.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace tray {
namespace {

TEST(EveryScene, RendersCleanAtLowResolution) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(TRAY_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().filename().string());
    Scene scene = load_scene_json(entry.path().string());
    RenderStats st;
    Film film = test::render_square(scene, 24, 4, &st);
    EXPECT_EQ(st.rejected, 0u);
    double total = 0;
    for (float v : film.mean_rgb()) {
      ASSERT_TRUE(std::isfinite(v));
      ASSERT_GE(v, 0.0f);
      total += v;
    }
    EXPECT_GT(total, 0.0);
    ++scenes;
  }
  EXPECT_GE(scenes, 9);
}

}  // namespace
}  // namespace tray
