// The separate accounts add up to the beauty image, and each holds what it should.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include "io/aov_io.h"
#include "render/aov_images.h"
#include "test_util.h"

namespace tray {
namespace {

AovImages render_aovs(const std::string& json) {
  Scene scene = parse_scene_json(json, "aov.json");
  scene.prepare();
  Film film(scene.settings.width, scene.settings.height);
  AovFilm aovs(film.width(), film.height());
  RenderOptions opt;
  opt.sample_end = uint64_t(scene.settings.spp);
  opt.aovs = &aovs;
  render(scene, film, opt);
  return make_aov_images(film, aovs);
}

const char* kScene = R"({
  "render": {"resolution": [24, 18], "spp": 8, "max_depth": 6, "seed": 3},
  "camera": {"fov": 50, "look_at": {"eye": [0, 1.5, 4], "target": [0, 0.5, 0]}},
  "materials": [{"name": "a", "type": "lambertian", "albedo": [0.7, 0.5, 0.3]}],
  "shapes": [
    {"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"},
    {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "a"},
    {"type": "sphere", "center": [1.2, 1.4, 0.3], "radius": 0.3, "emission": {"radiance": 5}}
  ],
  "lights": [{"type": "infinite", "radiance": 0.1}]
})";

TEST(Aovs, DirectPlusIndirectPlusEmittedIsTheBeauty) {
  AovImages a = render_aovs(kScene);
  double direct = 0, indirect = 0, emitted = 0, diffuse2 = 0;
  for (size_t i = 0; i < a.beauty.size(); ++i) {
    double sum = double(a.direct[i]) + a.indirect[i] + a.emitted[i];
    EXPECT_NEAR(sum, a.beauty[i], 1e-5 * (1 + std::fabs(a.beauty[i]))) << i;
    direct += a.direct[i];
    indirect += a.indirect[i];
    emitted += a.emitted[i];
    diffuse2 += a.diffuse2[i];
    EXPECT_LE(a.diffuse2[i], a.indirect[i] + 1e-6f) << "two diffuse bounces are indirect light";
  }
  EXPECT_GT(direct, 0);
  EXPECT_GT(indirect, 0);
  EXPECT_GT(emitted, 0);  // the environment and the emitter are seen directly
  EXPECT_GT(diffuse2, 0);
}

TEST(Aovs, AlbedoNormalDepthAndCounts) {
  AovImages a = render_aovs(kScene);
  // The centre pixel sees the sphere of albedo (0.7, 0.5, 0.3) about 3.5 units away, facing us.
  size_t c = size_t(9) * 24 + 12;
  EXPECT_NEAR(a.albedo[3 * c], 0.7f, 1e-5f);
  EXPECT_NEAR(a.albedo[3 * c + 2], 0.3f, 1e-5f);
  EXPECT_GT(a.normal[3 * c + 2], 0.5f);
  EXPECT_NEAR(a.depth[c], 3.6f, 0.3f);
  EXPECT_EQ(a.count[c], 8.0f);
  EXPECT_GT(a.variance[c], 0.0f);
}

// Where the camera ray scatters in a medium before reaching a surface, the guides are the
// medium's single-scattering albedo, a normal facing the camera and the distance to the
// scattering point: in fog that fills everything, every sample's.
TEST(Aovs, GuidesInAMediumAreItsAlbedoFacingTheCamera) {
  AovImages a = render_aovs(R"({
    "render": {"resolution": [8, 6], "spp": 4, "max_depth": 3, "seed": 4},
    "media": [{"name": "fog", "sigma_a": [0.5, 0.25, 0.1], "sigma_s": [0.5, 0.75, 0.9]}],
    "camera": {"fov": 30, "medium": "fog", "look_at": {"eye": [0, 0, 0], "target": [0, 0, -1]}},
    "lights": [{"type": "infinite", "radiance": 1}]
  })");
  double depth = 0;
  for (size_t i = 0; i < a.count.size(); ++i) {
    EXPECT_NEAR(a.albedo[3 * i], 0.5f, 1e-5f) << i;
    EXPECT_NEAR(a.albedo[3 * i + 1], 0.75f, 1e-5f) << i;
    EXPECT_NEAR(a.albedo[3 * i + 2], 0.9f, 1e-5f) << i;
    EXPECT_GT(a.normal[3 * i + 2], 0.9f) << i;  // toward the camera, which looks along -z
    EXPECT_GT(a.depth[i], 0.0f) << i;
    depth += a.depth[i];
  }
  // The mean free path is 1 in every channel: the mean distance to the first scattering.
  EXPECT_NEAR(depth / double(a.count.size()), 1.0, 0.35);
}

// The normal layer holds the normal that shading used: with a normal map, the mapped one.
TEST(Aovs, NormalIsAfterNormalMapping) {
  const float tilt = 25.0f * float(M_PI) / 180.0f;
  auto scene = [&](bool mapped) {
    return fmt::format(R"({{
      "render": {{"resolution": [8, 6], "spp": 2, "max_depth": 1}},
      "camera": {{"fov": 30, "look_at": {{"eye": [0, 3, 0.5], "target": [0, 0, 0]}}}},
      "materials": [{{"name": "m", "type": "lambertian", "albedo": 0.5 {}}}],
      "shapes": [{{"type": "quad", "corner": [-20, 0, 20], "edge_u": [40, 0, 0], "edge_v": [0, 0, -40], "material": "m"}}],
      "lights": [{{"type": "infinite", "radiance": 1}}]
    }})", mapped ? fmt::format(R"(, "normal_map": {{"type": "constant", "value": [{}, 0.5, {}]}})", 0.5f + 0.5f * std::sin(tilt),
                               0.5f + 0.5f * std::cos(tilt))
                 : "");
  };
  AovImages flat = render_aovs(scene(false)), mapped = render_aovs(scene(true));
  for (size_t i = 0; i < flat.count.size(); ++i) {
    EXPECT_NEAR(flat.normal[3 * i + 1], 1.0f, 1e-5f) << i;
    // The quad's dp/du is +x: the map tilts the normal toward +x by 25 degrees.
    EXPECT_NEAR(mapped.normal[3 * i], std::sin(tilt), 1e-3f) << i;
    EXPECT_NEAR(mapped.normal[3 * i + 1], std::cos(tilt), 1e-3f) << i;
  }
}

TEST(Aovs, WrittenAsOneMultiLayerExrAndAsPfm) {
  AovImages a = render_aovs(kScene);
  auto dir = test::temp_dir("aov");
  std::string exr = (dir / "aovs.exr").string();
  write_aovs(exr, a);
  Imf::InputFile f(exr.c_str());
  for (const char* ch : {"R", "G", "B", "direct.R", "indirect.G", "diffuse2.B", "emitted.R", "albedo.G", "normal.B",
                         "depth.Y", "count.Y", "variance.Y"})
    EXPECT_NE(f.header().channels().findChannel(ch), nullptr) << ch;
  write_aovs((dir / "aovs.pfm").string(), a);
  EXPECT_TRUE(std::filesystem::exists(dir / "aovs.direct.pfm"));
  EXPECT_TRUE(std::filesystem::exists(dir / "aovs.depth.pfm"));
  // PF header, 24 x 18, then 24 * 18 * 3 floats.
  EXPECT_EQ(std::filesystem::file_size(dir / "aovs.beauty.pfm"), std::string("PF\n24 18\n-1.0\n").size() + 24 * 18 * 12);
}

}  // namespace
}  // namespace tray
