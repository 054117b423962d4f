// Renders of pbrt scenes: the image is not mirrored (pbrt's camera conventions), the Cornell box
// of scenes/ gives the same bits from its JSON and its pbrt form, and pbrt-v4's own renders of
// two scenes (in ../shared/refs, when present) agree with tray's within the noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/image_io.h"
#include "io/pbrt_test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

Film render_scene(Scene& scene, int width, int height, int spp) {
  scene.settings.width = width;
  scene.settings.height = height;
  scene.prepare();
  Film film(width, height);
  RenderOptions opt;
  opt.sample_end = uint64_t(spp);
  render(scene, film, opt);
  return film;
}

// The mean of channel c over the pixels in [x0, x1) x [y0, y1).
double region(const Film& f, int c, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s += test::pixel_mean(f, x, y, c);
  return s / double((x1 - x0) * (y1 - y0));
}

struct PbrtRender : test::PbrtFixture {};

// A red ball on the camera's left and a blue one above the centre, lit by a white sky, seen
// from `place` (the camera's transform) by `camera`.
std::string orientation_scene(const std::string& place, const std::string& camera = "Camera \"perspective\" \"float fov\" 40") {
  return place + "\n" + camera + R"(
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
AttributeBegin
  Material "diffuse" "rgb reflectance" [0.9 0.05 0.05]
  Translate -1.3 0 0
  Shape "sphere" "float radius" 0.7
AttributeEnd
AttributeBegin
  Material "diffuse" "rgb reflectance" [0.05 0.05 0.9]
  Translate 0 1.3 0
  Shape "sphere" "float radius" 0.7
AttributeEnd
)";
}

TEST_F(PbrtRender, ImagesAreNotMirrored) {
  struct Case {
    const char* camera;
    bool red_left;
  };
  // pbrt's camera looks along +z with +y up and +x to the right of the image (LookAt makes
  // camera +x = up x view direction), so from z = -5 the ball at x = -1.3 is on the left; from
  // z = +5 it is on the right; `Scale -1 1 1` before LookAt mirrors the image, as in pbrt.
  for (Case c : {Case{"LookAt 0 0 -5  0 0 0  0 1 0", true}, Case{"LookAt 0 0 5  0 0 0  0 1 0", false},
                 Case{"Scale -1 1 1\nLookAt 0 0 -5  0 0 0  0 1 0", false}}) {
    PbrtLoad l = load(orientation_scene(c.camera));
    Film f = render_scene(l.scene, 48, 48, 4);
    double red_left = region(f, 0, 0, 16, 16, 32) - region(f, 2, 0, 16, 16, 32);
    double red_right = region(f, 0, 32, 16, 48, 32) - region(f, 2, 32, 16, 48, 32);
    double blue_top = region(f, 2, 16, 0, 32, 16) - region(f, 0, 16, 0, 32, 16);
    double blue_bottom = region(f, 2, 16, 32, 32, 48) - region(f, 0, 16, 32, 32, 48);
    if (c.red_left) {
      EXPECT_GT(red_left, 0.3) << c.camera;
      EXPECT_LT(std::fabs(red_right), 0.05) << c.camera;
    } else {
      EXPECT_GT(red_right, 0.3) << c.camera;
      EXPECT_LT(std::fabs(red_left), 0.05) << c.camera;
    }
    EXPECT_GT(blue_top, 0.3) << c.camera << ": blue is above";
    EXPECT_LT(std::fabs(blue_bottom), 0.05) << c.camera;
  }
}

// A singlet behind a stop (lens_system_test.cpp): f = 49 mm, in pbrt's lens file format.
constexpr const char* kSingletLens = "# stop, then a biconvex singlet\n0 2 0 10\n50 5 1.5 20\n-50 0 1 20\n";

