// The volumetric path tracer against closed forms: Beer-Lambert through an absorbing ball, and
// furnaces of purely scattering media, which must be invisible in a uniform environment. Each
// judged with a tolerance from the estimator's own standard error.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "integrators/volpath.h"
#include "io/scene_json.h"
#include "integrators/media_checks.h"
#include "test_util.h"

namespace tray {
namespace {

using test::mean_se;
using test::pixel_mean;
using test::render_json;
using test::chord;
using test::expect_film_matches;
using test::expect_same_bits_on_one_and_two_threads;

// A camera looks through a ball of absorbing medium at a uniform environment of radiance 1:
// each pixel is the mean of exp(-sigma_a l) over its rays' chords l. The ball's boundary is
// `material`: an interface, or glass of index 1, which refracts nothing and reflects nothing
// (so that the medium is entered and left through the BSDF's transmission).
// With `instanced`, the ball is an object placed twice (once out of view), so that the media
// of an instance's shapes are found through the instance.
void expect_beer_lambert(const std::string& material, uint64_t seed, bool instanced = false) {
  const double sigma[3] = {0.2, 0.5, 1.0};
  const std::string ball = R"({"type": "sphere", "radius": 1, "material": "boundary", "interior": "ink"})";
  const std::string shapes =
      instanced ? R"({"type": "instance", "object": "ball"}, {"type": "instance", "object": "ball", "transform": {"translate": [50, 0, 0]}})"
                : ball;
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [24, 24], "spp": 64, "seed": {}}},
    "media": [{{"name": "ink", "sigma_a": [0.2, 0.5, 1.0]}}],
    "camera": {{"fov": 14, "look_at": {{"eye": [0, 0, 6], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "boundary", {}}}],
    "objects": [{{"name": "ball", "shapes": [{}]}}],
    "shapes": [{}],
    "lights": [{{"type": "infinite", "radiance": 1}}]
  }})",
                                 seed, material, ball, shapes);
  Scene scene;
  Film film = render_json(json, 0, &scene);
  ASSERT_TRUE(scene.volumetric);
  expect_film_matches(
      film,
      [&](int x, int y, int c) {
        return test::pixel_moments(
                   [&](float fx, float fy) {
                     return std::exp(-sigma[c] * chord(scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f)), Vec3(0.0f), 1.0));
                   },
                   x, y)
            .mean;
      },
      0.01);
}

TEST(Volpath, AbsorbingBallFollowsBeerLambert) { expect_beer_lambert(R"("type": "interface")", 4); }
TEST(Volpath, AbsorbingBallInIndexMatchedGlassFollowsBeerLambert) {
  expect_beer_lambert(R"("type": "dielectric", "eta": 1)", 9);
}
TEST(Volpath, AbsorbingInstancedBallFollowsBeerLambert) { expect_beer_lambert(R"("type": "interface")", 10, true); }

// A ball of medium that scatters and absorbs nothing, in a uniform environment of radiance 1,
// is invisible: every pixel is 1. This runs through scattering events, the phase function's
// sampling, shadow rays leaving the medium through its boundary, their MIS against phase
// sampling, the chromatic distance sampling and Russian roulette. `camera_inside` puts the
// camera at the ball's centre, in the medium. The environment is an infinite light, or, with
// `area_light`, a closed sphere around everything that emits 1 inward and reflects nothing
// (so that emission found after a scattering event is weighted by the area light's density).
void expect_invisible_scattering_ball(bool camera_inside, bool area_light, const char* light_selection, uint64_t seed) {
  const std::string eye = camera_inside ? "[0, 0, 0]" : "[0, 0, 4]";
  const std::string environment =
      area_light ? R"("shapes": [{"type": "sphere", "radius": 1, "material": "boundary", "interior": "cloud"},
                                 {"type": "sphere", "radius": 6, "emission": {"radiance": 1, "two_sided": true}}])"
                 : R"("shapes": [{"type": "sphere", "radius": 1, "material": "boundary", "interior": "cloud"}],
                      "lights": [{"type": "infinite", "radiance": 1}])";
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [32, 32], "spp": 128, "max_depth": 1000, "seed": {}, "light_selection": "{}"}},
    "media": [{{"name": "cloud", "sigma_s": [0.5, 1.0, 2.0], "g": 0.6}}],
    "camera": {{"fov": 40, {} "look_at": {{"eye": {}, "target": [0.1, 0.2, -1]}}}},
    "materials": [{{"name": "boundary", "type": "interface"}}],
    {}
  }})",
                                 seed, light_selection, camera_inside ? R"("medium": "cloud",)" : "", eye, environment);
  expect_film_matches(render_json(json), [](int, int, int) { return 1.0; }, 0.004);  // the power to see a 2% error
}

