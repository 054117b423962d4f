// scenes/cornell-glossy.json takes its materials from the MTL files beside its OBJ meshes: the
// walls stay Lambertian, the sphere and the box get a Phong lobe, the ceiling patch emits, and
// the scene renders without NaN or negative pixels.
#include <gtest/gtest.h>

#include "test_util.h"

namespace tray {
namespace {

TEST(CornellGlossy, TakesItsMaterialsFromTheMtlAndRendersClean) {
  Scene scene = load_scene_json(std::string(TRAY_SOURCE_DIR) + "/scenes/cornell-glossy.json");
  ASSERT_EQ(scene.meshes.size(), 3u);
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<MeshLight>(scene.lights[0]));
  auto has_phong = [&](const Mesh& m) {
    for (uint32_t id : m.face_material) {
      const Material& mat = scene.materials[id];
      for (int i = 0; i < mat.size(); ++i)
        if (std::holds_alternative<Phong>(mat.component(i).brdf)) return true;
    }
    return false;
  };
  EXPECT_FALSE(has_phong(scene.meshes[0])) << "the walls are matte";
  EXPECT_TRUE(has_phong(scene.meshes[1])) << "the box is glossy";
  EXPECT_TRUE(has_phong(scene.meshes[2])) << "the sphere is glossy";
  for (const Material& mat : scene.materials) EXPECT_LE(mat.albedo_estimate().max(), 1.0f + 1e-6f);

  RenderStats st;
  Film film = test::render_square(scene, 48, 8, &st);
  EXPECT_EQ(st.rejected, 0u);
  double sum = 0;
  for (float v : film.mean_rgb()) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace tray
