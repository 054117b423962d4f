// Light sampling, BRDF sampling and their combination by MIS estimate the same integral: their
// images agree within noise, whichever way lights are chosen.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "test_util.h"

namespace tray {
namespace {

// A plane and a sphere under a large, close sphere light, a small disc light, a point light and
// a dim environment.
std::string scene(const std::string& extra, int max_depth = 3, int seed = 11) {
  return fmt::format(R"({{
    "render": {{"resolution": [16, 12], "spp": 512, "max_depth": {}, "seed": {} {}}},
    "camera": {{"fov": 50, "look_at": {{"eye": [0, 1.5, 4], "target": [0, 0.5, 0]}}}},
    "materials": [{{"name": "a", "type": "lambertian", "albedo": [0.7, 0.5, 0.3]}}],
    "shapes": [
      {{"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"}},
      {{"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "a"}},
      {{"type": "sphere", "center": [1.2, 1.4, 0.3], "radius": 0.6, "emission": {{"radiance": 2}}}},
      {{"type": "disc", "center": [-1, 2, 0], "normal": [0, -1, 0], "radius": 0.2, "emission": {{"radiance": 20}}}}
    ],
    "lights": [{{"type": "point", "position": [-1.5, 1, 1], "intensity": 1}}, {{"type": "infinite", "radiance": 0.1}}]
  }})", max_depth, seed, extra);
}

// Mean of the whole image and its standard error from the per-pixel spread about a reference
// image with the same expectation per pixel.
void expect_same_expectation(const Film& a, const Film& b, const char* what) {
  std::vector<double> d;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < 3; ++c) d.push_back(test::pixel_mean(a, x, y, c) - test::pixel_mean(b, x, y, c));
  auto [m, se] = test::mean_se(d);
  EXPECT_NEAR(m, 0.0, 5 * se) << what << ": mean difference " << m << ", se " << se;
}

TEST(Mis, WithAndWithoutMisConvergeToTheSameImage) {
  Film mis = test::render_json(scene(R"(, "mis": true)"));
  Film plain = test::render_json(scene(R"(, "mis": false)"));
  expect_same_expectation(mis, plain, "mis vs no mis");
}

TEST(Mis, LightSelectionStrategiesAgree) {
  Film all = test::render_json(scene(R"(, "light_selection": "all")"));
  Film power = test::render_json(scene(R"(, "light_selection": "power", "light_samples": 2)"));
  Film uniform = test::render_json(scene(R"(, "light_selection": "uniform", "light_samples": 2)"));
  Film bvh = test::render_json(scene(R"(, "light_selection": "bvh", "light_samples": 2)"));
  expect_same_expectation(all, power, "all vs power");
  expect_same_expectation(all, uniform, "all vs uniform");
  expect_same_expectation(all, bvh, "all vs bvh");
}

// A ceiling panel of 2 n^2 triangles at y = 2.2 over [-1.5, 1.5]^2, facing down, as OBJ; with
// `uvs`, texture coordinates from (0, 0) to (1, 1) across it.
bool write_panel(const std::filesystem::path& obj, int n, bool uvs) {
  std::FILE* f = std::fopen(obj.c_str(), "w");
  if (!f) return false;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      fmt::print(f, "v {} 2.2 {}\n", -1.5 + 3.0 * i / n, -1.5 + 3.0 * j / n);
      if (uvs) fmt::print(f, "vt {} {}\n", double(i) / n, double(j) / n);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
      if (uvs) fmt::print(f, "f {0}/{0} {1}/{1} {2}/{2}\nf {0}/{0} {2}/{2} {3}/{3}\n", a, b, d, c);
      else fmt::print(f, "f {} {} {}\nf {} {} {}\n", a, b, d, a, d, c);
    }
  return std::fclose(f) == 0;
}

// An emissive mesh of many triangles (a ceiling panel, tessellated), which the bvh selection
// samples triangle by triangle, over a plane and a sphere: its image agrees with the power
// selection's (triangles by area) and with its own without MIS, which checks the density MIS
// gives BRDF samples that hit a single triangle.
TEST(Mis, MeshLightTrianglesAgreeAcrossSelections) {
  auto dir = test::temp_dir("mesh-light");
  const auto obj = dir / "panel.obj";
  ASSERT_TRUE(write_panel(obj, 6, false));
  auto render = [&](const std::string& settings) {
    return test::render_json(fmt::format(R"({{
      "render": {{"resolution": [16, 12], "spp": 512, "max_depth": 3, "seed": 21 {}}},
      "camera": {{"fov": 50, "look_at": {{"eye": [0, 1.5, 4], "target": [0, 0.5, 0]}}}},
      "materials": [{{"name": "a", "type": "lambertian", "albedo": [0.7, 0.5, 0.3]}}],
      "shapes": [
        {{"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"}},
        {{"type": "sphere", "center": [0.4, 0.5, 0], "radius": 0.5, "material": "a"}},
        {{"type": "mesh", "file": "{}", "emission": {{"radiance": 3}}}}
      ]
    }})", settings, obj.string()));
  };
  Film bvh = render(R"(, "light_selection": "bvh")");
  Film power = render(R"(, "light_selection": "power")");
  Film plain = render(R"(, "light_selection": "bvh", "mis": false)");
  expect_same_expectation(bvh, power, "bvh vs power");
  expect_same_expectation(bvh, plain, "bvh with vs without mis");
  std::filesystem::remove_all(dir);
}

