// A normal map in a render: the point-lit plane of DirectLighting.PointLitPlaneMatchesPixelByPixel
// with a constant normal map that tilts the shading normal by 25 degrees toward +x (the
// quad's dp/du). Each pixel is the mean over its area of rho/pi I |ns.wi| / r^2, zero where
// the eye and the light are on different sides of the tilted normal (tray's Lambertian
// reflects on both sides).
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "test_util.h"

namespace tray {
namespace {

using test::pixel_mean;
using test::render_json;

TEST(NormalMap, TiltedPlaneMatchesPixelByPixel) {
  const float rho = 0.6f, I = 5.0f, tilt = 25.0f * float(M_PI) / 180.0f;
  const Vec3 lp(0.3f, 1.5f, -0.2f);
  // The quad's frame: dp/du = +x, normal +y, so the texel's red is the x of the normal and its
  // blue the y.
  const Rgb texel(0.5f + 0.5f * std::sin(tilt), 0.5f, 0.5f + 0.5f * std::cos(tilt));
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [32, 24], "spp": 16, "max_depth": 1, "seed": 4}},
    "camera": {{"fov": 50, "look_at": {{"eye": [0, 2, 3], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": {},
                   "normal_map": {{"type": "constant", "value": [{}, {}, {}]}}}}],
    "shapes": [{{"type": "quad", "corner": [-20, 0, 20], "edge_u": [40, 0, 0], "edge_v": [0, 0, -40], "material": "m"}}],
    "lights": [{{"type": "point", "position": [{}, {}, {}], "intensity": {}}}]
  }})", rho, texel.r, texel.g, texel.b, lp.x, lp.y, lp.z, I);
  Scene scene;
  Film film = render_json(json, 0, &scene);
  const double nx = 2.0 * texel.r - 1, nz = 2.0 * texel.b - 1, nl = std::sqrt(nx * nx + nz * nz);
  const double ns[3] = {nx / nl, nz / nl, 0};  // in world space: (x, y, z)
  auto radiance = [&](float fx, float fy) {
    Ray r = scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f));
    if (r.d.y >= 0) return 0.0;
    Vec3 p = r.at(-r.o.y / r.d.y);
    if (std::fabs(p.x) > 20 || std::fabs(p.z) > 20) return 0.0;
    Vec3 d = lp - p;
    double r2 = dot(d, d), dl = std::sqrt(r2);
    double cos_l = (ns[0] * d.x + ns[1] * d.y + ns[2] * d.z) / dl;
    double cos_e = -(ns[0] * r.d.x + ns[1] * r.d.y + ns[2] * r.d.z);
    // Tray's Lambertian reflects on both sides of its shading normal.
    if (cos_l * cos_e <= 0) return 0.0;
    return double(rho) / M_PI * I * std::fabs(cos_l) / r2;
  };
  const int grid = 12, spp = scene.settings.spp;
  double changed = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      double s = 0, s2 = 0;
      for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
          double v = radiance(x + (i + 0.5f) / grid, y + (j + 0.5f) / grid);
          s += v;
          s2 += v * v;
        }
      double mean = s / (grid * grid), sd = std::sqrt(std::max(0.0, s2 / (grid * grid) - mean * mean));
      double tol = 5 * sd / std::sqrt(double(spp)) + 2e-5 * mean + 1e-6;
      EXPECT_NEAR(pixel_mean(film, x, y, 1), mean, tol) << "pixel " << x << "," << y;
      // How far the tilt moves the image from the untilted plane's (cos from the y axis).
      Ray r = scene.camera.generate_ray(x + 0.5f, y + 0.5f, Vec2(0.5f, 0.5f));
      if (r.d.y < 0) {
        Vec3 p = r.at(-r.o.y / r.d.y), d = lp - p;
        double flat = double(rho) / M_PI * I * (d.y / length(d)) / dot(d, d);
        changed = std::max(changed, std::fabs(flat - mean) / flat);
      }
    }
  EXPECT_GT(changed, 0.2) << "the tilt must make a difference the test can see";
}

}  // namespace
}  // namespace tray
