// pbrt-v4 media: MakeNamedMedium, MediumInterface on shapes and the camera, interface shapes.
#include <nanovdb/NanoVDB.h>  // before the sampler, which uses its traits
#include <nanovdb/util/SampleFromVoxels.h>

#include "core/rng.h"
#include "media/cloud.h"
#include "io/nanovdb_test_util.h"
#include "io/pbrt_spectrum.h"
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

TEST_F(Media, NeutralInterfacesAreLeftOut) {
  auto l = load(std::string(kCamera) + R"(WorldBegin
MakeNamedMedium "fog" "string type" "homogeneous"
MediumInterface "fog" ""
Material "interface"
Shape "sphere"
MediumInterface "" ""
Shape "sphere"
)");
  EXPECT_NE(warning(l, "changes nothing").find("scene.pbrt:9"), std::string::npos);
  ASSERT_EQ(l.scene.shapes.size(), 1u);
}

// pbrt's procedural cloud, evaluated at every point of its box (in the medium's space), times
// sigma and scale; vacuum beyond the box.
TEST_F(Media, CloudMediaAreTheirProceduralDensity) {
  auto l = load(std::string(kCamera) + R"(WorldBegin
AttributeBegin
  Translate 0 -1 0
  MakeNamedMedium "cloud" "string type" "cloud" "float frequency" 1.5 "float density" 2 "float wispiness" 0.5
    "point3 p0" [-1 0 -1] "point3 p1" [1 1 1] "rgb sigma_s" [3 3 3] "rgb sigma_a" [0.5 0.5 0.5] "float scale" 2
AttributeEnd
MediumInterface "cloud" ""
Material "interface"
Shape "sphere" "float radius" 10
)");
  ASSERT_EQ(l.scene.shapes.size(), 1u);
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  const Medium& m = l.scene.media[size_t(l.scene.shapes[0].media.inside)];
  ASSERT_FALSE(m.homogeneous());
  EXPECT_EQ(m.majorant, Rgb(7.0f));  // the density is at most 1
  CloudDensity cloud{2, 0.5f, 1.5f};
  Pcg32 rng(8, 1);
  int dense = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 medium_space(-1 + 2 * rng.next_float(), rng.next_float(), -1 + 2 * rng.next_float());
    const float d = cloud(medium_space);
    const MediumPoint mp = m.at(medium_space - Vec3(0, 1, 0));
    EXPECT_NEAR(mp.sigma_s.r, 6 * d, 2e-3f);  // the point's round trip through the box's unit cube
    EXPECT_NEAR(mp.sigma_a.g, d, 4e-4f);
    dense += d > 0.5f;
  }
  EXPECT_GT(dense, 30);
  EXPECT_GT(m.at(Vec3(0, -0.99f, 0)).sigma_s.r, 5.0f);  // the dense base
  float t0, t1;
  EXPECT_FALSE(m.clip(Vec3(0, 0.5f, 0), Vec3(0, 1, 0), 10, t0, t1));  // above the box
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

// A uniformgrid's density scales sigma_a and sigma_s (times scale) and its Lescale grid the
// emission, over the box p0-p1 in the space where the medium is defined.
TEST_F(Media, UniformGridsScaleTheCoefficientsInTheirBox) {
  auto l = load(std::string(kCamera) + R"(WorldBegin
AttributeBegin
  Translate 1 2 3
  Scale 2 2 2
  MakeNamedMedium "smoke" "string type" "uniformgrid" "integer nx" 2 "integer ny" 1 "integer nz" 1
    "float density" [1 3] "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [1 1 1] "float scale" 2
    "point3 p0" [0 0 0] "point3 p1" [1 1 1] "rgb Le" [1 1 1] "float Lescale" [0.5 2] "float g" -0.3
AttributeEnd
MediumInterface "smoke" ""
Material "interface"
Shape "sphere" "float radius" 10
)");
  ASSERT_EQ(l.scene.shapes.size(), 1u);
  const Medium& m = l.scene.media[size_t(l.scene.shapes[0].media.inside)];
  ASSERT_FALSE(m.homogeneous());
  EXPECT_FLOAT_EQ(m.phase.g, -0.3f);
  const MediumPoint first = m.at(Vec3(1.5f, 3, 4)), second = m.at(Vec3(2.5f, 3, 4));  // the voxels' centres
  EXPECT_FLOAT_EQ(first.sigma_a.r, 0.2f);
  EXPECT_FLOAT_EQ(first.sigma_a.b, 0.6f);
  EXPECT_FLOAT_EQ(second.sigma_s.g, 6.0f);
  EXPECT_FLOAT_EQ(first.Le.r, 0.5f);
  EXPECT_FLOAT_EQ(second.Le.r, 2.0f);
  EXPECT_FLOAT_EQ(m.majorant.r, 6.6f);
  EXPECT_FLOAT_EQ(m.majorant.b, 7.8f);
  float t0, t1;
  ASSERT_TRUE(m.clip(Vec3(0, 3, 4), Vec3(1, 0, 0), kInfinity, t0, t1));
  EXPECT_FLOAT_EQ(t0, 1.0f);
  EXPECT_FLOAT_EQ(t1, 3.0f);
}

