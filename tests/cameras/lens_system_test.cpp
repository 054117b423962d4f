// The realistic camera's lens: focusing, the exit pupil's bounds against rays traced over the
// whole rear plane, the rays' weights against a quadrature of the camera's measurement, and
// the lens files that describe it.
#include "cameras/lens_system.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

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

TEST(LensSystem, ShapedStopBoundsHoldEveryRayAtEveryAngle) {
  // The pupil is bounded for film points on +x and turned to each point's angle; a shape that
  // is not round must still lie in the turned bound. A grid over the whole rear plane, film
  // points at several radii and angles: every ray that passes lies in its bound.
  for (const char* name : {"pentagon", "star", "square"}) {
    const LensSystem lens(singlet(), 2.0, 0.035, Aperture::builtin(name));
    const double ext = 1.5 * lens.interfaces().back().aperture_radius;
    int passed = 0;
    for (double r : {0.0, 0.006, 0.012}) {
      for (double angle : {0.0, 0.7, 2.0, 4.0}) {
        const double x = r * std::cos(angle), y = r * std::sin(angle);
        const LensSystem::Bounds& b = lens.pupil_bounds(r);
        for (int i = 0; i < 120; ++i)
          for (int j = 0; j < 120; ++j) {
            const double px = -ext + 2 * ext * (i + 0.5) / 120, py = -ext + 2 * ext * (j + 0.5) / 120;
            const LensRay ray{Vec3(float(x), float(y), 0), Vec3(float(px - x), float(py - y), float(lens.rear_z()))};
            float w = 0;
            if (!lens.trace_from_film(ray, &w)) continue;
            EXPECT_GT(w, 0);
            ++passed;
            // The point in the frame of a film point on +x.
            const double c = std::cos(angle), s = std::sin(angle);
            const double qx = c * px + s * py, qy = -s * px + c * py;
            EXPECT_TRUE(qx >= b.x0 && qx <= b.x1 && qy >= b.y0 && qy <= b.y1) << name << " r " << r << " angle " << angle;
          }
      }
    }
    EXPECT_GT(passed, 1000) << name;
  }
}

TEST(LensSystem, ShapedStopsPassTheCircleLightAndShapeTheBokeh) {
  // On the axis, where the stop limits the light, every shape lets through what the round stop
  // does (the maps' normalisation), within the Jacobian of the stop's image, near 1 over a
  // small stop.
  auto mean_weight_on_axis = [](const LensSystem& lens) {
    double sum = 0;
    const int n = 256;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) sum += lens.sample(0, 0, Vec2((i + 0.5f) / n, (j + 0.5f) / n)).weight;
    return sum / (n * n);
  };
  const double round = mean_weight_on_axis(LensSystem(singlet(), 2.0, 0.035));
  ASSERT_GT(round, 0);
  for (const char* name : {"pentagon", "star", "square", "gaussian"})
    EXPECT_NEAR(mean_weight_on_axis(LensSystem(singlet(), 2.0, 0.035, Aperture::builtin(name))), round, 0.01 * round) << name;

  // A point far out of focus images the stop: the rays of the film's centre cross a plane at
  // 0.3 m (the lens focused at 2 m) in a pentagon, a corner on one side and a flat side on the
  // other, 0.8 and 0.8 cos 36 of the stop's radius from the centre; a round stop's disc
  // reaches as far both ways.
  auto extents = [](const LensSystem& lens) {
    double lo = 0, hi = 0;
    for (int i = 0; i < 400; ++i)
      for (int j = 0; j < 400; ++j) {
        auto s = lens.sample(0, 0, Vec2((i + 0.5f) / 400, (j + 0.5f) / 400));
        if (!(s.weight > 0)) continue;
        const double t = (0.3 - s.ray.o.z) / s.ray.d.z, y = s.ray.o.y + t * s.ray.d.y;
        lo = std::min(lo, y), hi = std::max(hi, y);
      }
    return std::pair{-lo, hi};
  };
  const auto [round_lo, round_hi] = extents(LensSystem(singlet(), 2.0, 0.035));
  EXPECT_NEAR(round_lo / round_hi, 1.0, 0.02);
  const auto [lo, hi] = extents(LensSystem(singlet(), 2.0, 0.035, Aperture::builtin("pentagon")));
  EXPECT_NEAR(std::min(lo, hi) / std::max(lo, hi), std::cos(0.2 * std::numbers::pi), 0.03);
  // The corner as far out as the rim of a round stop of 0.8 times the diameter (which sees the
  // same aberration), within the reach of a texel of the map (1/128 of the radius) and its
  // smoothed edge.
  const auto [small_lo, small_hi] = extents(LensSystem(singlet(8), 2.0, 0.035));
  EXPECT_NEAR(std::max(lo, hi) / small_hi, 1.0, 0.015);
  EXPECT_LT(small_hi, 0.85 * round_hi);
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
