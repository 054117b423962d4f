// A mesh rendered on its own: the default scene frames it, puts a floor under it and lights it;
// an OBJ keeps its own materials.
#include "io/mesh_preview.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "test_util.h"

namespace tray {
namespace {

TEST(MeshPreview, FramesTheMeshOnAFloorUnderASkyAndASun) {
  auto dir = test::temp_dir("mesh-preview");
  // A tetrahedron far from the origin, 10 units across.
  std::ofstream(dir / "t.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                  "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                                  "100 50 0\n110 50 0\n105 50 8\n105 60 4\n3 0 1 2\n3 0 3 1\n3 1 3 2\n3 2 3 0\n";
  EXPECT_TRUE(is_mesh_file("a/B.PLY"));
  EXPECT_TRUE(is_mesh_file("m.ply.gz"));
  EXPECT_TRUE(is_mesh_file("m.obj"));
  EXPECT_FALSE(is_mesh_file("s.json"));
  std::string text;
  Scene s = mesh_preview_scene((dir / "t.ply").string(), &text);
  EXPECT_NE(text.find("\"look_at\""), std::string::npos);
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.shapes.size(), 1u);  // the floor
  EXPECT_EQ(s.lights.size(), 2u);
  s.prepare();
  // The middle of the image sees the mesh; a corner pixel at the bottom sees the floor, at the
  // mesh's lowest point.
  Hit h;
  Ray centre = s.camera.generate_ray(0.5f * float(s.settings.width), 0.5f * float(s.settings.height), Vec2(0.5f, 0.5f));
  ASSERT_TRUE(s.intersect(centre, h));
  EXPECT_GE(h.prim, s.geometry.shape_count()) << "the mesh, not the floor";
  Ray low = s.camera.generate_ray(1, float(s.settings.height) - 1, Vec2(0.5f, 0.5f));
  ASSERT_TRUE(s.intersect(low, h));
  EXPECT_LT(h.prim, s.geometry.shape_count());
  EXPECT_NEAR(low.at(h.t).y, 50.0f, 1e-3f);
  // The whole mesh is in view: every vertex projects inside the image.
  for (Vec3 p : s.meshes[0].geom.positions) {
    bool seen = false;
    for (int y = 0; y < s.settings.height && !seen; y += 8)
      for (int x = 0; x < s.settings.width && !seen; x += 8) {
        Ray r = s.camera.generate_ray(float(x), float(y), Vec2(0.5f, 0.5f));
        seen = length(cross(normalize(p - r.o), normalize(r.d))) < 0.02f;
      }
    EXPECT_TRUE(seen) << p.x << ", " << p.y << ", " << p.z;
  }
  // An OBJ with a material library keeps its materials: here an emitter.
  std::ofstream(dir / "l.mtl") << "newmtl lamp\nKe 3 3 3\n";
  std::ofstream(dir / "l.obj") << "mtllib l.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lamp\nf 1 2 3\n";
  Scene lamp = mesh_preview_scene((dir / "l.obj").string());
  EXPECT_EQ(lamp.lights.size(), 3u);
  EXPECT_THROW(mesh_preview_scene((dir / "none.ply").string()), InputError);
  std::filesystem::remove_all(dir);
}

// --up: the named axis of the mesh is turned to +y (a right-handed turn, so the mesh is not
// mirrored), and the floor lies under the turned mesh.
TEST(MeshPreview, TheUpAxisTurnsToY) {
  auto dir = test::temp_dir("mesh-preview-up");
  // A triangle whose corners, as vectors, are independent: where they go fixes the turn.
  std::ofstream(dir / "t.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                  "10 20 30\n11 20 30\n10 22 34\n3 0 1 2\n";
  // Where each of the mesh's axes goes (as +-1, 2, 3 for x, y, z) for each choice of up.
  struct Case {
    const char* up;
    int to[3];
  };
  const Case cases[] = {{"y", {1, 2, 3}},   {"+y", {1, 2, 3}},  {"z", {1, -3, 2}}, {"+z", {1, -3, 2}},
                        {"x", {2, -1, 3}},  {"-y", {1, -2, -3}}, {"-z", {1, 3, -2}}, {"-x", {-2, 1, 3}}};
  const Vec3 p0(10, 20, 30), p1(11, 20, 30), p2(10, 22, 34);
  for (const Case& c : cases) {
    Scene s = mesh_preview_scene((dir / "t.ply").string(), nullptr, c.up);
    ASSERT_EQ(s.meshes.size(), 1u) << c.up;
    const auto& got = s.meshes[0].geom.positions;
    ASSERT_EQ(got.size(), 3u) << c.up;
    auto turned = [&](Vec3 p) {
      const float in[3] = {p.x, p.y, p.z};
      float out[3] = {};
      for (int a = 0; a < 3; ++a) out[std::abs(c.to[a]) - 1] = c.to[a] > 0 ? in[a] : -in[a];
      return Vec3(out[0], out[1], out[2]);
    };
    const Vec3 want[3] = {turned(p0), turned(p1), turned(p2)};
    for (int v = 0; v < 3; ++v) {
      EXPECT_NEAR(got[v].x, want[v].x, 1e-4f) << c.up << " vertex " << v;
      EXPECT_NEAR(got[v].y, want[v].y, 1e-4f) << c.up << " vertex " << v;
      EXPECT_NEAR(got[v].z, want[v].z, 1e-4f) << c.up << " vertex " << v;
    }
    // The floor (the one shape) lies at the turned mesh's lowest point.
    float lowest = std::min({want[0].y, want[1].y, want[2].y});
    ASSERT_EQ(s.shapes.size(), 1u);
    s.prepare();
    Hit h;
    Ray down{Vec3(want[0].x + 20, lowest + 100, want[0].z + 20), Vec3(0, -1, 0)};
    ASSERT_TRUE(s.intersect(down, h)) << c.up;
    EXPECT_NEAR(down.at(h.t).y, lowest, 1e-3f) << c.up;
  }
  for (const char* bad : {"w", "", "+-y", "yy", "Y"}) {
    try {
      mesh_preview_scene((dir / "t.ply").string(), nullptr, bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--up: expected the mesh's axis that points up"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
