// Fibres on surfaces that are not fibre tubes take pbrt-v4's offset across the fibre from each
// hit's v (Scene::bind_fibre_offsets): ribbons and other shapes get a copy of their hair
// material that binds it; the tubes of curves keep theirs, and take h from their normal.
#include <gtest/gtest.h>

#include "io/scene_pbrt.h"
#include "scene/scene.h"

namespace tray {
namespace {

TEST(FibreOffsets, RibbonsAndShapesTakeTheOffsetFromV) {
  PbrtLoad l = parse_scene_pbrt(R"(WorldBegin
Material "hair" "float eumelanin" 0.5
Shape "curve" "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0] "float width" 0.1
Shape "curve" "string type" "ribbon" "point3 P" [0 0 1  1 0 1  2 0 1  3 0 1] "normal N" [0 0 1  0 0 1] "float width" 0.1
Shape "sphere" "float radius" 0.2
Material "diffuse"
Shape "sphere" "float radius" 0.3
)", "scene.pbrt", false);
  Scene& scene = l.scene;
  const size_t before = scene.materials.size();
  scene.prepare();
  ASSERT_EQ(scene.materials.size(), before + 1) << "one copy, shared by the ribbon and the sphere";
  ASSERT_EQ(scene.shapes.size(), 2u);
  EXPECT_EQ(scene.shapes[0].material, uint32_t(before));   // the hair sphere: the copy
  EXPECT_LT(scene.shapes[1].material, uint32_t(before));   // the diffuse sphere: as it was
  const Mesh* tube = nullptr;
  const Mesh* ribbon = nullptr;
  for (const Mesh& m : scene.meshes) (m.geom.fibres ? tube : ribbon) = &m;
  ASSERT_TRUE(tube && ribbon);
  EXPECT_LT(tube->material, uint32_t(before));
  EXPECT_EQ(ribbon->material, uint32_t(before));
  // At v = 0.25 across the ribbon, h = -0.5 whatever the direction; the tube's h follows wo.
  const Material& copy = scene.materials[before];
  const Material at = copy.at(TexturePoint(Vec2(0.3f, 0.25f)), scene.textures);
  const Hair& h = std::get<Hair>(at.component(0).brdf);
  EXPECT_FLOAT_EQ(h.geometry(Vec3(0, 0, 1)).h, -0.5f);
  EXPECT_FLOAT_EQ(h.geometry(normalize(Vec3(0, 1, 1))).h, -0.5f);
  const Hair& t = std::get<Hair>(scene.materials[tube->material].component(0).brdf);
  EXPECT_NEAR(t.geometry(normalize(Vec3(0, 1, 1))).h, -std::sqrt(0.5f), 1e-6f);
  // Preparing again changes nothing.
  scene.prepare();
  EXPECT_EQ(scene.materials.size(), before + 1);
  EXPECT_EQ(ribbon->material, uint32_t(before));
}

}  // namespace
}  // namespace tray