// An rgbgrid's grids are RGB; a missing one scales by 1. A uniformgrid's temperatures glow as
// pbrt's peak-normalised blackbodies at (T - offset) * scale, none at 100 K or below.
TEST_F(Media, RgbGridsAreColouredAndTemperaturesGlow) {
  auto l = load(std::string(kCamera) + R"(WorldBegin
MakeNamedMedium "juice" "string type" "rgbgrid" "integer nz" 2 "rgb sigma_s" [1 2 3  4 5 6] "float scale" 0.5
MakeNamedMedium "fire" "string type" "uniformgrid" "integer nx" 3 "float density" [1 1 1] "float temperature" [1500 1040 3000]
  "float temperatureoffset" 1000 "float temperaturescale" 2 "float Lescale" 3
MediumInterface "juice" "fire"
Material "interface"
Shape "sphere"
)");
  ASSERT_EQ(l.scene.shapes.size(), 1u);
  const Medium& juice = l.scene.media[size_t(l.scene.shapes[0].media.inside)];
  const MediumPoint low = juice.at(Vec3(0.5f, 0.5f, 0.25f)), high = juice.at(Vec3(0.5f, 0.5f, 0.75f));
  EXPECT_FLOAT_EQ(low.sigma_s.b, 1.5f);
  EXPECT_FLOAT_EQ(high.sigma_s.r, 2.0f);
  EXPECT_FLOAT_EQ(low.sigma_a.g, 0.5f);  // no sigma_a grid: scale times 1
  EXPECT_FLOAT_EQ(juice.majorant.b, 3.5f);
  EXPECT_TRUE(low.Le.is_black());
  const Medium& fire = l.scene.media[size_t(l.scene.shapes[0].media.outside)];
  const Rgb k1000 = fire.at(Vec3(1 / 6.0f, 0.5f, 0.5f)).Le, k80 = fire.at(Vec3(0.5f, 0.5f, 0.5f)).Le,
            k4000 = fire.at(Vec3(5 / 6.0f, 0.5f, 0.5f)).Le;
  const Rgb expected = blackbody_emission_rgb(1000) * 3.0f;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(k1000[c], expected[c], 1e-4f * expected.max());
  EXPECT_TRUE(k80.is_black());                  // (1040 - 1000) * 2 = 80 K
  EXPECT_GT(k1000.r, 5 * k1000.g);              // a red glow
  EXPECT_GT(k4000.r / k4000.b, 1.0f);           // warmer than white, and far brighter
  EXPECT_LT(k4000.r / k4000.b, k1000.r / std::max(k1000.b, 1e-30f));
  EXPECT_GT(k4000.g, 100 * k1000.g);
}

