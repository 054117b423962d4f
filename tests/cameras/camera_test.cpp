// Cameras: where each projection sends film positions, and chi-square tests of the spherical
// camera's directions (for film positions spread uniformly) against the density its mapping
// implies.
#include "cameras/camera.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "stats/chi2.h"

namespace tray {
namespace {

constexpr float kEps = 1e-5f;

void expect_near(Vec3 a, Vec3 b, float eps = kEps) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

// A camera at `eye` looking along +z with +y up (camera space = world space, shifted).
CameraDesc at(Vec3 eye, Projection p) {
  CameraDesc d;
  d.camera_to_world = Transform::translate(eye);
  d.projection = p;
  return d;
}

TEST(Camera, PerspectiveSpansItsFieldOfViewOnTheShorterSide) {
  CameraDesc d = at(Vec3(1, 2, 3), Projection::kPerspective);
  d.fov = 90;
  Camera c(d, 200, 100);
  Ray centre = c.generate_ray(100, 50, Vec2(0.5f, 0.5f));
  expect_near(centre.o, Vec3(1, 2, 3));
  expect_near(centre.d, Vec3(0, 0, 1));
  // The top edge's middle is 45 degrees up; the right edge's twice as far out (aspect 2).
  expect_near(c.generate_ray(100, 0, Vec2(0.5f, 0.5f)).d, normalize(Vec3(0, 1, 1)));
  expect_near(c.generate_ray(200, 50, Vec2(0.5f, 0.5f)).d, normalize(Vec3(2, 0, 1)));
}

TEST(Camera, OrthographicRaysAreParallelFromTheWindow) {
  CameraDesc d = at(Vec3(1, 2, 3), Projection::kOrthographic);
  d.view_size = 4;  // across the shorter side (the height here)
  Camera c(d, 200, 100);
  for (float fx : {0.0f, 37.5f, 100.0f, 200.0f})
    for (float fy : {0.0f, 12.25f, 50.0f, 100.0f}) {
      Ray r = c.generate_ray(fx, fy, Vec2(0.5f, 0.5f));
      expect_near(r.d, Vec3(0, 0, 1));
      // The window is 8 x 4 scene units, centred on the eye; +y up, pixel rows down.
      expect_near(r.o, Vec3(1 + (fx / 200 - 0.5f) * 8, 2 + (0.5f - fy / 100) * 4, 3));
    }
  // Through a thin lens, the rays of one film point meet on the plane of focus, straight ahead
  // of the window's point.
  d.lens_radius = 0.5f;
  d.focus_distance = 10;
  Camera lens(d, 200, 100);
  Pcg32 rng(3, 4);
  for (int i = 0; i < 16; ++i) {
    Ray r = lens.generate_ray(150, 25, Vec2(rng.next_float(), rng.next_float()));
    float t = (3 + 10 - r.o.z) / r.d.z;
    expect_near(r.o + r.d * t, Vec3(1 + 2, 2 + 1, 13), 1e-4f);
    EXPECT_LE(length(Vec3(r.o.x - 3, r.o.y - 3, 0)), 0.5f + kEps);
  }
}

TEST(Camera, SphericalMappingsPutTheAxesWhereTheySay) {
  const int w = 400, h = 200;
  CameraDesc d = at(Vec3(0, 0, 0), Projection::kSpherical);
  d.mapping = SphericalMapping::kPanorama;
  Camera pano(d, w, h);
  expect_near(pano.generate_ray(200, 100, {}).d, Vec3(0, 0, 1));  // forward at the centre
  expect_near(pano.generate_ray(300, 100, {}).d, Vec3(1, 0, 0));  // right, a quarter further
  expect_near(pano.generate_ray(100, 100, {}).d, Vec3(-1, 0, 0));
  expect_near(pano.generate_ray(0, 100, {}).d, Vec3(0, 0, -1));  // behind at the edges
  expect_near(pano.generate_ray(123, 0, {}).d, Vec3(0, 1, 0));   // up along the top row
  expect_near(pano.generate_ray(77, 200, {}).d, Vec3(0, -1, 0));
  // pbrt-v4's layout: +x at the left edge, then +z, -x, -z.
  d.mapping = SphericalMapping::kEquirectangular;
  Camera eq(d, w, h);
  expect_near(eq.generate_ray(0, 100, {}).d, Vec3(1, 0, 0));
  expect_near(eq.generate_ray(100, 100, {}).d, Vec3(0, 0, 1));
  expect_near(eq.generate_ray(200, 100, {}).d, Vec3(-1, 0, 0));
  expect_near(eq.generate_ray(50, 0, {}).d, Vec3(0, 1, 0));
  // The equal-area square: up at the centre, down at the corners, the equator through the
  // edges' midpoints (+x at the right one, +z at the bottom one).
  d.mapping = SphericalMapping::kEqualArea;
  Camera ea(d, 200, 200);
  expect_near(ea.generate_ray(100, 100, {}).d, Vec3(0, 1, 0));
  expect_near(ea.generate_ray(0, 0, {}).d, Vec3(0, -1, 0));
  expect_near(ea.generate_ray(200, 200, {}).d, Vec3(0, -1, 0));
  expect_near(ea.generate_ray(200, 100, {}).d, Vec3(1, 0, 0));
  expect_near(ea.generate_ray(100, 200, {}).d, Vec3(0, 0, 1));
  EXPECT_EQ(ea.generate_ray(17, 3, {}).o.x, 0.0f);
}

// Film positions uniform over the image: the directions' density is 1/(2 pi^2 sin theta) for
// the latitude-longitude layouts (theta from up) and 1/(4 pi) for the equal-area square.
TEST(ChiSquare, SphericalCameraDirections) {
  stats::SphereGridOptions opt;
  opt.significance = stats::sidak(0.01, 3);
  opt.samples = 400000;
  const int w = 512, h = 256;
  auto lat_long = [](Vec3 v) {
    double s = std::sqrt(std::max(0.0, 1.0 - double(v.y) * v.y));
    return s > 0 ? 1 / (2 * kPi * kPi * s) : 0.0;
  };
  for (SphericalMapping m : {SphericalMapping::kPanorama, SphericalMapping::kEquirectangular, SphericalMapping::kEqualArea}) {
    CameraDesc d = at(Vec3(0, 0, 0), Projection::kSpherical);
    d.mapping = m;
    const bool square = m == SphericalMapping::kEqualArea;
    Camera c(d, square ? h : w, h);
    auto sample = [&](Vec2 u, float) { return std::optional<Vec3>(c.generate_ray(u.x * float(square ? h : w), u.y * float(h), {}).d); };
    auto pdf = [&](Vec3 v) { return square ? kInv4Pi : lat_long(v); };
    auto r = stats::chi2_sphere(sample, pdf, opt);
    EXPECT_TRUE(r.passed) << int(m) << ": " << r.message;
  }
}

}  // namespace
}  // namespace tray