TEST_F(PbrtRender, RealisticCameraSeesThroughItsLens) {
  write("lens.dat", kSingletLens);
  // Under a uniform sky of radiance 1, a pixel shows the mean weight of its rays: the lens's
  // measurement of the light, brightest at the centre and falling off toward the corners.
  PbrtLoad l = load(R"(Film "rgb" "integer xresolution" 24 "integer yresolution" 16 "float diagonal" 60
Camera "realistic" "string lensfile" "lens.dat" "float aperturediameter" 8 "float focusdistance" 2
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
)");
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  const int spp = 256;
  Film f = render_scene(l.scene, 24, 16, spp);
  // The same weights straight from the camera, over the four centre pixels.
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      float w;
      const float fx = 11 + 2 * (i + 0.5f) / 64, fy = 7 + 2 * (j + 0.5f) / 64;
      l.scene.camera.generate_ray(fx, fy, Vec2(float((i * 37 + j * 11) % 64 + 0.5f) / 64, float((i * 13 + j * 29) % 64 + 0.5f) / 64), w);
      sum += w, sum2 += double(w) * w, ++n;
    }
  const double mean = sum / n, sigma = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  ASSERT_GT(mean, 0);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(region(f, c, 11, 7, 13, 9), mean, 5 * sigma / std::sqrt(4.0 * spp) + 0.01 * mean) << c;
  EXPECT_LT(region(f, 1, 0, 0, 2, 2), 0.9 * mean);  // a corner: cos^4 and the lens's rim
  // The lens turns the scene over, and tray turns the image back as pbrt does: a red ball on
  // the left stays on the left, a blue one above stays above.
  PbrtLoad o = load(orientation_scene("Film \"rgb\" \"integer xresolution\" 48 \"integer yresolution\" 48 \"float diagonal\" 70\n"
                                      "LookAt 0 0 -5  0 0 0  0 1 0",
                                      "Camera \"realistic\" \"string lensfile\" \"lens.dat\" \"float aperturediameter\" 10 \"float focusdistance\" 5"));
  Film g = render_scene(o.scene, 48, 48, 16);
  const double red_left = region(g, 0, 0, 16, 16, 32) - region(g, 2, 0, 16, 16, 32);
  const double red_right = region(g, 0, 32, 16, 48, 32) - region(g, 2, 32, 16, 48, 32);
  const double blue_top = region(g, 2, 16, 0, 32, 16) - region(g, 0, 16, 0, 32, 16);
  const double blue_bottom = region(g, 2, 16, 32, 32, 48) - region(g, 0, 16, 32, 32, 48);
  EXPECT_GT(red_left, 0);
  EXPECT_GT(red_left, 10 * std::fabs(red_right));
  EXPECT_GT(blue_top, 0);
  EXPECT_GT(blue_top, 10 * std::fabs(blue_bottom));
}

// pbrt traces the lens in camera space and takes its rays to the world by the camera transform,
// scale included: `Scale 0.5 0.5 0.5` before the camera (the world shrunk by half in camera
// space) gives a lens twice the size, rays leaving it twice as far from the eye in the same
// directions.
TEST_F(PbrtRender, RealisticCameraLensScalesWithTheCameraTransform) {
  write("lens.dat", kSingletLens);
  auto camera = [&](const std::string& scale) {
    PbrtLoad l = load(scale + "\nLookAt 1 2 -3  0 0 0  0 1 0\nCamera \"realistic\" \"string lensfile\" \"lens.dat\" \"float focusdistance\" 2\nWorldBegin\n");
    return Camera(l.scene.camera_desc, 200, 120);
  };
  const Camera plain = camera(""), doubled = camera("Scale 0.5 0.5 0.5");
  const Vec3 eye(1, 2, -3);
  int compared = 0;
  for (int i = 0; i < 8; ++i) {
    float w1, w2;
    const Vec2 u((i + 0.5f) / 8, (i * 3 % 8 + 0.5f) / 8);
    const Ray a = plain.generate_ray(100, 60, u, w1), b = doubled.generate_ray(100, 60, u, w2);
    EXPECT_EQ(w1, w2);
    if (!(w1 > 0)) continue;
    ++compared;
    EXPECT_NEAR(length(b.o - eye), 2 * length(a.o - eye), 1e-5f);
    EXPECT_NEAR(dot(a.d, b.d), 1.0f, 1e-6f);
  }
  EXPECT_GT(compared, 4);
}

