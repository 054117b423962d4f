// White furnace for every material that absorbs nothing: inside a uniform environment of
// radiance 1, a sphere of it is invisible (every pixel reads 1), whatever the light paths
// through or off it. This exercises delta lobes, refraction and its 1/eta^2 radiance scaling,
// and mixtures, end to end through the integrator.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "test_util.h"

namespace tray {
namespace {

// The mean green of the pixels well inside the sphere's image (24 x 24, the sphere at its
// centre), and its standard error.
test::MeanSe sphere_mean(const Film& film) {
  std::vector<double> v;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      if (std::abs(x - 11.5) < 6 && std::abs(y - 11.5) < 6) v.push_back(test::pixel_mean(film, x, y, 1));
  return test::mean_se(v);
}

void expect_invisible(const std::string& material, const char* name) {
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [24, 24], "spp": 64, "max_depth": 64, "seed": 9, "rr_depth": 16}},
    "camera": {{"fov": 30, "look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
    "materials": [{}],
    "shapes": [{{"type": "sphere", "radius": 1, "material": "m"}}],
    "lights": [{{"type": "infinite", "radiance": 1}}]
  }})", material);
  Film film = test::render_json(json);
  auto [m, se] = sphere_mean(film);
  // Paths cut by the depth limit lose a little: 64 bounces inside glass keep > 0.999.
  EXPECT_NEAR(m, 1.0, 5 * se + 2e-3) << name << ": standard error " << se;
}

TEST(MaterialFurnace, WhiteLambertian) { expect_invisible(R"({"name": "m", "type": "lambertian", "albedo": 1})", "lambertian"); }
TEST(MaterialFurnace, PerfectMirror) { expect_invisible(R"({"name": "m", "type": "mirror", "reflectance": 1})", "mirror"); }
TEST(MaterialFurnace, SmoothGlass) { expect_invisible(R"({"name": "m", "type": "dielectric", "eta": 1.5})", "glass"); }
TEST(MaterialFurnace, ThinGlass) { expect_invisible(R"({"name": "m", "type": "dielectric", "eta": 1.5, "thin": true})", "thin glass"); }
TEST(MaterialFurnace, MixOfDiffuseAndMirror) {
  expect_invisible(R"({"name": "m", "type": "mix", "components": [
      {"weight": 0.6, "type": "lambertian", "albedo": 1}, {"weight": 0.4, "type": "mirror", "reflectance": 1}]})",
                   "mix");
}

// Fibres that absorb nothing: strands of curves (tubes, their frames along the strands, their
// back faces passed by light that crosses a fibre) across the view, of several roughnesses.
TEST(MaterialFurnace, LosslessHair) {
  for (const char* roughness : {R"("beta_m": 0.2, "beta_n": 0.3)", R"("beta_m": 0.6, "beta_n": 0.8)"}) {
    const std::string json = fmt::format(R"({{
      "render": {{"resolution": [24, 24], "spp": 64, "max_depth": 64, "seed": 5, "rr_depth": 16}},
      "camera": {{"fov": 30, "look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
      "materials": [{{"name": "m", "type": "hair", "sigma_a": 0, {}}}],
      "shapes": [{{"type": "curves", "width": 0.3, "material": "m", "strands": [
          [[-3, -0.2, 0], [-1, -0.2, 0.3], [1, -0.2, -0.3], [3, -0.2, 0]],
          [[-3, 0.15, 0.2], [-1, 0.15, -0.1], [1, 0.15, 0.1], [3, 0.15, -0.2]]]}}],
      "lights": [{{"type": "infinite", "radiance": 1}}]
    }})", roughness);
    Film film = test::render_json(json);
    std::vector<double> v;
    for (int y = 9; y < 15; ++y)
      for (int x = 4; x < 20; ++x) v.push_back(test::pixel_mean(film, x, y, 1));
    auto [m, se] = test::mean_se(v);
    EXPECT_GT(se, 0) << "the strands are in view";
    EXPECT_NEAR(m, 1.0, 5 * se + 2e-3) << roughness << ": standard error " << se;
  }
}

// A sphere of a diffuse sheet (reflectance R, transmittance T) in the uniform environment: the
// inside of its shell sees L_in = R L_in + T (the environment seen through the shell), so
// L_in = T / (1 - R), and the outside sends R + T L_in = R + T^2 / (1 - R) toward the camera.
TEST(MaterialFurnace, DiffuseSheetSphereShowsItsClosedForm) {
  const double r = 0.3, t = 0.5, expected = r + t * t / (1 - r);
  std::string json = R"({
    "render": {"resolution": [24, 24], "spp": 256, "max_depth": 64, "seed": 4, "rr_depth": 16},
    "camera": {"fov": 30, "look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "diffuse_transmission", "reflectance": 0.3, "transmittance": 0.5}],
    "shapes": [{"type": "sphere", "radius": 1, "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Film film = test::render_json(json);
  auto [m, se] = sphere_mean(film);
  // 0.8^64 of a path's weight is what the depth limit can cut: under 1e-6.
  EXPECT_NEAR(m, expected, 5 * se + 1e-4) << "standard error " << se;
  // And the reflection alone would be far off: the transmitted light is there.
  EXPECT_GT(m, r + 0.2);
}

// A thin pane of tinted glass seen straight on in the uniform environment: it reflects
// R' = 2R / (1 + R) of the sky and lets 1 - R' through, tinted: R' + (1 - R') tint.
TEST(MaterialFurnace, TintedThinGlassPassesItsTint) {
  Film film = test::render_json(R"({
    "render": {"resolution": [8, 8], "spp": 256, "max_depth": 4, "seed": 2},
    "camera": {"type": "orthographic", "view_size": 1, "look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "dielectric", "eta": 1.5, "thin": true, "transmittance": [0.25, 0.5, 1]}],
    "shapes": [{"type": "quad", "corner": [-2, -2, 0], "edge_u": [4, 0, 0], "edge_v": [0, 4, 0], "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })");
  const double r = 0.04, rp = 2 * r / (1 + r);  // Fresnel at normal incidence for eta 1.5
  const double tint[3] = {0.25, 0.5, 1};
  for (int c = 0; c < 3; ++c) {
    std::vector<double> v;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) v.push_back(test::pixel_mean(film, x, y, c));
    auto [m, se] = test::mean_se(v);
    EXPECT_NEAR(m, rp + (1 - rp) * tint[c], 5 * se + 1e-6) << "channel " << c;
  }
}

}  // namespace
}  // namespace tray