// A nanovdb medium: the file's density grid (NanoVDB's trilinear sample at the point's index
// coordinates) times sigma and scale, in the space where the medium is defined; its temperature
// grid glows as blackbodies times Lescale.
TEST_F(Media, NanoVdbMediaReadTheirDensityAndTemperatureGrids) {
  {
    std::ofstream os(path("fire.nvdb"), std::ios::binary);
    nanovdb::io::writeGrid(os, test::make_nanovdb_grid("density", false));
    nanovdb::io::writeGrid(os, test::make_nanovdb_grid("temperature", false, 0.5, {1, -2, 3}, 1000), nanovdb::io::Codec::ZIP);
  }
  auto l = load(std::string(kCamera) + R"(WorldBegin
AttributeBegin
  Translate 10 0 0
  MakeNamedMedium "fire" "string type" "nanovdb" "string filename" "fire.nvdb" "rgb sigma_a" [1 2 3] "rgb sigma_s" [0.5 0.5 0.5]
    "float scale" 3 "float Lescale" 2 "float temperatureoffset" 500 "float temperaturescale" 2 "float g" 0.4
AttributeEnd
MediumInterface "fire" ""
Material "interface"
Shape "sphere" "float radius" 100
)");
  ASSERT_EQ(l.scene.shapes.size(), 1u);
  const Medium& m = l.scene.media[size_t(l.scene.shapes[0].media.inside)];
  ASSERT_FALSE(m.homogeneous());
  EXPECT_FLOAT_EQ(m.phase.g, 0.4f);
  auto h = test::make_nanovdb_grid("density", false);
  const auto* grid = h.grid<float>();
  auto acc = grid->getAccessor();
  nanovdb::SampleFromVoxels<decltype(acc), 1, false> sampler(acc);
  const nanovdb::CoordBBox box = grid->tree().root().bbox();
  Pcg32 rng(5, 1);
  for (int n = 0; n < 200; ++n) {
    nanovdb::Vec3d idx;
    for (int k = 0; k < 3; ++k) idx[k] = box.min()[k] + rng.next_float() * float(box.max()[k] - box.min()[k] + 1);
    const nanovdb::Vec3d w = grid->indexToWorld(idx);
    const float density = sampler(nanovdb::Vec3f(float(idx[0]), float(idx[1]), float(idx[2])));
    const MediumPoint mp = m.at(Vec3(float(w[0]) + 10, float(w[1]), float(w[2])));
    EXPECT_NEAR(mp.sigma_a.b, 9 * density, 1e-4f);
    EXPECT_NEAR(mp.sigma_s.r, 1.5f * density, 1e-4f);
  }
  // At a voxel: temperature (1000 + density - 500) * 2 kelvin.
  const nanovdb::Coord c(2, 7, 4);
  const nanovdb::Vec3d w = grid->indexToWorld(nanovdb::Vec3d(c[0], c[1], c[2]));
  const Rgb le = m.at(Vec3(float(w[0]) + 10, float(w[1]), float(w[2]))).Le;
  const Rgb expected = blackbody_emission_rgb((500.0 + test::nanovdb_density_at(c[0], c[1], c[2])) * 2) * 2.0f;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(le[k], expected[k], 2e-3f * expected.max());
  // Errors: no file name, a missing grid, a damaged file (named).
  const std::string world = std::string(kCamera) + "WorldBegin\n";
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"string type\" \"nanovdb\"\n").find("needs \"string filename\""), std::string::npos);
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"string type\" \"nanovdb\" \"string filename\" \"fire.nvdb\" \"string gridname\" \"smoke\"\n")
                .find("holds no grid named \"smoke\""),
            std::string::npos);
  write("bad.nvdb", "NanoVDB0 but not really");
  EXPECT_NE(error(world + "MakeNamedMedium \"m\" \"string type\" \"nanovdb\" \"string filename\" \"bad.nvdb\"\n").find("bad.nvdb: error:"),
            std::string::npos);
}

// pbrt's normalisation: at the peak the spectrum is 1, so the luminance of a hot blackbody
// approaches (from below) that of a constant spectrum of 1, and its colour white's.
TEST(BlackbodyEmission, IsPeakNormalised) {
  const Rgb hot = blackbody_emission_rgb(6504);
  EXPECT_GT(hot.g, 0.5f);
  EXPECT_LT(hot.g, 1.0f);
  EXPECT_NEAR(hot.r / hot.g, 1.0f, 0.1f);
  EXPECT_NEAR(hot.b / hot.g, 1.0f, 0.1f);
}

TEST_F(Media, BadGridsAreErrorsWithTheirLine) {
  const std::string world = std::string(kCamera) + "WorldBegin\nMakeNamedMedium \"m\" \"string type\" ";
  auto err = [&](const std::string& rest) { return error(world + rest + "\n"); };
  EXPECT_NE(err(R"("uniformgrid" "integer nx" 2 "float density" [1 2 3])").find("\"density\" has 3 values; nx * ny * nz = 2"),
            std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "integer nx" 2 "float density" [1 2 3])").find("scene.pbrt:4"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float density" [-1])").find("values must lie in [0, 1e30]"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float density" [1e30] "rgb sigma_s" [2 2 2])").find("exceed 1e30"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "integer nx" 0 "float density" [1])").find("must be positive"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "integer nx" 65536 "integer ny" 65536 "integer nz" 65536 "float density" [1])").find("\"density\" has 1 values"),
            std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float density" [1] "point3 p1" [1 0 1])").find("p1 must exceed p0"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float g" 0)").find("needs \"float density\""), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float density" [1 1] "integer nx" 2 "float Lescale" [1 2 3])").find("\"Lescale\" has 3 values"),
            std::string::npos);
  EXPECT_NE(err(R"("rgbgrid" "float g" 0)").find("needs \"rgb sigma_a\" or \"rgb sigma_s\""), std::string::npos);
  EXPECT_NE(err(R"("rgbgrid" "rgb sigma_s" [1 1 1] "rgb Le" [1 1 1])").find("with \"Le\" needs \"rgb sigma_a\""), std::string::npos);
  EXPECT_NE(err(R"("rgbgrid" "rgb sigma_s" [1 1 1 1 1 1] "integer nx" 3)").find("\"sigma_s\" has 6 values; nx * ny * nz = 3 voxels need 9"), std::string::npos);
  EXPECT_NE(err(R"("homogeneous" "rgb sigma_s" [1 1 1 1 1 1])").find("needs 3 numbers, not 6"), std::string::npos);
  EXPECT_NE(err(R"("rgbgrid" "rgb sigma_s" [1 1 1] "float Lescale" [1 2])").find("is one number"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float density" [1] "float temperature" [1 2])").find("\"temperature\" has 2 values"), std::string::npos);
  EXPECT_NE(err(R"("uniformgrid" "float density" [1] "float temperature" [900] "rgb Le" [1 1 1])").find("not both"), std::string::npos);
}