TEST_F(PbrtRender, RealisticCameraErrors) {
  write("lens.dat", kSingletLens);
  write("short.dat", "0 2 0 10\n50 5 1.5\n");
  const std::string cam = "Camera \"realistic\" ";
  EXPECT_NE(error(cam + "\nWorldBegin").find("scene.pbrt:1:1: error: Camera \"realistic\": no \"lensfile\""), std::string::npos);
  EXPECT_NE(error(cam + "\"string lensfile\" \"none.dat\"\nWorldBegin").find("none.dat: cannot read the lens file"), std::string::npos);
  const std::string bad = error(cam + "\"string lensfile\" \"short.dat\"\nWorldBegin");
  EXPECT_NE(bad.find("scene.pbrt:1"), std::string::npos) << bad;
  EXPECT_NE(bad.find("short.dat:2: 3 numbers after the last surface"), std::string::npos) << bad;
  EXPECT_NE(error(cam + "\"string lensfile\" \"lens.dat\" \"float focusdistance\" 0.1\nWorldBegin").find("cannot focus"), std::string::npos);
  EXPECT_NE(error(cam + "\"string lensfile\" \"lens.dat\" \"float aperturediameter\" 0\nWorldBegin").find("aperturediameter must be positive"),
            std::string::npos);
  // Wider than the stop: the stop's own 10 mm, with a warning.
  PbrtLoad l = load(cam + "\"string lensfile\" \"lens.dat\" \"float aperturediameter\" 30 \"string aperture\" \"pentagon\"\nWorldBegin");
  EXPECT_NE(warning(l, "wider than the lens's stop; its 10 mm are used"), "");
  EXPECT_DOUBLE_EQ(l.scene.camera_desc.lens->interfaces()[0].aperture_radius, 0.005);
  // The built-in shapes and image files shape the stop; a circle is none.
  ASSERT_TRUE(l.scene.camera_desc.lens->aperture());
  EXPECT_GT(l.scene.camera_desc.lens->aperture()->weight(0, -0.75), 0);  // a corner toward -y, as in pbrt-v4
  EXPECT_EQ(l.scene.camera_desc.lens->aperture()->weight(0, 0.75), 0);
  EXPECT_FALSE(load(cam + "\"string lensfile\" \"lens.dat\" \"string aperture\" \"circular\"\nWorldBegin").scene.camera_desc.lens->aperture());
  Image slit{3, 3, std::vector<float>(27, 0.0f)};
  for (int c = 0; c < 3; ++c) slit.rgb[size_t(3 + c)] = 1;  // the top row's middle pixel: light through the top of the stop
  write_image(path("slit.exr"), slit, true);
  PbrtLoad im = load(cam + "\"string lensfile\" \"lens.dat\" \"string aperture\" \"slit.exr\"\nWorldBegin");
  ASSERT_TRUE(im.scene.camera_desc.lens->aperture());
  EXPECT_GT(im.scene.camera_desc.lens->aperture()->weight(0, 0.6), 0);
  EXPECT_EQ(im.scene.camera_desc.lens->aperture()->weight(0, -0.6), 0);
  const std::string missing = error(cam + "\"string lensfile\" \"lens.dat\"\n  \"string aperture\" \"hexagon.png\"\nWorldBegin");
  EXPECT_NE(missing.find("scene.pbrt:2:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("hexagon.png: error: no such image, and \"hexagon.png\" is not a shape of the stop"), std::string::npos) << missing;
  write_image(path("black.exr"), Image{2, 2, std::vector<float>(12, 0.0f)}, true);
  const std::string black = error(cam + "\"string lensfile\" \"lens.dat\" \"string aperture\" \"black.exr\"\nWorldBegin");
  EXPECT_NE(black.find("black.exr: error: the aperture image is black"), std::string::npos) << black;
}

// pbrt-v4 counts the emission of an area light whose shape has the "interface" material, then
// skips the intersection: the glowing surface hides nothing.
TEST_F(PbrtRender, EmittingInterfacesLetRaysThrough) {
  // A diffuse ball of albedo 0.5 inside a sphere that glows 0.5 inward, itself inside a sky of
  // 0.25; the camera is inside the glowing sphere too, and the ball fills its view. The ball
  // sees 0.5 + 0.25 in every direction and shows 0.375; were the glowing sphere opaque, it
  // would show 0.25.
  PbrtLoad l = load(R"(LookAt 0 0 -3  0 0 0  0 1 0
Camera "perspective" "float fov" 10
Sampler "independent"
Integrator "path" "integer maxdepth" 20
WorldBegin
LightSource "infinite" "rgb L" [0.25 0.25 0.25]
AttributeBegin
  Material "interface"
  ReverseOrientation
  AreaLightSource "diffuse" "rgb L" [0.5 0.5 0.5]
  Shape "sphere" "float radius" 10
AttributeEnd
Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
Shape "sphere" "float radius" 1
)");
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  const int n = 8;
  Film f = render_scene(l.scene, n, n, 256);
  for (int c = 0; c < 3; ++c) {
    // The pixels are independent estimates: their spread gives the mean's standard error.
    double sum = 0, sum2 = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double v = test::pixel_mean(f, x, y, c);
        sum += v, sum2 += v * v;
      }
    const double mean = sum / (n * n), se = std::sqrt(std::max(0.0, sum2 / (n * n) - mean * mean) / (n * n - 1));
    EXPECT_NEAR(mean, 0.375, 5 * se + 1e-4) << c;
    EXPECT_GT(std::fabs(mean - 0.25), 50 * se + 0.05) << c;
  }
}

