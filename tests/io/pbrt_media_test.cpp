// pbrt-v4 media: MakeNamedMedium, MediumInterface on shapes and the camera, interface shapes.
#include "io/pbrt_test_util.h"

namespace tray {
namespace {

using Media = test::PbrtFixture;

constexpr const char* kCamera = R"(LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective"
)";

TEST_F(Media, HomogeneousMediaBoundShapesAndHoldTheCamera) {
  auto l = load(std::string(R"(MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [0.1 0.2 0.3]
  "rgb sigma_s" [1 2 3] "float scale" 2 "float g" 0.5
MediumInterface "" "fog"
)") + kCamera + R"(WorldBegin
MakeNamedMedium "ink" "string type" "homogeneous" "rgb Le" [1 2 3] "float Lescale" 0.5
AttributeBegin
  MediumInterface "ink" "fog"
  Material "interface"
  Shape "sphere" "float radius" 1
AttributeEnd
AttributeBegin
  MediumInterface "ink" "fog"
  Material "dielectric"
  Translate 3 0 0
  Shape "sphere" "float radius" 1
AttributeEnd
Shape "disk" "float radius" 10
)");
  const Scene& s = l.scene;
  ASSERT_EQ(s.media.size(), 2u);
  const Medium& fog = s.media[size_t(s.camera_medium)];
  EXPECT_FLOAT_EQ(fog.sigma_a.g, 0.4f);
  EXPECT_FLOAT_EQ(fog.sigma_s.b, 6.0f);
  EXPECT_FLOAT_EQ(fog.phase.g, 0.5f);
  ASSERT_EQ(s.shapes.size(), 3u);
  const int32_t ink = s.shapes[0].media.inside;
  ASSERT_GE(ink, 0);
  EXPECT_NE(ink, s.camera_medium);
  EXPECT_FLOAT_EQ(s.media[size_t(ink)].sigma_a.r, 1.0f);  // pbrt-v4's defaults
  EXPECT_FLOAT_EQ(s.media[size_t(ink)].sigma_s.r, 1.0f);
  EXPECT_FLOAT_EQ(s.media[size_t(ink)].emission.b, 1.5f);
  EXPECT_TRUE(fog.emission.is_black());
  EXPECT_EQ(s.shapes[0].media.outside, s.camera_medium);
  EXPECT_TRUE(s.materials[s.shapes[0].material].is_interface());
  EXPECT_FALSE(s.materials[s.shapes[1].material].is_interface());
  EXPECT_EQ(s.shapes[1].media.inside, ink);
  // The disk was declared with the camera's MediumInterface ("" "fog") still current, as in
  // pbrt-v4: its front faces the fog.
  EXPECT_EQ(s.shapes[2].media.outside, s.camera_medium);
  EXPECT_EQ(s.shapes[2].media.inside, -1);
}

TEST_F(Media, AMediumMayBeDefinedAfterItsUse) {
  auto l = load(std::string(kCamera) + R"(WorldBegin
MediumInterface "smoke" ""
Material "interface"
Shape "sphere"
MakeNamedMedium "smoke" "string type" "homogeneous" "rgb sigma_s" [0.5 0.5 0.5] "rgb sigma_a" [0 0 0]
)");
  ASSERT_EQ(l.scene.shapes.size(), 1u);
  EXPECT_FLOAT_EQ(l.scene.media[size_t(l.scene.shapes[0].media.inside)].sigma_s.g, 0.5f);
}

TEST_F(Media, UnsupportedMediaAreVacuumAndNeutralInterfacesLeftOut) {
  auto l = load(std::string(kCamera) + R"(WorldBegin
MakeNamedMedium "cloud" "string type" "nanovdb" "string filename" "cloud.nvdb"
MediumInterface "cloud" ""
Material "interface"
Shape "sphere"
MediumInterface "" ""
Shape "sphere"
)");
  EXPECT_NE(warning(l, "\"nanovdb\" are not supported").find("scene.pbrt:4"), std::string::npos);
  EXPECT_NE(warning(l, "changes nothing").find("scene.pbrt:9"), std::string::npos);
  ASSERT_EQ(l.scene.shapes.size(), 1u);
  EXPECT_TRUE(l.scene.media[size_t(l.scene.shapes[0].media.inside)].sigma_t().is_black());
}

TEST_F(Media, BadMediaAreErrorsWithTheirLine) {
  const std::string world = std::string(kCamera) + "WorldBegin\n";
  EXPECT_NE(error(world + "MediumInterface \"water\" \"\"\nShape \"sphere\"\n").find("scene.pbrt:4"), std::string::npos);
  EXPECT_NE(error(world + "MediumInterface \"water\" \"\"\n").find("no medium named \"water\""), std::string::npos);
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"string type\" \"homogeneous\" \"float g\" 1\n").find("strictly between -1 and 1"),
            std::string::npos);
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"string type\" \"homogeneous\" \"rgb sigma_a\" [-1 0 0]\n").find("scene.pbrt:4"),
            std::string::npos);
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"string type\" \"fluffy\"\n").find("unknown medium type \"fluffy\""), std::string::npos);
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"float g\" 0\n").find("missing \"string type\""), std::string::npos);
}

}  // namespace
}  // namespace tray
