// Cut-outs in the path tracer: a surface of opacity a stops camera rays and shadow rays with
// probability a, so what lies behind it arrives weighted by 1 - a (judged against the
// closed-form values with tolerances from the Bernoulli variance of each sample).
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "core/error.h"
#include "test_util.h"

namespace tray {
namespace {

using test::pixel_mean;
using test::render_json;

// An emitter of radiance 1 seen through a black quad of opacity 0.3: each camera sample sees 1
// with probability 0.7, else 0.
TEST(CutOut, CameraRaysPassWithTheComplementOfTheOpacity) {
  const double a = 0.3;
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [64, 64], "spp": 64, "max_depth": 3, "seed": 7}},
    "camera": {{"fov": 30, "look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "veil", "type": "lambertian", "albedo": 0, "opacity": {}}}],
    "shapes": [{{"type": "quad", "corner": [-4, -4, 1], "edge_u": [8, 0, 0], "edge_v": [0, 8, 0], "material": "veil"}},
               {{"type": "quad", "corner": [-9, -9, 0], "edge_u": [18, 0, 0], "edge_v": [0, 18, 0], "emission": {{"radiance": 1}}}}]
  }})", a);
  Film film = render_json(json);
  double sum = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) sum += pixel_mean(film, x, y, 1);
  const double n = double(film.width()) * film.height(), samples = n * 64;
  const double se = std::sqrt(a * (1 - a) / samples);
  EXPECT_NEAR(sum / n, 1 - a, 5 * se) << "standard error " << se;
  EXPECT_LT(se, 0.001);  // the power to see an opacity 2 % off
}

// The point-lit plane of DirectLighting.PointLitPlaneMatchesPixelByPixel under a black veil of
// opacity 0.4 between the plane and the light (the camera is below the veil): every pixel is 0.6
// of its unveiled value. A sample is v B with B ~ Bernoulli(0.6), so its variance is
// 0.6 E[v^2] - 0.36 E[v]^2 over the pixel's area.
TEST(CutOut, ShadowRaysPassWithTheComplementOfTheOpacity) {
  const float rho = 0.6f, I = 5.0f, a = 0.4f;
  const Vec3 lp(0.3f, 1.5f, -0.2f);
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [32, 24], "spp": 64, "max_depth": 1, "seed": 4}},
    "camera": {{"fov": 50, "look_at": {{"eye": [0, 0.8, 3], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": {}}},
                  {{"name": "veil", "type": "lambertian", "albedo": 0, "opacity": {}}}],
    "shapes": [{{"type": "quad", "corner": [-20, 0, 20], "edge_u": [40, 0, 0], "edge_v": [0, 0, -40], "material": "m"}},
               {{"type": "quad", "corner": [-20, 1.2, 20], "edge_u": [40, 0, 0], "edge_v": [0, 0, -40], "material": "veil"}}],
    "lights": [{{"type": "point", "position": [{}, {}, {}], "intensity": {}}}]
  }})", rho, a, lp.x, lp.y, lp.z, I);
  Scene scene;
  Film film = render_json(json, 0, &scene);
  auto radiance = [&](float fx, float fy) {
    Ray r = scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f));
    if (r.d.y >= 0) return 0.0;
    Vec3 p = r.at(-r.o.y / r.d.y);
    if (std::fabs(p.x) > 20 || std::fabs(p.z) > 20) return 0.0;
    Vec3 d = lp - p;
    double r2 = dot(d, d), cos_t = d.y / std::sqrt(r2);
    return double(rho) / M_PI * I * cos_t / r2;
  };
  const int spp = scene.settings.spp;
  const double pass = 1 - double(a);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const auto [mean, mean2] = test::pixel_moments(radiance, x, y);
      const double var = std::max(0.0, pass * mean2 - pass * pass * mean * mean);
      const double tol = 5 * std::sqrt(var / spp) + 2e-5 * mean + 1e-6;
      EXPECT_NEAR(pixel_mean(film, x, y, 0), pass * mean, tol) << "pixel " << x << "," << y;
    }
}

// An emitter's material cannot be a cut-out: light sampling would send light from the holes.
TEST(CutOut, EmittersCannotBeCutOuts) {
  std::string json = R"({
    "camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "veil", "type": "lambertian", "opacity": 0.5}],
    "shapes": [{"type": "sphere", "material": "veil", "emission": {"radiance": 1}}]
  })";
  try {
    parse_scene_json(json, "test.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shapes[0].material"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("opacity"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tray
