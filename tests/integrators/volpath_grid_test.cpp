// The volumetric path tracer in grid media, against integrals of the grid along rays: delta
// tracking of camera rays (Beer-Lambert, emission), ratio tracking of shadow rays (a point
// light's single scattering), and furnaces of heterogeneous, chromatic scattering media, which
// must be invisible in a uniform environment.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "core/rng.h"
#include "integrators/media_checks.h"
#include "io/scene_json.h"
#include "test_util.h"

namespace tray {
namespace {

using test::chord;
using test::expect_film_matches;
using test::expect_same_bits_on_one_and_two_threads;
using test::pixel_mean;
using test::render_json;

// The JSON of a grid of n^3 voxels over the box [lo, hi]^3 with values drawn uniformly from
// [0, top), and with `emission` the same for an emission scale.
std::string grid_json(int n, float lo, float hi, float top, uint64_t seed, bool emission = false) {
  Pcg32 rng(seed, 3);
  auto values = [&] {
    std::string v;
    for (int i = 0; i < n * n * n; ++i) v += fmt::format("{}{}", i ? ", " : "", top * rng.next_float());
    return v;
  };
  std::string j = fmt::format(R"({{"resolution": [{0}, {0}, {0}], "min": [{1}, {1}, {1}], "max": [{2}, {2}, {2}], "density": [{3}])", n, lo, hi,
                              values());
  if (emission) j += fmt::format(R"(, "emission_scale": [{}])", values());
  return j + "}";
}

// The integral of f(t) over [a, b] by the midpoint rule with n steps.
template <typename F>
double midpoint(F f, double a, double b, int n) {
  double sum = 0;
  const double h = (b - a) / n;
  for (int i = 0; i < n; ++i) sum += f(a + (i + 0.5) * h);
  return sum * h;
}

// Where the ray r (unit direction) is inside the ball of radius 1 at the origin: [t0, t1].
bool ball_span(const Ray& r, double& t0, double& t1) {
  const double b = dot(r.o, r.d), c = dot(r.o, r.o) - 1.0, disc = b * b - c;
  if (disc <= 0) return false;
  t0 = std::max(0.0, -b - std::sqrt(disc));
  t1 = -b + std::sqrt(disc);
  return t1 > t0;
}

Ray unit(Ray r) {
  r.d = normalize(r.d);
  return r;
}

// A camera looks through a ball of absorbing grid medium at a uniform environment of radiance
// 1: each pixel is the mean over its rays of exp(-sigma_a tau), tau the integral of the
// density along the ray's chord.
TEST(VolpathGrid, AbsorbingGridFollowsBeerLambert) {
  const double sigma[3] = {0.3, 0.6, 1.2};
  const std::string json = fmt::format(R"({{
    "render": {{"resolution": [24, 24], "spp": 128, "seed": 21}},
    "media": [{{"name": "smoke", "sigma_a": [0.3, 0.6, 1.2], "grid": {}}}],
    "camera": {{"fov": 14, "look_at": {{"eye": [0, 0, 6], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "boundary", "type": "interface"}}],
    "shapes": [{{"type": "sphere", "radius": 1, "material": "boundary", "interior": "smoke"}}],
    "lights": [{{"type": "infinite", "radiance": 1}}]
  }})",
                                       grid_json(4, -1, 1, 2, 1));
  Scene scene;
  Film film = render_json(json, 0, &scene);
  const Medium& m = scene.media[0];
  ASSERT_FALSE(m.homogeneous());
  auto tau = [&](const Ray& r) {
    double t0, t1;
    if (!ball_span(r, t0, t1)) return 0.0;
    return midpoint([&](double t) { return m.at(r.o + r.d * float(t)).sigma_a.r / sigma[0]; }, t0, t1, 200);
  };
  // Each pixel's rays' optical depths, computed once for the three channels.
  std::vector<std::vector<double>> depths(size_t(film.width() * film.height()));
  const int q = 6;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      for (int i = 0; i < q; ++i)
        for (int j = 0; j < q; ++j)
          depths[size_t(y * film.width() + x)].push_back(
              tau(unit(scene.camera.generate_ray(float(x) + (i + 0.5f) / q, float(y) + (j + 0.5f) / q, Vec2(0.5f, 0.5f)))));
  expect_film_matches(
      film,
      [&](int x, int y, int c) {
        double s = 0;
        for (double d : depths[size_t(y * film.width() + x)]) s += std::exp(-sigma[c] * d);
        return s / (q * q);
      },
      0.01);
}

