// The realistic camera's lens: focusing, the exit pupil's bounds against rays traced over the
// whole rear plane, the rays' weights against a quadrature of the camera's measurement, and
// the lens files that describe it.
#include "cameras/lens_system.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cameras/camera.h"
#include "core/error.h"
#include "io/lens_file.h"
#include "io/scene_json.h"
#include "test_util.h"

namespace tray {
namespace {

// A stop 10 mm wide 2 mm in front of a biconvex singlet (radii 50 mm, 5 mm of glass of index
// 1.5, 20 mm wide): a thick lens of focal length about 49 mm, at f/4.9.
std::vector<LensInterface> singlet(double stop_mm = 10) {
  return {{0, 0.002, 0, stop_mm * 0.0005}, {0.05, 0.005, 1.5, 0.01}, {-0.05, 0, 1, 0.01}};
}

// Where a camera-space ray meets the plane z = zp.
Vec2 at_plane(const LensRay& r, double zp) {
  const double t = (zp - r.o.z) / r.d.z;
  return Vec2(float(r.o.x + t * r.d.x), float(r.o.y + t * r.d.y));
}

// The root-mean-square distance of the rays through film point (x, y) from their mean where
// they cross the plane z = zp; `mean` gets the mean.
double spread(const LensSystem& lens, double x, double y, double zp, Vec2* mean = nullptr) {
  std::vector<Vec2> pts;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j) {
      auto s = lens.sample(x, y, Vec2((i + 0.5f) / 32, (j + 0.5f) / 32));
      if (s.weight > 0) pts.push_back(at_plane(s.ray, zp));
    }
  EXPECT_GT(pts.size(), 100u);
  double mx = 0, my = 0;
  for (Vec2 p : pts) mx += p.x, my += p.y;
  mx /= double(pts.size()), my /= double(pts.size());
  double ss = 0;
  for (Vec2 p : pts) ss += (p.x - mx) * (p.x - mx) + (p.y - my) * (p.y - my);
  if (mean) *mean = Vec2(float(mx), float(my));
  return std::sqrt(ss / double(pts.size()));
}

TEST(LensSystem, FocusesThePlaneAtItsFocusDistance) {
  for (double focus : {0.5, 1.0, 3.0}) {
    // A stop of 1 mm (f/49): the singlet's spherical aberration, which grows with the cube of
    // the aperture, is then far below the blur of planes out of focus.
    const LensSystem lens(singlet(1), focus, 0.035);
    // Thin-lens estimate of the film distance: 1/f = 1/u + 1/v with f about 49.2 mm.
    EXPECT_GT(lens.rear_z(), 0.045) << focus;
    EXPECT_LT(lens.rear_z(), 0.06) << focus;
    for (auto [x, y] : {std::pair{0.0, 0.0}, std::pair{0.004, -0.003}}) {
      Vec2 image;
      const double sharp = spread(lens, x, y, focus, &image);
      if (x == 0) {
        // Half or twice as far, the rays of the film's centre spread over a tenth of a
        // millimetre or more; at the focus distance they meet. (Off the axis a singlet's
        // field is curved: the plane of sharpness bends toward the lens.)
        EXPECT_LT(sharp, 0.05 * spread(lens, x, y, 0.5 * focus)) << focus;
        EXPECT_LT(sharp, 0.05 * spread(lens, x, y, 2 * focus)) << focus;
      } else {
        // The lens turns the image over: a film point right of and below the axis sees the
        // scene left of and above it, magnified by about the distances' ratio.
        const double m = (focus - lens.rear_z()) / lens.rear_z();
        EXPECT_NEAR(image.x, -x * m, 0.1 * x * m) << focus;
        EXPECT_NEAR(image.y, -y * m, 0.1 * std::fabs(y) * m) << focus;
      }
    }
  }
}

TEST(LensSystem, ExitPupilBoundsHoldEveryRayThatPasses) {
  const LensSystem lens(singlet(), 1.0, 0.035);
  const double rear = lens.interfaces().back().aperture_radius, ext = 1.5 * rear;
  const double half = 0.5 * lens.film_diagonal();
  int passed = 0;
  // Film points at several radii, rays toward a 200 x 200 grid over the rear plane (other
  // points than the bounds were found with).
  for (double r : {0.0, 0.3 * half, 0.71 * half, 0.999 * half}) {
    const LensSystem::Bounds& b = lens.pupil_bounds(r);
    ASSERT_FALSE(b.empty()) << r;
    for (int i = 0; i < 200; ++i)
      for (int j = 0; j < 200; ++j) {
        const double px = -ext + 2 * ext * (i + 0.37) / 200, py = -ext + 2 * ext * (j + 0.61) / 200;
        LensRay ray{Vec3(float(r), 0, 0), Vec3(float(px - r), float(py), float(lens.rear_z()))};
        if (!lens.trace_from_film(ray)) continue;
        ++passed;
        EXPECT_TRUE(px >= b.x0 && px <= b.x1 && py >= b.y0 && py <= b.y1) << r << " " << px << " " << py;
      }
  }
  EXPECT_GT(passed, 1000);
}

// The mean weight of a film point's rays over uniform lens samples is the camera's measurement
// of a uniform radiance of 1: the integral over the rear plane of cos^4(theta) / rear_z^2 over
// the points whose rays pass, here by a midpoint quadrature over the whole plane.
TEST(LensSystem, WeightsAverageToTheMeasurementOfUniformLight) {
  double centre[2] = {0, 0};
  for (double stop : {10.0, 4.0}) {
    const LensSystem lens(singlet(stop), 2.0, 0.035);
    const double rear = lens.interfaces().back().aperture_radius, ext = 1.5 * rear, z = lens.rear_z();
    for (auto [x, y] : {std::pair{0.0, 0.0}, std::pair{0.009, 0.006}}) {
      const int n = 600;
      const double cell = (2 * ext / n) * (2 * ext / n);
      double integral = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double px = -ext + 2 * ext * (i + 0.5) / n, py = -ext + 2 * ext * (j + 0.5) / n;
          const double dx = px - x, dy = py - y;
          LensRay ray{Vec3(float(x), float(y), 0), Vec3(float(dx), float(dy), float(z))};
          if (!lens.trace_from_film(ray)) continue;
          const double c = z / std::sqrt(dx * dx + dy * dy + z * z);
          integral += c * c * c * c / (z * z) * cell;
        }
      double mean = 0;
      const int m = 400;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) mean += lens.sample(x, y, Vec2((i + 0.5f) / m, (j + 0.5f) / m)).weight;
      mean /= double(m) * m;
      // Both are midpoint rules over the pupil's edge, each cell on the edge off by at most its
      // area: about 4 / n of the pupil's area for n cells a side.
      EXPECT_GT(integral, 0) << stop;
      EXPECT_NEAR(mean, integral, 0.02 * integral) << stop << " " << x;
      if (x == 0) centre[stop == 4.0] = mean;
    }
  }
  // On the axis the stop limits the light: 0.4 times its diameter lets 0.16 of it through.
  EXPECT_NEAR(centre[1] / centre[0], 0.16, 0.01);
}

