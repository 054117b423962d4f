// Cut-outs in the path tracer: a surface of opacity a stops camera rays and shadow rays with
// probability a, so what lies behind it arrives weighted by 1 - a (judged against the
// closed-form values with tolerances from the Bernoulli variance of each sample).
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "core/error.h"
#include <algorithm>
#include <fstream>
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

// The irradiance at the origin (normal +y) from a uniform polygon of radiance 1 with these
// corners, by Lambert's formula: half the sum over the edges of the angle each subtends times
// the cosine between the normal and the normal of the edge's plane through the origin.
double polygon_irradiance(const std::vector<Vec3>& corners) {
  double e = 0;
  for (size_t i = 0; i < corners.size(); ++i) {
    const Vec3 a = normalize(corners[i]), b = normalize(corners[(i + 1) % corners.size()]);
    const double angle = std::acos(std::clamp(double(dot(a, b)), -1.0, 1.0));
    e += 0.5 * angle * double(normalize(cross(a, b)).y);
  }
  return std::fabs(e);
}

// The plane of DirectLighting.DiscLitPlaneCentre seen around the point under the emitter's
// centre: the mean of its pixels and their standard error.
test::MeanSe centre_radiance(Scene scene) {
  scene.prepare();
  Film film(scene.settings.width, scene.settings.height);
  RenderOptions opt;
  opt.sample_end = uint64_t(scene.settings.spp);
  render(scene, film, opt);
  std::vector<double> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.push_back(pixel_mean(film, x, y, 0));
  return test::mean_se(v);
}

std::string lit_plane_json(const std::string& material, const std::string& emitter, bool mis) {
  return fmt::format(R"({{
    "render": {{"resolution": [8, 8], "spp": 2048, "max_depth": 1, "seed": 5, "mis": {}}},
    "camera": {{"fov": 0.02, "look_at": {{"eye": [0, 0.5, 3], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": 0.7}}, {}],
    "shapes": [
      {{"type": "quad", "corner": [-5, 0, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10], "material": "m"}},
      {}
    ]
  }})", mis ? "true" : "false", material, emitter);
}

// An emitting cut-out sends its light where it is there: a disc light of opacity 0.4 gives the
// plane below 0.4 of the opaque disc's rho Le sin^2(theta), through light samples alone (MIS
// off: hits of BRDF rays on emitters are not counted) and through both strategies (MIS on,
// where BRDF rays also pass through the disc with probability 0.6).
TEST(CutOut, EmittersSendLightWhereTheyAreThere) {
  const double rho = 0.7, Le = 3, R = 0.5, h = 1, a = 0.4;
  for (bool mis : {false, true}) {
    const std::string json = lit_plane_json(
        R"({"name": "veil", "type": "lambertian", "albedo": 0, "opacity": 0.4})",
        fmt::format(R"({{"type": "disc", "center": [0, {}, 0], "normal": [0, -1, 0], "radius": {}, "material": "veil",
                        "emission": {{"radiance": {}}}}})", h, R, Le),
        mis);
    const auto [m, se] = centre_radiance(parse_scene_json(json, "test.json"));
    const double expected = a * rho * Le * R * R / (R * R + h * h);
    EXPECT_NEAR(m, expected, 5 * se) << "mis " << mis << ": standard error " << se;
    EXPECT_LT(se, 3e-3 * expected);
  }
}

// A textured opacity on a quad light: a checkerboard of one check across (u scaled by 2) is
// transparent on one half of the square and opaque on the other, so the point under the
// square's centre receives half its irradiance, which Lambert's formula gives.
TEST(CutOut, TexturedEmittersSendLightFromTheirOpaqueParts) {
  const double rho = 0.7, Le = 3, s = 0.4, h = 1;
  const std::string json = lit_plane_json(
      R"({"name": "half", "type": "lambertian", "albedo": 0,
          "opacity": {"type": "checkerboard", "colors": [0, 1], "scale": [2, 1]}})",
      fmt::format(R"({{"type": "quad", "corner": [{0}, {1}, {0}], "edge_u": [{2}, 0, 0], "edge_v": [0, 0, {2}], "material": "half",
                      "emission": {{"radiance": {3}}}}})", -s, h, 2 * s, Le),
      true);
  const auto [m, se] = centre_radiance(parse_scene_json(json, "test.json"));
  const float sf = float(s), hf = float(h);
  const double E = polygon_irradiance({Vec3(-sf, hf, -sf), Vec3(sf, hf, -sf), Vec3(sf, hf, sf), Vec3(-sf, hf, sf)});
  const double expected = rho / M_PI * Le * E / 2;
  EXPECT_NEAR(m, expected, 5 * se) << "standard error " << se;
  EXPECT_LT(se, 3e-3 * expected);
}

