// `tray info SCENE`: a summary of what the scene holds, without rendering it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

TEST(InfoCommand, SummarisesWhatTheSceneHolds) {
  const fs::path dir = test::temp_dir("info");
  std::ofstream(dir / "scene.json") << R"({"render": {"resolution": [320, 200], "spp": 7, "max_depth": 4},
    "camera": {"type": "thin_lens", "fov": 50, "aperture_radius": 0.1, "focus_distance": 5, "look_at": {"eye": [0, 1, 5], "target": [0, 1, 0]}},
    "materials": [{"name": "a", "type": "lambertian"}, {"name": "b", "type": "conductor", "metal": "Au", "roughness": 0.2},
                  {"name": "c", "type": "mix", "components": [{"type": "lambertian", "weight": 0.5}, {"type": "mirror", "weight": 0.5}]}],
    "shapes": [{"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "b"},
               {"type": "sphere", "center": [2, 1, 0], "radius": 1, "material": "c"},
               {"type": "quad", "corner": [-5, 0, -5], "edge_u": [10, 0, 0], "edge_v": [0, 0, 10], "material": "a"}],
    "lights": [{"type": "point", "position": [0, 5, 0], "intensity": 10}, {"type": "infinite", "radiance": 0.2}]})";
  const auto r = test::run(test::tray_binary() + " info '" + (dir / "scene.json").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* line : {"(tray JSON)", "image      320x200, 7 spp, max depth 4, sobol sampler, path integrator",
                           "perspective, field of view 50 degrees, lens radius 0.1 focused at 5; at (0, 1, 5) looking along (0, 0, -1)",
                           "shapes     3 (quad 1, sphere 2)", "bounds     (-5, 0, -5) to (5, 2, 5)",
                           "materials  3 (conductor 1, lambertian 1, mix 1)", "lights     2 (constant infinite 1, point 1)", "accel      bvh"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << " in\n" << r.output;
  // Nothing is rendered: no image appears.
  EXPECT_FALSE(fs::exists(fs::current_path() / "scene.exr"));
}

TEST(InfoCommand, BadScenesAreErrors) {
  const fs::path dir = test::temp_dir("info-bad");
  std::ofstream(dir / "bad.json") << R"({"camera": {"fov": "wide"}})";
  const auto r = test::run(test::tray_binary() + " info '" + (dir / "bad.json").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.json: error: camera.fov"), std::string::npos) << r.output;
  EXPECT_EQ(test::run(test::tray_binary() + " info").status, 2);
  EXPECT_EQ(test::run(test::tray_binary() + " info '" + (dir / "bad.json").string() + "' --up z").status, 2);
}

}  // namespace
}  // namespace tray
