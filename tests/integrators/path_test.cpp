// Analytic scenes for the path tracer: furnaces and directly lit planes, each judged against
// its closed-form value with a tolerance from the estimator's own standard error.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "test_util.h"

namespace tray {
namespace {

using test::mean_se;
using test::pixel_mean;
using test::render_json;

// A convex Lambertian sphere of albedo a inside a uniform environment of radiance 1 reflects
// exactly a (every reflected ray escapes); the environment seen directly is exactly 1.
TEST(Furnace, WhiteFurnaceSphere) {
  std::string json = R"({
    "render": {"resolution": [48, 48], "spp": 64, "max_depth": 10, "seed": 1},
    "camera": {"fov": 30, "look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.8}],
    "shapes": [{"type": "sphere", "radius": 1, "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Scene scene;
  Film film = render_json(json, 0, &scene);
  Sphere sphere{Vec3(0.0f), 1.0f};
  std::vector<double> inside;
  int outside = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      // Classify the pixel by rays through its corners: all hit, or none hit.
      int hits = 0;
      for (int k = 0; k < 4; ++k) {
        Ray r = scene.camera.generate_ray(float(x + (k & 1)), float(y + (k >> 1)), Vec2(0.5f, 0.5f));
        float t;
        Vec2 uv;
        hits += sphere.intersect(r, t, uv);
      }
      if (hits == 4) {
        for (int c = 0; c < 3; ++c) inside.push_back(pixel_mean(film, x, y, c));
      } else if (hits == 0) {
        ++outside;
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(pixel_mean(film, x, y, c), 1.0, 1e-6) << x << "," << y;
      }
    }
  ASSERT_GT(inside.size(), 300u);
  ASSERT_GT(outside, 300);
  auto [m, se] = mean_se(inside);
  EXPECT_NEAR(m, 0.8, 5 * se) << "standard error " << se;
  EXPECT_LT(se, 0.01);  // the test has the power to see a 5% error
}

// A white base under a smooth coating, with a layer that absorbs nothing (materials/coated.h),
// reflects all the light: a white furnace where the BRDF itself is estimated by random walks,
// its light samples weighed by MIS against its walks with the densities the material gives them.
TEST(Furnace, CoatedWhiteFurnaceSphere) {
  std::string json = R"({
    "render": {"resolution": [32, 32], "spp": 64, "max_depth": 50, "seed": 4},
    "camera": {"fov": 30, "look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "coated", "albedo": 1, "thickness": 1e-7, "max_depth": 255}],
    "shapes": [{"type": "sphere", "radius": 1.2, "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Film film = render_json(json);
  std::vector<double> centre;
  for (int y = 12; y < 20; ++y)
    for (int x = 12; x < 20; ++x) centre.push_back(pixel_mean(film, x, y, 1));
  auto [m, se] = mean_se(centre);
  EXPECT_NEAR(m, 1.0, 5 * se) << "standard error " << se;
  EXPECT_LT(se, 0.01);
}

// Inside a closed sphere of albedo a emitting Le, radiance is Le / (1 - a) = 1 for a = Le = 0.5:
// this exercises every bounce and Russian roulette's compensation.
TEST(Furnace, InteriorFurnace) {
  std::string json = R"({
    "render": {"resolution": [24, 24], "spp": 64, "max_depth": 200, "seed": 2},
    "camera": {"fov": 90, "look_at": {"eye": [0.1, 0.2, 0], "target": [1, 0.3, 0.2]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
    "shapes": [{"type": "sphere", "radius": 1, "material": "m",
                "emission": {"radiance": 0.5, "two_sided": true}}]
  })";
  Film film = render_json(json);
  std::vector<double> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.push_back(pixel_mean(film, x, y, 1));
  auto [m, se] = mean_se(v);
  EXPECT_NEAR(m, 1.0, 5 * se) << "standard error " << se;
  EXPECT_LT(se, 0.01);
  // Every pixel has the same expectation: no pixel is more than 6 standard deviations off.
  double sd = se * std::sqrt(double(v.size()));
  for (double x : v) EXPECT_NEAR(x, 1.0, 6 * sd);
}

// The same interior furnace with the emitter's normals facing inward instead of two-sided.
TEST(Furnace, InteriorFurnaceFlippedNormals) {
  std::string json = R"({
    "render": {"resolution": [16, 16], "spp": 64, "max_depth": 200, "seed": 3, "rr_depth": 2, "rr_probability": 0.3},
    "camera": {"fov": 60, "look_at": {"eye": [0, 0, 0], "target": [0, 0, 1]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
    "shapes": [{"type": "sphere", "radius": 2, "material": "m", "flip_normals": true,
                "emission": {"radiance": 0.5}}]
  })";
  Film film = render_json(json);
  std::vector<double> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.push_back(pixel_mean(film, x, y, 0));
  auto [m, se] = mean_se(v);
  EXPECT_NEAR(m, 1.0, 5 * se) << "standard error " << se;
  EXPECT_LT(se, 0.02);
}

// A Lambertian plane under a point light: L = rho/pi * I cos(theta) / r^2, exactly, at every
// point. The pixel value is the mean of that function over the pixel's area, computed here on a
// fine grid; its only noise is the jitter of the camera rays within the pixel.
TEST(DirectLighting, PointLitPlaneMatchesPixelByPixel) {
  const float rho = 0.6f, I = 5.0f;
  const Vec3 lp(0.3f, 1.5f, -0.2f);
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [32, 24], "spp": 16, "max_depth": 1, "seed": 4}},
    "camera": {{"fov": 50, "look_at": {{"eye": [0, 2, 3], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": {}}}],
    "shapes": [{{"type": "quad", "corner": [-20, 0, 20], "edge_u": [40, 0, 0], "edge_v": [0, 0, -40], "material": "m"}}],
    "lights": [{{"type": "point", "position": [{}, {}, {}], "intensity": {}}}]
  }})", rho, lp.x, lp.y, lp.z, I);
  Scene scene;
  Film film = render_json(json, 0, &scene);
  auto radiance = [&](float fx, float fy) {
    Ray r = scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f));
    if (r.d.y >= 0) return 0.0;
    float t = -r.o.y / r.d.y;
    Vec3 p = r.at(t);
    if (std::fabs(p.x) > 20 || std::fabs(p.z) > 20) return 0.0;
    Vec3 d = lp - p;
    double r2 = dot(d, d), cos_t = d.y / std::sqrt(r2);
    return double(rho) / M_PI * I * cos_t / r2;
  };
  const int spp = scene.settings.spp;
  int checked = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      auto [mean, mean2] = test::pixel_moments(radiance, x, y);
      double sd = std::sqrt(std::max(0.0, mean2 - mean * mean));
      double tol = 5 * sd / std::sqrt(double(spp)) + 2e-5 * mean + 1e-6;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(pixel_mean(film, x, y, c), mean, tol) << "pixel " << x << "," << y;
      ++checked;
    }
  EXPECT_EQ(checked, 32 * 24);
}

// Directly below the centre of a disc light of radius R at height h, a Lambertian plane
// reflects L = rho * Le * sin^2(theta) with sin^2(theta) = R^2 / (R^2 + h^2). The camera's
// field of view is so narrow that the pixels see the plane within 4e-3 of the centre, where
// the irradiance differs from its central value by less than 10^-5.
TEST(DirectLighting, DiscLitPlaneCentre) {
  const float rho = 0.7f, Le = 3.0f, R = 0.5f, h = 1.0f;
  // One shadow ray a vertex, and twelve, whose contributions average to the same value.
  for (int light_samples : {1, 12}) {
    SCOPED_TRACE(fmt::format("light_samples {}", light_samples));
    std::string json = fmt::format(R"({{
      "render": {{"resolution": [8, 8], "spp": 2048, "max_depth": 1, "seed": 5, "light_samples": {}}},
      "camera": {{"fov": 0.02, "look_at": {{"eye": [0, 0.5, 3], "target": [0, 0, 0]}}}},
      "materials": [{{"name": "m", "type": "lambertian", "albedo": {}}}],
      "shapes": [
        {{"type": "quad", "corner": [-5, 0, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10], "material": "m"}},
        {{"type": "disc", "center": [0, {}, 0], "normal": [0, -1, 0], "radius": {}, "emission": {{"radiance": {}}}}}
      ]
    }})", light_samples, rho, h, R, Le);
    Film film = render_json(json);
    std::vector<double> v;
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) v.push_back(pixel_mean(film, x, y, 0));
    auto [m, se] = mean_se(v);
    double expected = rho * Le * R * R / (R * R + h * h);
    EXPECT_NEAR(m, expected, 5 * se) << "standard error " << se;
    EXPECT_LT(se, 2e-3 * expected);
  }
}

