// Next-event estimation with one light picked per shadow ray by the light BVH, against the
// closed form: a Lambertian plane under many point lights reflects rho / pi * sum_k I_k cos_k /
// r_k^2 at each point. The tolerance per pixel comes from the estimator's own variance: a
// sample at point x is c_k(x) / P_k(x) for the light k picked with probability P_k(x), so its
// second moment is sum_k c_k^2 / P_k, averaged over the pixel.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "core/rng.h"
#include "test_util.h"

namespace tray {
namespace {

TEST(LightSelection, PlaneUnderManyPointLightsMatchesPixelByPixel) {
  const float rho = 0.6f;
  Pcg32 rng(12, 4);
  std::vector<Vec3> pos;
  std::vector<float> intensity;
  std::string lights;
  for (int k = 0; k < 16; ++k) {
    pos.push_back(Vec3(8 * rng.next_float() - 4, 0.3f + 2 * rng.next_float(), 8 * rng.next_float() - 4));
    intensity.push_back(0.2f + 3 * rng.next_float());
    lights += fmt::format(R"({}{{"type": "point", "position": [{}, {}, {}], "intensity": {}}})", k ? ", " : "", pos[k].x,
                          pos[k].y, pos[k].z, intensity[k]);
  }
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [32, 24], "spp": 64, "max_depth": 1, "seed": 6, "light_selection": "bvh"}},
    "camera": {{"fov": 60, "look_at": {{"eye": [0, 4, 5], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": {}}}],
    "shapes": [{{"type": "quad", "corner": [-20, 0, 20], "edge_u": [40, 0, 0], "edge_v": [0, 0, -40], "material": "m"}}],
    "lights": [{}]
  }})", rho, lights);
  Scene scene;
  Film film = test::render_json(json, 0, &scene);
  const Vec3 n(0, 1, 0);
  // Each light's share at the plane's point seen through film position (fx, fy), and its
  // selection probability there.
  auto terms = [&](float fx, float fy, auto&& use) {
    Ray r = scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f));
    if (r.d.y >= 0) return;
    Vec3 p = r.at(-r.o.y / r.d.y);
    if (std::fabs(p.x) > 20 || std::fabs(p.z) > 20) return;
    for (uint32_t k = 0; k < pos.size(); ++k) {
      Vec3 d = pos[k] - p;
      double r2 = dot(d, d), c = double(rho) / M_PI * intensity[k] * (d.y / std::sqrt(r2)) / r2;
      use(c, double(scene.light_sampler.probability(k, -1, p, n)));
    }
  };
  int unpickable = 0;
  auto radiance = [&](float fx, float fy) {
    double s = 0;
    terms(fx, fy, [&](double c, double) { s += c; });
    return s;
  };
  auto second_moment = [&](float fx, float fy) {
    double s = 0;
    terms(fx, fy, [&](double c, double P) {
      if (P > 0) s += c * c / P;
      else if (c > 0) ++unpickable;
    });
    return s;
  };
  const double spp = scene.settings.spp;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const double mean = test::pixel_moments(radiance, x, y).mean;
      const double m2 = test::pixel_moments(second_moment, x, y).mean;
      const double sd = std::sqrt(std::max(0.0, m2 - mean * mean));
      const double tol = 5 * sd / std::sqrt(spp) + 2e-5 * mean + 1e-6;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(test::pixel_mean(film, x, y, c), mean, tol) << "pixel " << x << "," << y;
    }
  EXPECT_EQ(unpickable, 0) << "lights that reach the plane must have some probability";
}

}  // namespace
}  // namespace tray