TEST(PbrtCornellBox, SameSceneAndSameBitsAsTheJsonBox) {
  const std::string dir = std::string(TRAY_SOURCE_DIR) + "/scenes/";
  Scene js = load_scene_json(dir + "cornell-box.json");
  PbrtLoad pl = parse_scene_pbrt(read_text_file(dir + "cornell-box.pbrt"), dir + "cornell-box.pbrt", false);
  Scene& pb = pl.scene;
  EXPECT_TRUE(pl.warnings.empty()) << pl.warnings[0];
  // The same scene description...
  ASSERT_EQ(pb.shapes.size(), js.shapes.size());
  EXPECT_TRUE(pb.meshes.empty());
  for (size_t i = 0; i < js.shapes.size(); ++i) {
    ASSERT_EQ(pb.shapes[i].geometry.index(), js.shapes[i].geometry.index()) << i;
    if (auto* t = std::get_if<Triangle>(&js.shapes[i].geometry)) {
      const Triangle& u = std::get<Triangle>(pb.shapes[i].geometry);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(u.p[k], t->p[k]) << i;
    } else {
      const Quad& q = std::get<Quad>(js.shapes[i].geometry), &r = std::get<Quad>(pb.shapes[i].geometry);
      EXPECT_EQ(q.p, r.p);
      EXPECT_EQ(q.eu, r.eu);
      EXPECT_EQ(q.ev, r.ev);
    }
    EXPECT_EQ(pb.shapes[i].light, js.shapes[i].light);
    EXPECT_EQ(std::get<Lambertian>(pb.materials[pb.shapes[i].material].component(0).brdf).albedo,
              std::get<Lambertian>(js.materials[js.shapes[i].material].component(0).brdf).albedo) << i;
  }
  EXPECT_EQ(pb.camera_desc.camera_to_world.matrix().m, js.camera_desc.camera_to_world.matrix().m);
  EXPECT_EQ(pb.camera_desc.fov, js.camera_desc.fov);
  EXPECT_EQ(pb.settings.width, js.settings.width);
  EXPECT_EQ(pb.settings.spp, js.settings.spp);
  EXPECT_EQ(pb.settings.max_depth, js.settings.max_depth);
  EXPECT_EQ(pb.settings.sampler, js.settings.sampler);
  EXPECT_EQ(std::get<AreaLight>(pb.lights.at(0)).Le, std::get<AreaLight>(js.lights.at(0)).Le);
  // ...and the same image, bit for bit.
  Film a = render_scene(js, 48, 48, 4), b = render_scene(pb, 48, 48, 4);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(a.at(x, y).sum[c].value(), b.at(x, y).sum[c].value()) << x << "," << y;
}