// The same for an emitting mesh (a mesh light of two triangles) of opacity 0.4.
TEST(CutOut, EmittingMeshesSendLightWhereTheyAreThere) {
  const double rho = 0.7, Le = 3, s = 0.4, h = 1, a = 0.4;
  const auto dir = test::temp_dir("cut-out-mesh-light");
  {
    std::ofstream obj(dir / "square.obj");
    obj << fmt::format("v {0} {1} {0}\nv {2} {1} {0}\nv {2} {1} {2}\nv {0} {1} {2}\nf 1 2 3\nf 1 3 4\n", -s, h, s);
  }
  for (bool mis : {false, true}) {
    const std::string json = lit_plane_json(
        R"({"name": "veil", "type": "lambertian", "albedo": 0, "opacity": 0.4})",
        fmt::format(R"({{"type": "mesh", "file": "square.obj", "material": "veil", "emission": {{"radiance": {}, "two_sided": true}}}})", Le),
        mis);
    Scene scene = parse_scene_json(json, (dir / "scene.json").string());
    ASSERT_EQ(scene.lights.size(), 1u);
    ASSERT_TRUE(std::holds_alternative<MeshLight>(scene.lights[0]));
    {
      // Its power, which weighs its choice among lights, counts the opacity (two-sided: 2 pi).
      Scene prepared = parse_scene_json(json, (dir / "scene.json").string());
      prepared.prepare();
      EXPECT_NEAR(power(prepared.lights[0]), a * Le * 4 * s * s * 2 * M_PI, 1e-5);
    }
    const auto [m, se] = centre_radiance(std::move(scene));
    const float sf = float(s), hf = float(h);
    const double E = polygon_irradiance({Vec3(-sf, hf, -sf), Vec3(sf, hf, -sf), Vec3(sf, hf, sf), Vec3(-sf, hf, sf)});
    const double expected = a * rho / M_PI * Le * E;
    EXPECT_NEAR(m, expected, 5 * se) << "mis " << mis << ": standard error " << se;
    EXPECT_LT(se, 3e-3 * expected);
  }
  std::filesystem::remove_all(dir);
}

// The choice among lights weighs an emitter's mean opacity: of two equal quad lights, the one
// of opacity 0.25 is picked a fifth of the time (power selection); a checkerboard of opacities
// 0 and 0.5 halves a third one's power twice.
TEST(CutOut, LightChoiceWeighsTheOpacity) {
  Scene scene = parse_scene_json(R"({
    "render": {"light_selection": "power"},
    "camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "veil", "type": "lambertian", "albedo": 0, "opacity": 0.25},
                  {"name": "checks", "type": "lambertian", "albedo": 0, "opacity": {"type": "checkerboard", "colors": [0, 0.5]}}],
    "shapes": [{"type": "quad", "corner": [-2, 1, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "emission": {"radiance": 1}},
               {"type": "quad", "corner": [1, 1, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "material": "veil",
                "emission": {"radiance": 1}},
               {"type": "quad", "corner": [4, 1, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "material": "checks",
                "emission": {"radiance": 1}}]
  })", "test.json");
  scene.prepare();
  ASSERT_EQ(scene.lights.size(), 3u);
  EXPECT_NEAR(power(scene.lights[1]) / power(scene.lights[0]), 0.25, 1e-6);
  EXPECT_NEAR(power(scene.lights[2]) / power(scene.lights[0]), 0.25, 1e-6);
  EXPECT_NEAR(scene.light_sampler.probability(1, -1, Vec3(0.0f), Vec3(0, 1, 0)), 0.25 / 1.5, 1e-6);
}

}  // namespace
}  // namespace tray