TEST(Volpath, ScatteringBallInAFurnaceIsInvisible) { expect_invisible_scattering_ball(false, false, "bvh", 5); }
TEST(Volpath, ScatteringBallSeenFromInsideIsInvisible) { expect_invisible_scattering_ball(true, false, "all", 6); }
TEST(Volpath, ScatteringBallInsideAnEmittingSphereIsInvisible) { expect_invisible_scattering_ball(false, true, "bvh", 11); }

// Subsurface scattering as tray traces it: a glass ball (index 1.33, so that light reflects off
// and inside its boundary, also totally) full of a coloured medium that scatters and absorbs
// nothing, in a uniform environment of radiance 1: no light is lost, every pixel is 1. Light
// leaves such a ball after up to hundreds of scattering events; Russian roulette leaves walks
// that carry all their light alone (with the fixed survival probability of surfaces, the few
// long walks get weights (1 - q)^-n, and the standard error here is three times the bound).
TEST(Volpath, ScatteringBallInGlassIsInvisibleInAFurnace) {
  std::string json = R"({
    "render": {"resolution": [24, 24], "spp": 256, "max_depth": 1024, "seed": 15},
    "media": [{"name": "milk", "sigma_s": [2, 4, 8], "g": 0.3}],
    "camera": {"fov": 40, "look_at": {"eye": [0, 0, 4], "target": [0.1, 0.2, -1]}},
    "materials": [{"name": "glass", "type": "dielectric", "eta": 1.33}],
    "shapes": [{"type": "sphere", "radius": 1, "material": "glass", "interior": "milk"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  expect_film_matches(render_json(json), [](int, int, int) { return 1.0; }, 0.004);  // the power to see a 2% error
}

// An interface around a scene changes no expectation: the same scene without it (traced by
// path_li) and with it (by volpath_li) agree pixel by pixel within their noise.
TEST(Volpath, AnInterfaceWithoutMediaChangesNothing) {
  auto scene_json = [](bool boundary) {
    return fmt::format(R"({{
      "render": {{"resolution": [24, 24], "spp": 32, "max_depth": 8, "seed": 7}},
      "camera": {{"fov": 50, "look_at": {{"eye": [0, 1, 4], "target": [0, 0.5, 0]}}}},
      "materials": [{{"name": "white", "type": "lambertian", "albedo": 0.7}},
                    {{"name": "glossy", "type": "conductor", "metal": "Au", "roughness": 0.3}},
                    {{"name": "boundary", "type": "interface"}}],
      "shapes": [{{"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "white"}},
                 {{"type": "sphere", "center": [-0.6, 0.5, 0], "radius": 0.5, "material": "glossy"}},
                 {{"type": "sphere", "center": [0.6, 0.5, 0], "radius": 0.5, "material": "white"}},
                 {{"type": "quad", "corner": [-0.5, 2.5, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "material": "white",
                   "emission": {{"radiance": 8}}}}{}],
      "lights": [{{"type": "infinite", "radiance": 0.3}}]
    }})",
                       boundary ? R"(, {"type": "sphere", "center": [0, 0.8, 0], "radius": 1.6, "material": "boundary"})" : "");
  };
  Scene plain, bounded;
  Film a = render_json(scene_json(false), 0, &plain);
  Film b = render_json(scene_json(true), 0, &bounded);
  ASSERT_FALSE(plain.volumetric);
  ASSERT_TRUE(bounded.volumetric);
  expect_film_matches(b, [&](int x, int y, int c) { return pixel_mean(a, x, y, c); }, 0.02);
}

// The depth account is the distance from the camera, across the interfaces the camera ray
// passes: the centre ray meets the boundary sphere, then the white ball's top at y = 1.
TEST(Volpath, DepthCountsFromTheCameraAcrossInterfaces) {
  const std::string json = R"({
    "render": {"resolution": [9, 9], "spp": 1},
    "camera": {"fov": 10, "look_at": {"eye": [0.6, 4, 0], "target": [0.6, 0, 0], "up": [0, 0, 1]}},
    "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7}, {"name": "boundary", "type": "interface"}],
    "shapes": [{"type": "sphere", "center": [0.6, 0.5, 0], "radius": 0.5, "material": "white"},
               {"type": "sphere", "center": [0.6, 0.8, 0], "radius": 1.6, "material": "boundary"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Scene scene = parse_scene_json(json, "depth.json");
  scene.prepare();
  ASSERT_TRUE(scene.volumetric);
  const PathAovs aov = test::camera_ray_aovs(json, 4.5f, 4.5f, volpath_li<IndependentSampler>);
  EXPECT_NEAR(aov.depth, 3.0f, 1e-4f);
}

// The single scattering toward the camera of a point light's light in an unbounded medium,
// along the ray r (max_depth 1): the integral of e^(-sigma_t t) sigma_s p(cos) I / r^2
// e^(-sigma_t r), which the substitution of equiangular sampling, t = delta + D tan(theta),
// turns into (I / D) times a smooth integral over theta, here by Simpson's rule.
double single_scattering(const Ray& r, Vec3 light, double intensity, double sigma_a, double sigma_s, double g) {
  const double dl = std::sqrt(double(dot(r.d, r.d)));
  const double dx = r.d.x / dl, dy = r.d.y / dl, dz = r.d.z / dl;
  const double cx = light.x - r.o.x, cy = light.y - r.o.y, cz = light.z - r.o.z;
  const double delta = cx * dx + cy * dy + cz * dz;
  const double px = cx - delta * dx, py = cy - delta * dy, pz = cz - delta * dz;
  const double dist = std::sqrt(px * px + py * py + pz * pz);
  const double a = std::atan2(-delta, dist), b = 0.5 * 3.14159265358979323846;
  const double st = sigma_a + sigma_s;
  auto f = [&](double theta) {
    const double t = delta + dist * std::tan(theta), rr = dist / std::cos(theta);
    // The cosine between the ray's direction and the direction from the point to the light.
    const double wx = cx - t * dx, wy = cy - t * dy, wz = cz - t * dz;
    const double mu = (wx * dx + wy * dy + wz * dz) / rr;
    const double hg = (1 - g * g) / (4 * 3.14159265358979323846 * std::pow(1 + g * g - 2 * g * mu, 1.5));
    return std::exp(-st * (t + rr)) * sigma_s * hg;
  };
  const int n = 400;  // even
  double sum = f(a) + f(b - 1e-9);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(a + (b - a) * i / n);
  return intensity / dist * sum * (b - a) / (3 * n);
}

// Single scattering of a point light's light in an unbounded coloured medium around the camera
// against the integral along each ray. The light lies outside the view; its glow does not.
TEST(Volpath, PointLightInFogMatchesTheSingleScatteringIntegral) {
  const double sigma_a = 0.05, sigma_s[3] = {0.1, 0.2, 0.3}, g = 0.4, intensity = 2;
  const Vec3 light(2, 0.3f, 3);
  std::string json = R"({
    "render": {"resolution": [24, 24], "spp": 64, "max_depth": 1, "seed": 12},
    "media": [{"name": "fog", "sigma_a": 0.05, "sigma_s": [0.1, 0.2, 0.3], "g": 0.4}],
    "camera": {"fov": 30, "medium": "fog", "look_at": {"eye": [0, 0, 0], "target": [0, 0, 1]}},
    "lights": [{"type": "point", "position": [2, 0.3, 3], "intensity": 2}]
  })";
  Scene scene;
  Film film = render_json(json, 0, &scene);
  // Equiangular sampling's standard error here is 0.02 % of the mean; distance sampling
  // followed by light sampling, unbiased too, gives 0.24 %.
  expect_film_matches(
      film,
      [&](int x, int y, int c) {
        return test::pixel_moments(
                   [&](float fx, float fy) {
                     return single_scattering(scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f)), light, intensity, sigma_a, sigma_s[c], g);
                   },
                   x, y, 4)
            .mean;
      },
      0.001);
}