TEST_F(PbrtRender, CommandLine) {
  // A syntax error: the place, and exit status 2 without an image.
  write("bad.pbrt", "WorldBegin\nShape \"sphere\" \"float radius\" [ 1\n");
  auto r = test::run(test::tray_binary() + " render '" + path("bad.pbrt") + "' -o '" + path("bad.exr") + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.pbrt:3:1: error: missing ']': the '[' at 2:31 is not closed before the end of the file"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(path("bad.exr")));
  // An unknown directive: a warning with its line, and the render goes on.
  write("ok.pbrt", orientation_scene("LookAt 0 0 -5  0 0 0  0 1 0") + "Frobnicate \"x\"\n");
  r = test::run(test::tray_binary() + " render '" + path("ok.pbrt") + "' -o '" + path("ok.exr") + "' --spp 1 --resolution 8x8");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ok.pbrt:15: warning: unknown directive 'Frobnicate' was skipped"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(path("ok.exr")));
}

// ---- Against pbrt-v4's renders

// The reference image box-filtered down by `factor` (a render at the lower resolution with a
// box filter has the same expected value).
Image downsample(const Image& img, int factor) {
  Image out{img.width / factor, img.height / factor, {}};
  out.rgb.assign(size_t(out.width) * out.height * 3, 0.0f);
  for (int y = 0; y < out.height * factor; ++y)
    for (int x = 0; x < out.width * factor; ++x)
      for (int c = 0; c < 3; ++c)
        out.rgb[3 * (size_t(y / factor) * out.width + x / factor) + size_t(c)] +=
            img.rgb[3 * (size_t(y) * img.width + x) + size_t(c)] / float(factor * factor);
  return out;
}

struct Comparison {
  double mean[3], ref_mean[3], brightness;  // brightness: the reference's mean over all channels
  double rel_mse;                            // mean of (a - b)^2 / (b^2 + 0.01) over pixels and channels
  double noise;                              // the part of rel_mse that tray's noise alone explains
};

Comparison compare(const Film& f, const Image& ref) {
  Comparison c{};
  double n = double(ref.width) * ref.height;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        double a = test::pixel_mean(f, x, y, ch), b = ref.rgb[3 * (size_t(y) * ref.width + x) + size_t(ch)];
        c.mean[ch] += a / n;
        c.ref_mean[ch] += b / n;
        c.rel_mse += (a - b) * (a - b) / (b * b + 0.01) / (3 * n);
        // The variance of the pixel's mean, from its samples' luminance (the film keeps their
        // squares), stands for each channel's.
        const FilmPixel& p = f.at(x, y);
        double k = double(p.count), l = 0.2126 * test::pixel_mean(f, x, y, 0) + 0.7152 * test::pixel_mean(f, x, y, 1) +
                                        0.0722 * test::pixel_mean(f, x, y, 2);
        double var = k > 1 ? std::max(0.0, p.sum_sq.value() / k - l * l) / (k - 1) : 0;
        c.noise += var / (b * b + 0.01) / (3 * n);
      }
  c.brightness = (c.ref_mean[0] + c.ref_mean[1] + c.ref_mean[2]) / 3;
  return c;
}

// The reference renders are not part of the project; the test runs where they are.
std::string refs_dir() { return std::string(TRAY_SOURCE_DIR) + "/../shared/refs/"; }

// Means within 2.5% of the reference's brightness; relMSE within twice what tray's noise
// explains plus `allowance` for what RGB and spectral rendering may differ by.
void check_against_reference(const std::string& scene_file, const std::string& ref_file, int factor, int spp, double allowance,
                             bool asymmetric = false) {
  if (!fs::exists(refs_dir() + ref_file)) GTEST_SKIP() << "no reference render at " << refs_dir() + ref_file;
  Image ref = downsample(read_exr(refs_dir() + ref_file), factor);
  std::string path = std::string(TRAY_TEST_DATA) + "/pbrt/" + scene_file;
  PbrtLoad l = parse_scene_pbrt(read_text_file(path), path, false);
  Film f = render_scene(l.scene, ref.width, ref.height, spp);
  Comparison c = compare(f, ref);
  std::printf("%s: tray (%.4f %.4f %.4f), pbrt-v4 (%.4f %.4f %.4f), relMSE %.5f, of which noise %.5f\n", scene_file.c_str(),
              c.mean[0], c.mean[1], c.mean[2], c.ref_mean[0], c.ref_mean[1], c.ref_mean[2], c.rel_mse, c.noise);
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(c.mean[ch], c.ref_mean[ch], 0.025 * c.brightness) << scene_file << " channel " << ch;
  EXPECT_LT(c.rel_mse, 2 * c.noise + allowance) << scene_file << ": noise " << c.noise;
  if (asymmetric) {
    // The comparison can tell a mirrored image.
    Film m(f.width(), f.height());
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) m.at(x, y) = f.at(f.width() - 1 - x, y);
    EXPECT_GT(compare(m, ref).rel_mse, 10 * c.rel_mse) << scene_file;
  }
}

// The white furnace: a diffuse sphere of reflectance 0.8 in a uniform sky of radiance 1 reads 0.8.
TEST(PbrtReference, Furnace) { check_against_reference("furnace.pbrt", "furnace/ref-pbrt-v4-64spp.exr", 4, 16, 0.001); }

// Bitterli's Cornell box: red wall on the left, as in pbrt's image.
TEST(PbrtReference, BitterliCornellBox) {
  check_against_reference("cornell-box-bitterli.pbrt", "cornell-box-bitterli/ref-pbrt-v4-1024spp.exr", 4, 64, 0.002, true);
}

}  // namespace
}  // namespace tray