// An absorbing ball of grid medium whose emission is scaled by a second grid, in the dark:
// each pixel is the mean over its rays of the integral of sigma_a(t) Le(t) exp(-tau(t)) along
// the chord, tau(t) the optical depth up to t.
TEST(VolpathGrid, EmittingGridGlowsByItsIntegral) {
  const std::string json = fmt::format(R"({{
    "render": {{"resolution": [16, 16], "spp": 64, "seed": 22}},
    "media": [{{"name": "glow", "sigma_a": [0.3, 0.6, 1.2], "emission": [3, 2, 1], "grid": {}}}],
    "camera": {{"fov": 14, "look_at": {{"eye": [0, 0, 6], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "boundary", "type": "interface"}}],
    "shapes": [{{"type": "sphere", "radius": 1, "material": "boundary", "interior": "glow"}}]
  }})",
                                       grid_json(4, -1, 1, 2, 2, true));
  Scene scene;
  Film film = render_json(json, 0, &scene);
  const Medium& m = scene.media[0];
  auto radiance = [&](const Ray& r, int c) {
    double t0, t1;
    if (!ball_span(r, t0, t1)) return 0.0;
    const int n = 200;
    const double h = (t1 - t0) / n;
    double depth = 0, sum = 0;
    for (int i = 0; i < n; ++i) {  // the midpoint rule, the optical depth carried along
      const MediumPoint mp = m.at(r.o + r.d * float(t0 + (i + 0.5) * h));
      const double sa = mp.sigma_a[c];
      sum += sa * mp.Le[c] * std::exp(-(depth + 0.5 * sa * h)) * h;
      depth += sa * h;
    }
    return sum;
  };
  expect_film_matches(
      film,
      [&](int x, int y, int c) {
        return test::pixel_moments([&](float fx, float fy) { return radiance(unit(scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f))), c); },
                                   x, y, 5)
            .mean;
      },
      0.01);
}

// Heterogeneous media that scatter and absorb nothing, with chromatic coefficients, are
// invisible in a uniform environment of radiance 1: every pixel is 1. Null collisions, the
// hero channel's weights, ratio tracking of shadow rays, MIS against phase sampling. With
// `camera_inside`, the camera sits in an unbounded medium whose grid covers only part of the
// scene, lit by an emitting sphere around everything; otherwise a ball of it is seen from
// outside, lit by an infinite light.
void expect_invisible_grid(bool camera_inside, uint64_t seed) {
  const std::string grid = grid_json(5, -1, 1, 2, seed);
  const std::string scene =
      camera_inside ? R"("camera": {"fov": 40, "medium": "cloud", "look_at": {"eye": [0.2, 0, 0.3], "target": [0.1, 0.2, -1]}},
                       "shapes": [{"type": "sphere", "radius": 6, "emission": {"radiance": 1, "two_sided": true}, "interior": "cloud", "exterior": "cloud"}])"
                    : R"("camera": {"fov": 40, "look_at": {"eye": [0, 0, 4], "target": [0.1, 0.2, -1]}},
                       "materials": [{"name": "boundary", "type": "interface"}],
                       "shapes": [{"type": "sphere", "radius": 1, "material": "boundary", "interior": "cloud"}],
                       "lights": [{"type": "infinite", "radiance": 1}])";
  std::string json = fmt::format(R"({{
    "render": {{"resolution": [32, 32], "spp": 512, "max_depth": 1000, "seed": {}}},
    "media": [{{"name": "cloud", "sigma_s": [1.0, 2.0, 4.0], "g": 0.6, "grid": {}}}],
    {}
  }})",
                                 seed, grid, scene);
  expect_film_matches(render_json(json), [](int, int, int) { return 1.0; }, 0.004);  // the power to see a 2% error
}

TEST(VolpathGrid, ScatteringGridBallInAFurnaceIsInvisible) { expect_invisible_grid(false, 23); }
TEST(VolpathGrid, ScatteringGridAroundTheCameraIsInvisible) { expect_invisible_grid(true, 24); }