// Only light reflected by at least one surface: with max_depth 0 the plane is black, and the
// emitter alone is seen.
TEST(DirectLighting, MaxDepthZeroSeesOnlyEmitters) {
  std::string json = R"({
    "render": {"resolution": [8, 8], "spp": 4, "max_depth": 0},
    "camera": {"fov": 20, "look_at": {"eye": [0, 2, 3], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
    "shapes": [{"type": "quad", "corner": [-5, 0, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10], "material": "m"}],
    "lights": [{"type": "point", "position": [0, 1, 0], "intensity": 10}]
  })";
  Film film = render_json(json);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) EXPECT_EQ(pixel_mean(film, x, y, 0), 0.0);
}

}  // namespace
}  // namespace tray

namespace tray {
namespace {

// The interior furnace with every sampler: the radiance is 1 everywhere whatever the sampler.
TEST(Furnace, InteriorFurnaceEverySampler) {
  for (const char* s : {"independent", "stratified", "lhs", "sobol"}) {
    std::string json = fmt::format(R"({{
      "render": {{"resolution": [16, 16], "spp": 16, "max_depth": 200, "seed": 5, "sampler": "{}"}},
      "camera": {{"fov": 80, "look_at": {{"eye": [0.2, 0, 0], "target": [1, 0.3, 0.2]}}}},
      "materials": [{{"name": "m", "type": "lambertian", "albedo": 0.5}}],
      "shapes": [{{"type": "sphere", "radius": 1, "material": "m", "emission": {{"radiance": 0.5, "two_sided": true}}}}]
    }})", s);
    Film film = test::render_json(json);
    std::vector<double> v;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) v.push_back(test::pixel_mean(film, x, y, 0));
    auto [m, se] = test::mean_se(v);
    EXPECT_NEAR(m, 1.0, 5 * se + 1e-6) << s << ": standard error " << se;
  }
}

}  // namespace
}  // namespace tray