// Two point lights of very different power: equiangular sampling picks one by power (a spot
// light's over its cone) and weights it by that probability; the image is the sum of the two
// lights' single scattering.
TEST(Volpath, PointLightsInFogArePickedByPower) {
  const double sigma_a = 0.05, sigma_s = 0.2, g = 0.3;
  const Vec3 bright(2, 0.3f, 3), dim(-1.5f, -0.4f, 2);
  std::string json = R"({
    "render": {"resolution": [24, 24], "spp": 64, "max_depth": 1, "seed": 16},
    "media": [{"name": "fog", "sigma_a": 0.05, "sigma_s": 0.2, "g": 0.3}],
    "camera": {"fov": 30, "medium": "fog", "look_at": {"eye": [0, 0, 0], "target": [0, 0, 1]}},
    "lights": [{"type": "point", "position": [2, 0.3, 3], "intensity": 4},
               {"type": "point", "position": [-1.5, -0.4, 2], "intensity": 0.05}]
  })";
  Scene scene;
  Film film = render_json(json, 0, &scene);
  ASSERT_EQ(scene.positional_power.size(), 2u);
  EXPECT_NEAR(scene.positional_power.cell_pdf(0) / scene.positional_power.cell_pdf(1), 80.0, 1e-3);
  expect_film_matches(
      film,
      [&](int x, int y, int) {
        return test::pixel_moments(
                   [&](float fx, float fy) {
                     const Ray r = scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f));
                     return single_scattering(r, bright, 4, sigma_a, sigma_s, g) + single_scattering(r, dim, 0.05, sigma_a, sigma_s, g);
                   },
                   x, y, 4)
            .mean;
      },
      0.001);
}