// Single scattering of a point light's light in grid fog around the camera (max_depth 1):
// each pixel is the integral along its rays of T(0, t) sigma_s(t) p(cos) I / r^2 T(t, light),
// the transmittances from the grid's optical depths; by Simpson's rule over the part of the
// ray in the grid's box. The light lies outside the box and outside the view.
TEST(VolpathGrid, PointLightInGridFogMatchesTheSingleScatteringIntegral) {
  const double g = 0.4, intensity = 2;
  const Vec3 light(2.2f, 0.3f, 2.5f);
  const std::string json = fmt::format(R"({{
    "render": {{"resolution": [16, 16], "spp": 1024, "max_depth": 1, "seed": 25}},
    "media": [{{"name": "fog", "sigma_a": 0.1, "sigma_s": [0.2, 0.4, 0.6], "g": 0.4, "grid": {}}}],
    "camera": {{"fov": 30, "medium": "fog", "look_at": {{"eye": [0, 0, 0.5], "target": [0, 0, 1]}}}},
    "lights": [{{"type": "point", "position": [2.2, 0.3, 2.5], "intensity": 2}}]
  }})",
                                       grid_json(4, 0, 4, 2, 5));
  Scene scene;
  Film film = render_json(json, 0, &scene);
  const Medium& m = scene.media[0];
  auto sigma_t = [&](Vec3 p) {
    const MediumPoint mp = m.at(p);
    return mp.sigma_a + mp.sigma_s;
  };
  auto exp_neg = [](Rgb d) { return Rgb(std::exp(-d.r), std::exp(-d.g), std::exp(-d.b)); };
  auto radiance = [&](const Ray& r) {
    // The box is [0, 4]^3 and the camera inside it: the ray leaves it at t1.
    double t1 = kInfinity;
    for (int k = 0; k < 3; ++k)
      if (r.d[k] != 0) t1 = std::min(t1, ((r.d[k] > 0 ? 4.0 : 0.0) - r.o[k]) / r.d[k]);
    const int n = 120;  // even
    const float h = float(t1 / n);
    Rgb depth(0.0f), sum(0.0f), prev_st = sigma_t(r.o);
    for (int i = 0; i <= n; ++i) {
      const Vec3 p = r.o + r.d * (float(i) * h);
      const Rgb st = sigma_t(p);
      if (i > 0) depth += (prev_st + st) * (0.5f * h);  // the trapezoid rule, carried along
      prev_st = st;
      const Vec3 to = light - p;
      const float rr = length(to);
      const double mu = dot(r.d, to) / rr;
      const double hg = (1 - g * g) / (4 * 3.14159265358979323846 * std::pow(1 + g * g - 2 * g * mu, 1.5));
      Rgb shadow(0.0f);
      const int k = 50;
      for (int j = 0; j < k; ++j) shadow += sigma_t(p + to * ((float(j) + 0.5f) / float(k))) * (rr / float(k));
      const Rgb f = exp_neg(depth + shadow) * m.at(p).sigma_s * float(hg * intensity / (rr * rr));
      sum += f * float(i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
    }
    return sum * (h / 3);
  };
  // Each pixel's mean radiance over 3 x 3 rays.
  std::vector<Rgb> expected(size_t(film.width() * film.height()), Rgb(0.0f));
  const int q = 3;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      for (int i = 0; i < q; ++i)
        for (int j = 0; j < q; ++j)
          expected[size_t(y * film.width() + x)] +=
              radiance(unit(scene.camera.generate_ray(float(x) + (i + 0.5f) / q, float(y) + (j + 0.5f) / q, Vec2(0.5f, 0.5f)))) *
              (1.0f / (q * q));
  expect_film_matches(film, [&](int x, int y, int c) { return double(expected[size_t(y * film.width() + x)][c]); }, 0.01);
}

