// Which triangles a mesh loses, and what a loader says about them.
#include <gtest/gtest.h>

#include "geometry/triangle_mesh.h"

namespace tray {
namespace {

TEST(TriangleMesh, TrianglesTooLargeForSinglePrecisionAreNotCalledDegenerate) {
  EXPECT_EQ(triangle_fault(Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0)), TriangleFault::kNone);
  EXPECT_EQ(triangle_fault(Vec3(0.0f), Vec3(1, 1, 1), Vec3(2, 2, 2)), TriangleFault::kDegenerate);
  EXPECT_EQ(triangle_fault(Vec3(0.0f), Vec3(3e9f, 0, 0), Vec3(0, 3e9f, 0)), TriangleFault::kNone);
  EXPECT_EQ(triangle_fault(Vec3(0.0f), Vec3(1e10f, 0, 0), Vec3(0, 1e10f, 0)), TriangleFault::kTooLarge);
  EXPECT_EQ(triangle_fault(Vec3(-3e38f, 0, 0), Vec3(3e38f, 0, 0), Vec3(0, 1, 0)), TriangleFault::kTooLarge);

  TriangleMesh m;
  m.positions = {Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(2, 0, 0), Vec3(1e10f, 0, 0), Vec3(0, 1e10f, 0)};
  m.indices = {0, 1, 2, 0, 1, 3, 0, 4, 5, 0, 1, 2};
  m.face_material = {7, 8, 9, 10};
  DroppedTriangles d = remove_degenerate_triangles(m);
  EXPECT_EQ(d.degenerate, 1u);
  EXPECT_EQ(d.too_large, 1u);
  EXPECT_EQ(d.describe(), "1 degenerate triangle and 1 triangle too large for single precision (edges beyond about 4e9)");
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2}));
  EXPECT_EQ(m.face_material, (std::vector<int32_t>{7, 10}));
  EXPECT_EQ((DroppedTriangles{3, 0}).describe(), "3 degenerate triangles");
}

}  // namespace
}  // namespace tray