// An emitting, absorbing ball in the dark: each pixel is the mean of Le (1 - exp(-sigma_a l))
// over its rays' chords l, which the closed form along each segment gives without noise but
// the pixel's jitter.
TEST(Volpath, EmittingBallGlowsByItsChords) {
  const double sigma[3] = {0.2, 0.5, 1.0}, le[3] = {3, 2, 1};
  std::string json = R"({
    "render": {"resolution": [16, 16], "spp": 16, "seed": 13},
    "media": [{"name": "glow", "sigma_a": [0.2, 0.5, 1.0], "emission": [3, 2, 1]}],
    "camera": {"fov": 14, "look_at": {"eye": [0, 0, 6], "target": [0, 0, 0]}},
    "materials": [{"name": "boundary", "type": "interface"}],
    "shapes": [{"type": "sphere", "radius": 1, "material": "boundary", "interior": "glow"}]
  })";
  Scene scene;
  Film film = render_json(json, 0, &scene);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) {
        auto m = test::pixel_moments(
            [&](float fx, float fy) {
              return le[c] * (1 - std::exp(-sigma[c] * chord(scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f)), Vec3(0.0f), 1.0)));
            },
            x, y);
        // The jitter's own spread over 16 samples, and float rounding.
        const double sd = std::sqrt(std::max(0.0, m.mean2 - m.mean * m.mean) / 16);
        EXPECT_NEAR(pixel_mean(film, x, y, c), m.mean, 6 * sd + 1e-4 * le[c]) << x << "," << y << " channel " << c;
      }
}