TEST(LensSystem, LensesThatCannotFocusAreErrors) {
  EXPECT_THROW(LensSystem(singlet(), 0.1, 0.035), std::invalid_argument);  // nearer than 4 f
  EXPECT_THROW(LensSystem({{0, 0.002, 0, 0.005}, {0, 0.0, 0, 0.005}}, 1.0, 0.035), std::invalid_argument);  // no glass
  EXPECT_THROW(LensSystem({}, 1.0, 0.035), std::invalid_argument);
}

TEST(LensSystem, CameraWeighsItsRaysAndTurnsTheImageOver) {
  CameraDesc d;
  d.projection = Projection::kRealistic;
  d.lens = std::make_shared<const LensSystem>(singlet(), 2.0, 0.035);
  const Camera cam(d, 300, 200);
  // The centre of the image looks along the axis; its top-left corner up and to the left.
  Vec3 sum(0.0f);
  float w_centre = 0, w_corner = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      const Vec2 u((i + 0.5f) / 16, (j + 0.5f) / 16);
      float w;
      const Ray r = cam.generate_ray(150, 100, u, w);
      w_centre += w;
      if (w > 0) sum = sum + r.d;
      const Ray c = cam.generate_ray(1, 1, u, w);
      w_corner += w;
      if (w > 0) {
        EXPECT_LT(c.d.x, 0);
        EXPECT_GT(c.d.y, 0);
      }
    }
  EXPECT_NEAR(normalize(sum).z, 1.0f, 1e-4f);
  EXPECT_GT(w_centre, 0);
  EXPECT_LT(w_corner, w_centre);  // cos^4 falloff, and the rim of the lens cuts the pupil
}