// The subsurface material is a dielectric boundary (index 1.33 by default) around a medium of
// its coefficients: measured by name (per mm, times scale), given, from a diffuse reflectance
// and mean free path, or pbrt-v4's default (whole milk). MakeNamedMedium reads presets too.
TEST_F(Media, SubsurfaceMaterialsHoldTheirMedium) {
  auto l = load(std::string(R"(MakeNamedMedium "air" "string type" "homogeneous" "rgb sigma_s" [0.01 0.01 0.01] "rgb sigma_a" [0 0 0]
MediumInterface "" "air"
)") + kCamera + R"(WorldBegin
MakeNamedMedium "stone" "string type" "homogeneous" "string preset" "Marble" "float scale" 10
MakeNamedMedium "fluff" "string type" "homogeneous" "string preset" "Candyfloss"
AttributeBegin
  Material "subsurface" "string name" "Ketchup" "float scale" 2 "float eta" 1.5
  Shape "sphere"
AttributeEnd
AttributeBegin
  Material "subsurface" "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [1 2 3] "float g" 0.5 "float roughness" 0.3
  Shape "sphere"
AttributeEnd
AttributeBegin
  Material "subsurface" "rgb reflectance" [0.2 0.5 0.8] "rgb mfp" [1 2 4]
  Shape "sphere"
AttributeEnd
Material "subsurface"
Shape "sphere"
)");
  const Scene& s = l.scene;
  ASSERT_EQ(s.shapes.size(), 4u);
  auto medium = [&](size_t i) -> const Medium& {
    EXPECT_EQ(s.shapes[i].media.outside, s.camera_medium);  // the medium around stays outside
    EXPECT_GE(s.shapes[i].media.inside, 0);
    return s.media[size_t(s.shapes[i].media.inside)];
  };
  const Medium& ketchup = medium(0);
  EXPECT_FLOAT_EQ(ketchup.sigma_a.g, 2 * 0.97f);
  EXPECT_FLOAT_EQ(ketchup.sigma_s.r, 2 * 0.18f);
  EXPECT_EQ(ketchup.phase.g, 0.0f);
  const auto* glass = std::get_if<Dielectric>(&s.materials[s.shapes[0].material].component(0).brdf);
  ASSERT_NE(glass, nullptr);
  EXPECT_FLOAT_EQ(glass->eta, 1.5f);
  const Medium& given = medium(1);
  EXPECT_FLOAT_EQ(given.sigma_s.b, 3.0f);
  EXPECT_FLOAT_EQ(given.phase.g, 0.5f);
  EXPECT_NE(std::get_if<RoughDielectric>(&s.materials[s.shapes[1].material].component(0).brdf), nullptr);
  const Medium& diffuse = medium(2);
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(diffuse.sigma_t()[c], 1.0f / float(1 << c));  // 1 / mfp
  const Rgb albedo = diffuse.sigma_s * Rgb(1, 2, 4);
  EXPECT_LT(albedo.r, albedo.g);  // a brighter reflectance needs a higher albedo
  EXPECT_LT(albedo.g, albedo.b);
  EXPECT_NE(warning(l, "diffusion dipole").find("scene.pbrt"), std::string::npos);
  EXPECT_FLOAT_EQ(medium(3).sigma_s.g, 3.21f);  // whole milk
  EXPECT_FLOAT_EQ(glass->eta, 1.5f);
  // The named media: the preset's coefficients times scale; an unknown preset is a warning.
  bool marble = false;
  for (const Medium& m : s.media) marble = marble || std::fabs(m.sigma_s.b - 30.0f) < 1e-4f;
  EXPECT_TRUE(marble);
  EXPECT_NE(warning(l, "no measured medium is named \"Candyfloss\"").find("scene.pbrt:7"), std::string::npos);
  const std::string world = std::string(kCamera) + "WorldBegin\n";
  EXPECT_NE(error(world + "Material \"subsurface\" \"string name\" \"Candyfloss\"\n").find("no measured medium is named \"Candyfloss\""),
            std::string::npos);
  EXPECT_NE(error(world + "Material \"subsurface\" \"rgb sigma_a\" [1 1 1]\n").find("go together"), std::string::npos);
  EXPECT_NE(error(world + "Material \"subsurface\" \"rgb reflectance\" [0.5 0.5 0.5] \"rgb mfp\" [0 1 1]\n").find("must be positive"),
            std::string::npos);
}

}  // namespace
}  // namespace tray
