// What Scene::prepare sets up before a render.
#include <gtest/gtest.h>

#include "io/scene_json.h"
#include "scene/scene.h"

namespace tray {
namespace {

// Triangle shapes carry their unit normal from prepare on, so hits read it; others keep none.
TEST(ScenePrepare, TrianglesStoreTheirUnitNormals) {
  Scene scene = parse_scene_json(R"({
    "camera": {"type": "pinhole", "fov": 40, "look_at": {"eye": [0, 0, -5], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
    "shapes": [
      {"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 2, 0]], "material": "m"},
      {"type": "sphere", "center": [5, 0, 0], "radius": 1, "material": "m"},
      {"type": "triangle", "vertices": [[0, 3, 0], [1, 3, 0], [0, 3, 1]], "material": "m", "emission": {"radiance": 2}}
    ]})", "scene.json");
  ASSERT_EQ(scene.shapes.size(), 3u);
  ASSERT_EQ(scene.lights.size(), 1u);
  const Triangle& lt = std::get<Triangle>(std::get<AreaLight>(scene.lights[0]).shape);
  EXPECT_FALSE(lt.has_unit_normal);
  const Triangle& t = std::get<Triangle>(scene.shapes[0].geometry);
  EXPECT_FALSE(t.has_unit_normal);
  scene.prepare();
  ASSERT_TRUE(t.has_unit_normal);
  EXPECT_EQ(t.stored_unit_normal, normalize(t.face_normal()));
  // An area light samples its own copy of the shape, which stores its normal too.
  ASSERT_TRUE(lt.has_unit_normal);
  EXPECT_EQ(lt.stored_unit_normal, normalize(lt.face_normal()));
  // A hit on it finds that normal.
  Hit hit;
  ASSERT_TRUE(scene.intersect(Ray{Vec3(0.2f, 0.3f, -1), Vec3(0, 0, 1), kInfinity}, hit));
  EXPECT_EQ(hit.prim, 0u);
  EXPECT_EQ(scene.resolve(Ray{Vec3(0.2f, 0.3f, -1), Vec3(0, 0, 1), kInfinity}, hit).sp.ng, Vec3(0, 0, 1));
}

}  // namespace
}  // namespace tray