TEST(LensSystem, JsonRealisticCamera) {
  const auto dir = test::temp_dir("lens-json");
  std::ofstream(dir / "singlet.dat") << "0 2 0 10\n50 5 1.5 20\n-50 0 1 20\n";
  auto scene = [&](const std::string& camera) {
    return R"({"camera": {)" + camera + R"(, "look_at": {"eye": [0, 0, 0], "target": [0, 0, 3]}},
      "shapes": [{"type": "sphere", "center": [0, 0, 3], "radius": 1, "emission": {"radiance": 1}}]})";
  };
  const std::string path = (dir / "scene.json").string();
  std::ofstream(path) << scene(R"("type": "realistic", "lens": "singlet.dat", "aperture_diameter": 4, "film_diagonal": 50)");
  Scene s = load_scene_json(path);
  ASSERT_EQ(s.camera_desc.projection, Projection::kRealistic);
  ASSERT_TRUE(s.camera_desc.lens);
  // Focused at the target's distance by default, the stop at the 4 mm asked.
  const LensSystem direct(singlet(4), 3.0, 0.05);
  EXPECT_DOUBLE_EQ(s.camera_desc.lens->rear_z(), direct.rear_z());
  EXPECT_DOUBLE_EQ(s.camera_desc.lens->interfaces()[0].aperture_radius, 0.002);
  EXPECT_DOUBLE_EQ(s.camera_desc.lens->film_diagonal(), 0.05);
  // Without a diameter, the stop as the file has it.
  std::ofstream(path) << scene(R"("type": "realistic", "lens": "singlet.dat", "focus_distance": 1.5)");
  s = load_scene_json(path);
  EXPECT_DOUBLE_EQ(s.camera_desc.lens->interfaces()[0].aperture_radius, 0.005);
  EXPECT_DOUBLE_EQ(s.camera_desc.lens->rear_z(), LensSystem(singlet(10), 1.5, 0.035).rear_z());
  auto error = [&](const std::string& camera) {
    std::ofstream(path) << scene(camera);
    return test::input_error_of([&] { load_scene_json(path); });
  };
  EXPECT_NE(error(R"("type": "realistic")").find("camera: missing required field \"lens\""), std::string::npos);
  EXPECT_NE(error(R"("type": "pinhole", "lens": "singlet.dat")").find("camera.lens: not used by a camera of type \"pinhole\""), std::string::npos);
  EXPECT_NE(error(R"("type": "realistic", "lens": "singlet.dat", "fov": 30)").find("camera.fov: not used"), std::string::npos);
  EXPECT_NE(error(R"("type": "realistic", "lens": "none.dat")").find("camera.lens: " + (dir / "none.dat").string() + ": cannot read the lens file"),
            std::string::npos);
  EXPECT_NE(error(R"("type": "realistic", "lens": "singlet.dat", "focus_distance": 0.1)").find("cannot focus"), std::string::npos);
}

TEST(LensFile, ReadsSurfacesInMillimetresAndSetsTheStop) {
  const auto dir = test::temp_dir("lens-file");
  const std::string path = (dir / "lens.dat").string();
  std::ofstream(path) << "# a singlet\n# radius thickness eta diameter\n0 2 0 12\n50 5 1.5 20  # front\n-50 0 1 20\n";
  LensFile f = read_lens_file(path, 8);
  ASSERT_EQ(f.interfaces.size(), 3u);
  EXPECT_DOUBLE_EQ(f.interfaces[0].aperture_radius, 0.004);  // the asked 8 mm
  EXPECT_FALSE(f.stop_clamped);
  EXPECT_DOUBLE_EQ(f.interfaces[1].curvature_radius, 0.05);
  EXPECT_DOUBLE_EQ(f.interfaces[1].thickness, 0.005);
  EXPECT_DOUBLE_EQ(f.interfaces[1].eta, 1.5);
  EXPECT_DOUBLE_EQ(f.interfaces[2].aperture_radius, 0.01);
  f = read_lens_file(path, 30);  // wider than the stop: the stop's 12 mm
  EXPECT_TRUE(f.stop_clamped);
  EXPECT_DOUBLE_EQ(f.interfaces[0].aperture_radius, 0.006);
  auto error = [&](const std::string& text) {
    std::ofstream(path) << text;
    return test::input_error_of([&] { read_lens_file(path, 8); });
  };
  EXPECT_NE(error("0 2 0 12\n50 5 1.5\n").find("lens.dat:2: 3 numbers after the last surface"), std::string::npos);
  EXPECT_NE(error("0 2 0 12\n50 five 1.5 20\n").find("lens.dat:2: expected a number, not \"five"), std::string::npos);
  EXPECT_NE(error("50 -5 1.5 20\n").find("lens.dat:1: the thickness -5 mm is negative"), std::string::npos);
  EXPECT_NE(error("50 5 0 20\n").find("lens.dat:1: the index of refraction 0"), std::string::npos);
  EXPECT_NE(error("50 5 1.5 0\n").find("lens.dat:1: the aperture diameter 0 mm"), std::string::npos);
  EXPECT_NE(error("# nothing\n").find("describes no surface"), std::string::npos);
  EXPECT_NE(error("50 5 1.5 nan\n").find("expected a number"), std::string::npos);
  EXPECT_NE(test::input_error_of([&] { read_lens_file((dir / "none.dat").string(), 8); }).find("none.dat: cannot read the lens file"),
            std::string::npos);
}

}  // namespace
}  // namespace tray
