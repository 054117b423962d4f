// SceneGeometry numbers the primitives: the shapes first, then every mesh's triangles in order.
#include "accel/scene_geometry.h"

#include <gtest/gtest.h>

#include "scene/mesh.h"

namespace tray {
namespace {

// A mesh of n triangles side by side along x (none when n is 0).
Mesh strip(uint32_t n, float y) {
  Mesh m;
  for (uint32_t i = 0; i < n; ++i) {
    float x = float(i);
    for (Vec3 p : {Vec3(x, y, 0), Vec3(x + 1, y, 0), Vec3(x, y + 1, 0)}) m.geom.positions.push_back(p);
    for (uint32_t k = 0; k < 3; ++k) m.geom.indices.push_back(3 * i + k);
  }
  return m;
}

// Few meshes are found by a linear scan, many by a binary search: both give every triangle's
// mesh and index, empty meshes included.
TEST(SceneGeometry, EveryPrimitiveIsFoundInItsMesh) {
  for (uint32_t count : {1u, 3u, 8u, 9u, 200u}) {
    SCOPED_TRACE(testing::Message() << count << " meshes");
    std::vector<Mesh> meshes;
    for (uint32_t i = 0; i < count; ++i) meshes.push_back(strip(i % 5 == 2 ? 0 : 1 + (i * 7) % 4, float(i)));
    std::vector<Shape> shapes = {{Sphere{Vec3(0, 0, -5), 1}}, {Sphere{Vec3(0, 0, -8), 1}}};
    SceneGeometry g(shapes, meshes);
    uint32_t prim = 2;
    for (uint32_t m = 0; m < count; ++m)
      for (uint32_t t = 0; t < meshes[m].geom.triangle_count(); ++t, ++prim) {
        auto [mesh, tri] = g.mesh_triangle(prim);
        ASSERT_EQ(mesh, m) << "primitive " << prim;
        ASSERT_EQ(tri, t) << "primitive " << prim;
      }
    EXPECT_EQ(prim, g.count());
  }
}

}  // namespace
}  // namespace tray