// A grid whose majorant is far above its density along the rays (a voxel of density 1e29 next
// to empty ones) renders in bounded time to finite pixels: tracking ends where its steps stop
// moving or exceed their budget. Behind the dense voxel the environment is hidden, beside it seen.
TEST(VolpathGrid, ExtremeContrastEndsTrackingInBoundedTime) {
  const std::string json = R"({
    "render": {"resolution": [16, 16], "spp": 2, "seed": 27},
    "media": [{"name": "smoke", "sigma_s": 1, "sigma_a": 0.5,
               "grid": {"resolution": [4, 1, 1], "min": [-1, -1, -1], "max": [1, 1, 1], "density": [1e29, 0, 0, 1e29]}}],
    "camera": {"medium": "smoke", "fov": 60, "look_at": {"eye": [0, 0, 3], "target": [0, 0, 0]}},
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Film film = render_json(json);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const double v = pixel_mean(film, x, y, c);
        ASSERT_TRUE(std::isfinite(v) && v >= 0) << x << "," << y;
      }
  EXPECT_NEAR(pixel_mean(film, 8, 8, 0), 1.0, 1e-6);  // through the empty middle
}

// A scene with a grid medium renders the same bits on one thread and on two.
TEST(VolpathGrid, SameBitsForAnyThreadCount) {
  const std::string json = fmt::format(R"({{
    "render": {{"resolution": [20, 16], "spp": 8, "max_depth": 20, "seed": 26}},
    "media": [{{"name": "smoke", "sigma_a": 0.2, "sigma_s": [1, 2, 3], "emission": 0.5, "grid": {}}}],
    "camera": {{"fov": 40, "look_at": {{"eye": [0, 1, 6], "target": [0, 0.5, 0]}}}},
    "materials": [{{"name": "white", "type": "lambertian", "albedo": 0.7}}, {{"name": "boundary", "type": "interface"}}],
    "shapes": [{{"type": "quad", "corner": [-5, -1, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10], "material": "white"}},
               {{"type": "sphere", "radius": 1, "material": "boundary", "interior": "smoke"}}],
    "lights": [{{"type": "point", "position": [0, 4, 2], "intensity": 30}}, {{"type": "infinite", "radiance": 0.2}}]
  }})",
                                       grid_json(4, -1, 1, 2, 6, true));
  expect_same_bits_on_one_and_two_threads(json);
}

TEST(VolpathGrid, SceneErrorsNameTheField) {
  auto error = [](const std::string& grid) {
    std::string json = fmt::format(R"({{
      "media": [{{"name": "smoke", "sigma_s": 2, "grid": {}}}],
      "camera": {{"medium": "smoke", "look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}}
    }})",
                                   grid);
    return test::input_error_of([&] { parse_scene_json(json, "g.json"); });
  };
  const std::string box = R"("min": [0, 0, 0], "max": [1, 1, 1])";
  EXPECT_EQ(error(R"({"resolution": [2, 1, 1], "density": [0, 1], )" + box + "}"), "");
  EXPECT_NE(error(R"({"resolution": [2, 2, 1], "density": [0, 1], )" + box + "}").find("media[0].grid.density: expected 4 numbers"),
            std::string::npos);
  EXPECT_NE(error(R"({"resolution": [2, 1, 1], "density": [0, -1], )" + box + "}").find("media[0].grid.density[1]"), std::string::npos);
  EXPECT_NE(error(R"({"resolution": [0, 1, 1], "density": [], )" + box + "}").find("media[0].grid.resolution[0]"), std::string::npos);
  EXPECT_NE(error(R"({"resolution": [1.5, 1, 1], "density": [1], )" + box + "}").find("media[0].grid.resolution[0]"), std::string::npos);
  EXPECT_NE(error(R"({"resolution": [65536, 65536, 65536], "density": [1], )" + box + "}").find("media[0].grid.resolution"),
            std::string::npos);
  EXPECT_NE(error(R"({"resolution": [1, 1, 1], "density": [1], "min": [0, 0, 0], "max": [1, 0, 1]})").find("media[0].grid.max"),
            std::string::npos);
  EXPECT_NE(error(R"({"resolution": [1, 1, 1], "density": [1e30], )" + box + "}").find("media[0].grid"), std::string::npos);
  EXPECT_NE(error(R"({"resolution": [1, 1, 1], "density": [1], "spacing": 1, )" + box + "}").find("media[0].grid.spacing"),
            std::string::npos);
}

}  // namespace
}  // namespace tray