// Inside an unbounded medium that emits Le, absorbs and scatters, radiance is Le everywhere:
// the emission sigma_a Le balances the absorption sigma_a L. Scattering carries the light
// through many segments, each adding its emission, weighted by the hero channel's densities.
TEST(Volpath, InsideAnEmittingMediumRadianceIsItsEmission) {
  std::string json = R"({
    "render": {"resolution": [16, 16], "spp": 64, "max_depth": 1000, "seed": 14},
    "media": [{"name": "glow", "sigma_a": 0.5, "sigma_s": [0.2, 0.5, 1.0], "g": 0.3, "emission": [1, 2, 3]}],
    "camera": {"fov": 60, "medium": "glow", "look_at": {"eye": [0, 0, 0], "target": [0, 0, 1]}}
  })";
  expect_film_matches(render_json(json), [](int, int, int c) { return c + 1.0; }, 0.002);  // the power to see a 1% error
}

// A scene with media renders the same bits on one thread and on two.
TEST(Volpath, SameBitsForAnyThreadCount) {
  std::string json = R"({
    "render": {"resolution": [20, 16], "spp": 8, "max_depth": 20, "seed": 8},
    "media": [{"name": "fog", "sigma_a": [0.02, 0.03, 0.05], "sigma_s": 0.1, "g": -0.2},
              {"name": "ink", "sigma_a": [0.5, 1.5, 3], "sigma_s": [0.2, 0.1, 0]}],
    "camera": {"fov": 40, "medium": "fog", "look_at": {"eye": [0, 1, 6], "target": [0, 0.5, 0]}},
    "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7},
                  {"name": "glass", "type": "dielectric", "eta": 1.5}],
    "shapes": [{"type": "quad", "corner": [-5, 0, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10], "material": "white", "exterior": "fog"},
               {"type": "sphere", "center": [1.2, 1, 0], "radius": 0.9, "material": "glass", "interior": "ink", "exterior": "fog"}],
    "lights": [{"type": "point", "position": [0, 4, 2], "intensity": 30}]
  })";
  expect_same_bits_on_one_and_two_threads(json);
}

TEST(Volpath, SceneErrorsNameTheField) {
  auto error = [](const std::string& media, const std::string& extra) {
    std::string json = fmt::format(R"({{
      "media": [{}],
      "camera": {{"look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
      "materials": [{{"name": "b", "type": "interface"}}],
      "shapes": [{{"type": "sphere", "material": "b"{}}}]
    }})",
                                   media, extra);
    return test::input_error_of([&] { parse_scene_json(json, "m.json"); });
  };
  EXPECT_EQ(error(R"({"name": "fog", "sigma_s": 1})", ""), "");
  EXPECT_NE(error(R"({"name": "fog", "sigma_s": 1})", R"(, "interior": "smoke")").find("shapes[0].interior: no medium named \"smoke\""),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "fog", "g": 1})", "").find("media[0].g"), std::string::npos);
  EXPECT_NE(error(R"({"name": "fog", "sigma_a": -1})", "").find("media[0].sigma_a"), std::string::npos);
  EXPECT_NE(error(R"({"name": "fog", "density": 1})", "").find("media[0]"), std::string::npos);
  EXPECT_NE(error(R"({"name": "fog"}, {"name": "fog"})", "").find("media[1].name"), std::string::npos);
  EXPECT_NE(error(R"({"name": "fog"})", R"(, "emission": {"radiance": 1})").find("shapes[0].emission"), std::string::npos);
  EXPECT_NE(error(R"({"name": "fog", "sigma_a": 1, "emission": [1, -1, 1]})", "").find("media[0].emission"), std::string::npos);
}

}  // namespace
}  // namespace tray
