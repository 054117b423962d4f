// Ambient occlusion against closed forms: an open plane is 1, an enclosed camera sees 0, and a
// plane under a parallel one at height h, open out to distance d, shows (h/d)^2 (cos^2 of a
// cosine-distributed direction is uniform, and a probe escapes when cos(theta) < h/d).
#include "integrators/ambient_occlusion.h"

#include <gtest/gtest.h>
#include <fmt/core.h>

#include <cmath>

#include "io/scene_json.h"
#include "io/scene_pbrt.h"
#include "test_util.h"

namespace tray {
namespace {

using test::pixel_mean;
using test::render_json;

// A camera 0.5 above the floor y = 0 looking down at it, under a ceiling at y = 1 (both 40
// wide, far wider than the distances probed); `extra` adds to the render settings.
std::string two_planes(const std::string& extra, bool ceiling = true, const std::string& ceiling_material = "m") {
  return fmt::format(R"({{
    "render": {{"resolution": [16, 16], "spp": 64, "seed": 3, "integrator": "ambient_occlusion"{}}},
    "camera": {{"fov": 40, "look_at": {{"eye": [0, 0.5, 0], "target": [0, 0, 0], "up": [0, 0, 1]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": 0.3}}, {{"name": "i", "type": "interface"}}],
    "shapes": [{{"type": "quad", "corner": [-20, 0, -20], "edge_u": [40, 0, 0], "edge_v": [0, 0, 40], "material": "m"}}{}],
    "lights": [{{"type": "infinite", "radiance": 5}}]
  }})",
                     extra, ceiling ? fmt::format(R"(, {{"type": "quad", "corner": [-20, 1, -20], "edge_u": [0, 0, 40], "edge_v": [40, 0, 0], "material": "{}"}})", ceiling_material) : "");
}

// The image's mean and its standard error for samples that are 0 or 1 with mean p.
double image_mean(const Film& f) {
  double sum = 0;
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x) sum += pixel_mean(f, x, y, 0);
  return sum / (f.width() * f.height());
}

TEST(AmbientOcclusion, OpenAndEnclosedSurfaces) {
  // Without the ceiling every probe escapes: exactly 1 in every pixel, whatever the lights.
  const Film open = render_json(two_planes("", false));
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_EQ(pixel_mean(open, x, y, 1), 1.0) << x << "," << y;
  // Inside a sphere, with no limit on the distance, every probe is stopped.
  std::string json = two_planes("", false);
  const std::string floor = R"({"type": "quad")";
  json.replace(json.find(floor), floor.size(), R"({"type": "sphere", "center": [0, 0, 0], "radius": 3, "material": "m"}, {"type": "quad")");
  EXPECT_EQ(image_mean(render_json(json)), 0.0);
}

TEST(AmbientOcclusion, OpenToADistance) {
  for (double d : {1.25, 2.0, 4.0}) {
    const Film f = render_json(two_planes(fmt::format(R"(, "ao_distance": {})", d)));
    const double p = 1 / (d * d), n = 16.0 * 16 * 64;
    EXPECT_NEAR(image_mean(f), p, 5 * std::sqrt(p * (1 - p) / n) + 1e-4) << d;
  }
  // Camera rays cross an interface (the ceiling here, between the camera and the floor, when
  // the camera is above it), which still stops the probes: the floor shows 1/4 at d = 2, where
  // the ceiling's own open side would show 1.
  std::string json = two_planes(R"(, "ao_distance": 2)", true, "i");
  const std::string from = R"("eye": [0, 0.5, 0])";
  json.replace(json.find(from), from.size(), R"("eye": [0, 3, 0])");
  const Film f = render_json(json);
  const double n = 16.0 * 16 * 64;
  EXPECT_NEAR(image_mean(f), 0.25, 5 * std::sqrt(0.25 * 0.75 / n));
  // The depth account measures from the camera, across the interface: 3 to the floor's centre.
  const PathAovs aov = test::camera_ray_aovs(json, 8, 8, ambient_occlusion_li<IndependentSampler>);
  EXPECT_NEAR(aov.depth, 3.0f, 1e-4f);
  EXPECT_EQ(aov.normal, Vec3(0, 1, 0));
  // The distance belongs to this integrator alone.
  std::string path = two_planes(R"(, "ao_distance": 2)");
  path.replace(path.find("\"ambient_occlusion\""), 19, "\"path\"");
  EXPECT_NE(test::input_error_of([&] { render_json(path); }).find("render.ao_distance: used only by the \"ambient_occlusion\" integrator"),
            std::string::npos);
}

TEST(AmbientOcclusion, PbrtIntegrator) {
  const auto dir = test::temp_dir("ao-pbrt");
  const std::string text = R"(LookAt 0 0.5 0  0 0 0  0 0 1
Camera "perspective" "float fov" 40
Film "rgb" "integer xresolution" 16 "integer yresolution" 16
Sampler "independent" "integer pixelsamples" 64
Integrator "ambientocclusion" "float maxdistance" 2 "bool cossample" false
WorldBegin
Shape "bilinearmesh" "point3 P" [-20 0 -20  20 0 -20  -20 0 20  20 0 20]
Shape "bilinearmesh" "point3 P" [-20 1 -20  20 1 -20  -20 1 20  20 1 20]
)";
  PbrtLoad l = parse_scene_pbrt(text, (dir / "ao.pbrt").string(), false);
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  EXPECT_EQ(l.scene.settings.integrator, RenderSettings::Integrator::kAmbientOcclusion);
  EXPECT_EQ(l.scene.settings.ao_distance, 2.0f);
  const Film f = test::render_square(l.scene, 16, 64);
  // Floor under a ceiling 1 above, open to 2: 1/4.
  const double n = 16.0 * 16 * 64;
  EXPECT_NEAR(image_mean(f), 0.25, 5 * std::sqrt(0.25 * 0.75 / n));
  EXPECT_NE(test::input_error_of([&] {
              parse_scene_pbrt("Integrator \"ambientocclusion\" \"float maxdistance\" -1\nWorldBegin\n", (dir / "bad.pbrt").string(), false);
            }),
            "");
}

}  // namespace
}  // namespace tray
