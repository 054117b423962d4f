// Normal and bump maps in a render. A normal map: the point-lit plane of DirectLighting.PointLitPlaneMatchesPixelByPixel
// with a constant normal map that tilts the shading normal by 25 degrees toward +x (the
// quad's dp/du). Each pixel is the mean over its area of rho/pi I |ns.wi| / r^2, zero where
// the eye and the light are on different sides of the tilted normal (tray's Lambertian
// reflects on both sides).
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "io/image_io.h"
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
  const int spp = scene.settings.spp;
  double changed = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      auto [mean, mean2] = test::pixel_moments(radiance, x, y);
      double sd = std::sqrt(std::max(0.0, mean2 - mean * mean));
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

// A bump map that rises linearly along u tilts the normal as a constant normal map does: a 2x1
// image of heights 0 and 1 is a ramp of slope 2 per unit of u between its texel centres
// (u in [0.25, 0.75]); on a quad whose dp/du is (4, 0, 0) and dp/dv (0, 0, -4), heights times
// k = 1 give the normal (-k, 2, 0) / sqrt(k^2 + 4). The two renders then trace the same paths
// but for rounding, and agree to well within their noise.
TEST(BumpMap, ARampRendersAsTheEquivalentNormalMap) {
  auto dir = test::temp_dir("bump");
  Image ramp;
  ramp.width = 2, ramp.height = 1;
  ramp.rgb = {0, 0, 0, 1, 1, 1};
  write_image((dir / "ramp.png").string(), ramp);
  const double k = 1, l = std::sqrt(k * k + 4);
  const Rgb texel(float(0.5 - 0.5 * k / l), 0.5f, float(0.5 + 0.5 * 2 / l));  // local (-k, 0, 2) / l
  auto scene = [&](const std::string& map) {
    return fmt::format(R"({{
      "render": {{"resolution": [40, 30], "spp": 8, "max_depth": 2, "seed": 9}},
      "camera": {{"fov": 40, "look_at": {{"eye": [0, 2.5, 3], "target": [0, 0, 0]}}}},
      "materials": [{{"name": "m", "type": "lambertian", "albedo": 0.7, {}}}],
      "shapes": [{{"type": "quad", "corner": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4], "material": "m"}}],
      "lights": [{{"type": "point", "position": [-1, 2, 0.5], "intensity": 6}}, {{"type": "infinite", "radiance": 0.2}}]
    }})", map);
  };
  Scene bumped_scene;
  Film bumped = render_json(scene(fmt::format(R"("bump_map": {{"type": "image", "file": "{}"}}, "bump_scale": {})", (dir / "ramp.png").string(), k)), 0, &bumped_scene);
  Film mapped = render_json(scene(fmt::format(R"("normal_map": {{"type": "constant", "value": [{}, {}, {}]}})", texel.r, texel.g, texel.b)));
  Film flat = render_json(scene(R"("opacity": 1)"));
  int compared = 0;
  double moved = 0;
  for (int y = 0; y < bumped.height(); ++y)
    for (int x = 0; x < bumped.width(); ++x) {
      bool inside = true;
      for (int c = 0; c < 4; ++c) {
        Ray r = bumped_scene.camera.generate_ray(float(x + (c & 1)), float(y + (c >> 1)), Vec2(0.5f, 0.5f));
        Vec3 p = r.at(-r.o.y / r.d.y);
        inside = inside && r.d.y < 0 && std::fabs(p.x) < 0.9f && std::fabs(p.z) < 1.9f;
      }
      if (!inside) continue;
      ++compared;
      const double b = pixel_mean(bumped, x, y, 0), m = pixel_mean(mapped, x, y, 0);
      EXPECT_NEAR(b, m, 1e-3 * m + 1e-6) << "pixel " << x << "," << y;
      moved = std::max(moved, std::fabs(b - pixel_mean(flat, x, y, 0)) / pixel_mean(flat, x, y, 0));
    }
  EXPECT_GT(compared, 100);
  EXPECT_GT(moved, 0.1) << "the bump must change the image";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