// A mesh light under a checkerboard of black and white: each triangle's weight in the light
// choice is its own part of the texture (the black ones keep a small floor), and the light
// selections, with and without MIS, still agree.
TEST(Mis, TexturedMeshLightTrianglesWeighTheirOwnTexels) {
  auto dir = test::temp_dir("mesh-light-texture");
  const auto obj = dir / "panel.obj";
  const int n = 6;
  ASSERT_TRUE(write_panel(obj, n, true));
  auto scene_text = [&](const std::string& settings) {
    return fmt::format(R"({{
      "render": {{"resolution": [16, 12], "spp": 512, "max_depth": 3, "seed": 23 {}}},
      "camera": {{"fov": 50, "look_at": {{"eye": [0, 1.5, 4], "target": [0, 0.5, 0]}}}},
      "materials": [{{"name": "a", "type": "lambertian", "albedo": [0.7, 0.5, 0.3]}}],
      "shapes": [
        {{"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"}},
        {{"type": "sphere", "center": [0.4, 0.5, 0], "radius": 0.5, "material": "a"}},
        {{"type": "mesh", "file": "{}", "emission": {{"radiance": 3,
          "texture": {{"type": "checkerboard", "colors": [1, 0], "scale": 2}}}}}}
      ]
    }})", settings, obj.string());
  };
  Scene scene = parse_scene_json(scene_text(""), "t.json");
  scene.prepare();
  const MeshLight* light = nullptr;
  for (const Light& l : scene.lights)
    if (const auto* m = std::get_if<MeshLight>(&l)) light = m;
  ASSERT_TRUE(light);
  ASSERT_EQ(light->triangles.size(), size_t(2 * n * n));
  int bright = 0, dark = 0;
  for (size_t i = 0; i < light->triangles.size(); ++i) {
    const float w = light->texture_mean[i].g;
    // Each triangle lies within one check: white (1), or black with the floor 0.05 * 0.5.
    EXPECT_TRUE(w == 1.0f || std::fabs(w - 0.025f) < 1e-6f) << i << ": " << w;
    bright += w == 1.0f;
    dark += w < 1.0f;
  }
  EXPECT_EQ(bright, n * n);
  EXPECT_EQ(dark, n * n);
  EXPECT_NEAR(light->power() / (3 * 9 * kPiD * 0.5), 1 + 0.025, 1e-5);  // half the panel white, plus the floor
  Film bvh = test::render_json(scene_text(R"(, "light_selection": "bvh")"));
  Film power = test::render_json(scene_text(R"(, "light_selection": "power")"));
  Film plain = test::render_json(scene_text(R"(, "light_selection": "bvh", "mis": false)"));
  expect_same_expectation(bvh, power, "bvh vs power");
  expect_same_expectation(bvh, plain, "bvh with vs without mis");
  std::filesystem::remove_all(dir);
}

TEST(Mis, DirectIntegratorEqualsPathAtDepthOne) {
  Film direct = test::render_json(scene(R"(, "integrator": "direct")"));
  Film path1 = test::render_json(scene("", 1, 12));
  expect_same_expectation(direct, path1, "direct vs path depth 1");
}

// Clamping changes only contributions after a bounce: with max_depth 1 and a high clamp the
// image is unchanged bit for bit; with a low clamp it darkens.
TEST(Mis, ClampTouchesOnlyIndirectLight) {
  Film base = test::render_json(scene("", 1));
  Film clamped = test::render_json(scene(R"(, "clamp": 0.001)", 1));
  size_t same = 0;
  for (size_t i = 0; i < base.pixels().size(); ++i) same += base.pixels()[i].sum[0].v == clamped.pixels()[i].sum[0].v;
  EXPECT_EQ(same, base.pixels().size()) << "direct light is never clamped";
  Film deep = test::render_json(scene(""));
  Film deep_clamped = test::render_json(scene(R"(, "clamp": 0.001)"));
  double a = 0, b = 0;
  for (size_t i = 0; i < deep.pixels().size(); ++i) {
    a += deep.pixels()[i].sum[1].value();
    b += deep_clamped.pixels()[i].sum[1].value();
  }
  EXPECT_LT(b, a);
}

}  // namespace
}  // namespace tray
