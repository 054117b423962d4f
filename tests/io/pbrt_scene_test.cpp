// What pbrt directives become in the Scene: transforms, attributes, instancing, camera and
// settings, shapes, materials, textures and lights, with the warnings for what is approximated.
#include <gtest/gtest.h>
#include <fmt/core.h>
#include <zlib.h>

#include <cmath>

#include "core/rng.h"
#include "io/image_io.h"
#include "io/pbrt_spectrum.h"
#include "io/pbrt_test_util.h"
#include "io/tensor_writer.h"
#include "materials/measured_test_util.h"
#include "textures/noise.h"
#include "materials/fresnel.h"

namespace tray {
namespace {

using test::PbrtFixture;

struct PbrtScene : PbrtFixture {
  // The world-space centre of the only sphere of a scene made of `world` after WorldBegin.
  Vec3 sphere_centre(const std::string& world, float* radius = nullptr) {
    PbrtLoad l = load("WorldBegin\n" + world);
    EXPECT_EQ(l.scene.shapes.size(), 1u);
    const auto* s = std::get_if<Sphere>(&l.scene.shapes.at(0).geometry);
    EXPECT_NE(s, nullptr);
    if (radius) *radius = s->r;
    return s->c;
  }
};

void expect_near(Vec3 a, Vec3 b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST_F(PbrtScene, DefaultsAreThoseOfPbrt) {
  PbrtLoad l = load("WorldBegin\n");
  const RenderSettings& s = l.scene.settings;
  EXPECT_EQ(s.width, 1280);
  EXPECT_EQ(s.height, 720);
  EXPECT_EQ(s.spp, 16);
  EXPECT_EQ(s.max_depth, 5);
  EXPECT_EQ(l.scene.camera_desc.fov, 90.0f);
  EXPECT_TRUE(l.warnings.empty());
}

TEST_F(PbrtScene, TransformsPostMultiply) {
  // The last transform applies first: scale, then translate.
  expect_near(sphere_centre("Translate 1 2 3\nScale 2 2 2\nShape \"sphere\""), Vec3(1, 2, 3));
  float r;
  sphere_centre("Translate 1 2 3\nScale 2 2 2\nShape \"sphere\" \"float radius\" 0.5", &r);
  EXPECT_FLOAT_EQ(r, 1.0f);
  expect_near(sphere_centre("Scale 2 2 2\nTranslate 1 0 0\nShape \"sphere\""), Vec3(2, 0, 0));
  // Rotate by 90 degrees about z takes +x to +y.
  expect_near(sphere_centre("Rotate 90 0 0 1\nTranslate 1 0 0\nShape \"sphere\""), Vec3(0, 1, 0));
  // Transform gives the matrix column by column; ConcatTransform multiplies.
  expect_near(sphere_centre("Transform [1 0 0 0 0 1 0 0 0 0 1 0 4 5 6 1]\nShape \"sphere\""), Vec3(4, 5, 6));
  expect_near(sphere_centre("Translate 1 0 0\nConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 2 0 1]\nShape \"sphere\""), Vec3(1, 2, 0));
  expect_near(sphere_centre("Translate 1 0 0\nIdentity\nShape \"sphere\""), Vec3(0, 0, 0));
  // LookAt is pbrt's world-to-camera transform, with the camera's +x = up x view direction:
  // seen from (0, 0, 5) looking at the origin, the origin is 5 ahead and +x world is on the left.
  expect_near(sphere_centre("LookAt 0 0 5  0 0 0  0 1 0\nShape \"sphere\""), Vec3(0, 0, 5));
  expect_near(sphere_centre("LookAt 0 0 5  0 0 0  0 1 0\nTranslate 1 2 0\nShape \"sphere\""), Vec3(-1, 2, 5));
}

TEST_F(PbrtScene, ActiveTransformTracksTheEndOfTheShutter) {
  // Transforms given for the end time only move the shape during the exposure: tray keeps the
  // start transform and says so.
  PbrtLoad l = load("WorldBegin\nActiveTransform EndTime\nTranslate 1 0 0\nActiveTransform All\nTranslate 0 2 0\nShape \"sphere\"");
  expect_near(std::get<Sphere>(l.scene.shapes.at(0).geometry).c, Vec3(0, 2, 0));
  EXPECT_NE(warning(l, "scene.pbrt:6: warning: Shape \"sphere\": motion blur is not supported"), "");
  PbrtLoad t = load("TransformTimes 0 1\nWorldBegin");
  EXPECT_NE(warning(t, "scene.pbrt:1: warning: TransformTimes"), "");
  EXPECT_NE(error("ActiveTransform Sometimes"), "");
}

TEST_F(PbrtScene, CoordinateSystems) {
  expect_near(sphere_centre("Translate 3 0 0\nCoordinateSystem \"here\"\nIdentity\nCoordSysTransform \"here\"\nShape \"sphere\""),
              Vec3(3, 0, 0));
  // "camera" is the camera's frame: a sphere there sits at the eye.
  PbrtLoad l = load("LookAt 1 2 3  0 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\nCoordSysTransform \"camera\"\nShape \"sphere\"");
  expect_near(std::get<Sphere>(l.scene.shapes[0].geometry).c, Vec3(1, 2, 3));
  PbrtLoad u = load("WorldBegin\nCoordSysTransform \"nowhere\"\n");
  EXPECT_NE(warning(u, "scene.pbrt:2: warning: CoordSysTransform: no coordinate system named \"nowhere\""), "");
}

TEST_F(PbrtScene, AttributesSaveAndRestoreTheState) {
  PbrtLoad l = load(R"(WorldBegin
AttributeBegin
  Translate 1 0 0
  Material "diffuse" "rgb reflectance" [0.1 0.2 0.3]
  Shape "sphere"
AttributeEnd
Shape "sphere"
TransformBegin
  Translate 0 5 0
TransformEnd
Shape "sphere"
AttributeEnd
)");
  ASSERT_EQ(l.scene.shapes.size(), 3u);
  expect_near(std::get<Sphere>(l.scene.shapes[0].geometry).c, Vec3(1, 0, 0));
  expect_near(std::get<Sphere>(l.scene.shapes[1].geometry).c, Vec3(0, 0, 0));
  expect_near(std::get<Sphere>(l.scene.shapes[2].geometry).c, Vec3(0, 0, 0));
  const auto& m0 = l.scene.materials[l.scene.shapes[0].material];
  const auto& m1 = l.scene.materials[l.scene.shapes[1].material];
  EXPECT_EQ(std::get<Lambertian>(m0.component(0).brdf).albedo, Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(std::get<Lambertian>(m1.component(0).brdf).albedo, Rgb(0.5f)) << "pbrt's default material";
  EXPECT_NE(warning(l, "scene.pbrt:12: warning: AttributeEnd without a matching AttributeBegin"), "");
}

TEST_F(PbrtScene, AttributeDirectiveGivesDefaults) {
  float r;
  sphere_centre("Attribute \"shape\" \"float radius\" 3\nShape \"sphere\"", &r);
  EXPECT_FLOAT_EQ(r, 3.0f);
  sphere_centre("Attribute \"shape\" \"float radius\" 3\nShape \"sphere\" \"float radius\" 2", &r);
  EXPECT_FLOAT_EQ(r, 2.0f);
  EXPECT_NE(error("WorldBegin\nAttribute \"camera\" \"float fov\" 3"), "");
}

TEST_F(PbrtScene, AttributeDefaultsAreSharedByTheSavedStatesAndChangedOnACopy) {
  // Each AttributeBegin saves the state; the defaults are shared, not copied, so that large
  // ones saved many times cost nothing, yet a change inside a block stays inside it.
  std::string nested;
  for (int i = 0; i < 10000; ++i) nested += "AttributeBegin\n";
  PbrtLoad l = load("WorldBegin\nAttribute \"shape\" \"float radius\" 2\n"
                    "AttributeBegin\n  Attribute \"shape\" \"float radius\" 3\n  Shape \"sphere\"\nAttributeEnd\n"
                    "Shape \"sphere\"\n"
                    "ObjectBegin \"o\"\n  Shape \"sphere\"\nObjectEnd\nAttribute \"shape\" \"float radius\" 4\nObjectInstance \"o\"\n" +
                    nested + "Shape \"sphere\"\n");
  ASSERT_EQ(l.scene.shapes.size(), 4u);
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.shapes[0].geometry).r, 3.0f);
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.shapes[1].geometry).r, 2.0f);
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.shapes[3].geometry).r, 2.0f) << "the defaults when the object was defined";
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.shapes[2].geometry).r, 4.0f);
}

TEST_F(PbrtScene, ReverseOrientationAndMirrors) {
  // A triangle facing +z; ReverseOrientation turns it over; a mirror alone does not.
  auto normal = [&](const std::string& pre) {
    PbrtLoad l = load("WorldBegin\n" + pre + "\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0]");
    return normalize(std::get<Triangle>(l.scene.shapes.at(0).geometry).face_normal());
  };
  expect_near(normal(""), Vec3(0, 0, 1));
  expect_near(normal("ReverseOrientation"), Vec3(0, 0, -1));
  expect_near(normal("Scale 1 1 -1"), Vec3(0, 0, -1));  // the mirrored triangle still faces its object-space +z
  expect_near(normal("Scale -1 1 1"), Vec3(0, 0, 1));
  expect_near(normal("Scale -1 1 1 ReverseOrientation"), Vec3(0, 0, -1));
  // Spheres: outward, inward under ReverseOrientation, and inward under a mirror (as pbrt flips
  // quadrics' normals for transforms that swap handedness).
  auto flip = [&](const std::string& pre) {
    return std::get<Sphere>(load("WorldBegin\n" + pre + "\nShape \"sphere\"").scene.shapes.at(0).geometry).flip;
  };
  EXPECT_FALSE(flip(""));
  EXPECT_TRUE(flip("ReverseOrientation"));
  EXPECT_TRUE(flip("Scale -1 1 1"));
  // Discs face +z in object space.
  PbrtLoad d = load("WorldBegin\nRotate 90 1 0 0\nShape \"disk\" \"float height\" 2 \"float radius\" 3");
  const Disc& disc = std::get<Disc>(d.scene.shapes.at(0).geometry);
  expect_near(disc.c, Vec3(0, -2, 0));
  expect_near(disc.frame.n, Vec3(0, -1, 0));
  EXPECT_FLOAT_EQ(disc.r, 3.0f);
}

TEST_F(PbrtScene, ObjectInstancesShareTheirObject) {
  PbrtLoad l = load(R"(WorldBegin
ObjectBegin "ball"
  Translate 0 1 0
  Shape "sphere" "float radius" 0.5
  Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 1 1 0 0 1 0] "integer indices" [0 1 2 0 2 3]
ObjectEnd
ObjectBegin "unused"
  Shape "sphere"
ObjectEnd
ObjectBegin "once"
  Shape "sphere" "float radius" 0.25
ObjectEnd
Shape "disk"
AttributeBegin
  Translate 10 0 0
  ObjectInstance "ball"
AttributeEnd
Scale 2 2 2
ObjectInstance "ball"
ObjectInstance "once"
Rotate 90 0 0 1
Scale 1 1 3
ObjectInstance "ball"
)");
  // The object is built once, in its own space (with the transform inside its definition), and
  // placed three times; an object never instanced is not built; one instanced once is built in
  // place, as world shapes (here a sphere of radius 0.25 scaled by 2).
  ASSERT_EQ(l.scene.shapes.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<Disc>(l.scene.shapes[0].geometry)) << "the definition itself adds nothing";
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.shapes[1].geometry).r, 0.5f);
  ASSERT_EQ(l.scene.objects.size(), 1u);
  const Object& ball = l.scene.objects[0];
  EXPECT_EQ(ball.name, "ball");
  ASSERT_EQ(ball.shapes.size(), 1u);
  ASSERT_EQ(ball.meshes.size(), 1u);
  expect_near(std::get<Sphere>(ball.shapes[0].geometry).c, Vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(std::get<Sphere>(ball.shapes[0].geometry).r, 0.5f);
  expect_near(ball.meshes[0].geom.positions[1], Vec3(1, 1, 0));
  ASSERT_EQ(l.scene.instances.size(), 3u);
  for (const Instance& in : l.scene.instances) EXPECT_EQ(in.object, 0u);
  expect_near(l.scene.instances[0].to_world.point(Vec3(0, 1, 0)), Vec3(10, 1, 0));
  expect_near(l.scene.instances[1].to_world.point(Vec3(0, 1, 0)), Vec3(0, 2, 0));
  expect_near(l.scene.instances[1].to_world.vector(Vec3(0.5f, 0, 0)), Vec3(1, 0, 0));
  // The third: scaled by 2 (x, y), 6 (z), then turned a quarter about z.
  expect_near(l.scene.instances[2].to_world.point(Vec3(1, 1, 1)), Vec3(-2, 2, 6));
  expect_near(l.scene.instances[2].to_object.point(Vec3(-2, 2, 6)), Vec3(1, 1, 1));
  // A ray down onto the second instance's sphere meets it at the top, radius 1 around (0, 2, 0).
  l.scene.prepare();
  Hit h;
  Ray r{Vec3(0, 10, 0), Vec3(0, -1, 0), kInfinity};
  ASSERT_TRUE(l.scene.intersect(r, h));
  EXPECT_NEAR(r.at(h.t).y, 3.0f, 1e-4f);
  expect_near(l.scene.resolve(r, h).sp.ng, Vec3(0, 1, 0));
  EXPECT_NE(error("WorldBegin\nObjectInstance \"none\""), "");
  EXPECT_NE(error("WorldBegin\nObjectBegin \"a\"\nObjectBegin \"b\""), "");
  // Area lights do not carry into instances (as in pbrt).
  PbrtLoad e = load("WorldBegin\nObjectBegin \"lamp\"\nAreaLightSource \"diffuse\"\nShape \"sphere\"\nObjectEnd\nObjectInstance \"lamp\"");
  EXPECT_TRUE(e.scene.lights.empty());
  EXPECT_NE(warning(e, "scene.pbrt:4: warning: area lights in object instances"), "");
}

TEST_F(PbrtScene, AnObjectDefinedAgainServesTheInstancesAfterIt) {
  PbrtLoad l = load(R"(WorldBegin
ObjectBegin "o"
  Shape "sphere" "float radius" 1
ObjectEnd
ObjectInstance "o"
Translate 3 0 0
ObjectInstance "o"
ObjectBegin "o"
  Shape "sphere" "float radius" 2
ObjectEnd
ObjectInstance "o"
Translate 3 0 0
ObjectInstance "o"
ObjectBegin "empty"
ObjectEnd
ObjectInstance "empty"
)");
  ASSERT_EQ(l.scene.objects.size(), 2u);
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.objects[0].shapes.at(0).geometry).r, 1.0f);
  EXPECT_FLOAT_EQ(std::get<Sphere>(l.scene.objects[1].shapes.at(0).geometry).r, 2.0f);
  ASSERT_EQ(l.scene.instances.size(), 4u);
  const uint32_t objects[] = {0, 0, 1, 1};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(l.scene.instances[i].object, objects[i]) << i;
  expect_near(l.scene.instances[3].to_world.point(Vec3(0.0f)), Vec3(6, 0, 0));
  EXPECT_NE(warning(l, "object \"o\" is defined again"), "");
  EXPECT_TRUE(l.scene.shapes.empty()) << "an empty object places nothing";
}

TEST_F(PbrtScene, DirectivesInTheWrongBlockAreErrors) {
  EXPECT_EQ(error("Shape \"sphere\""), path("scene.pbrt") + ":1:1: error: Shape is only allowed after WorldBegin");
  EXPECT_EQ(error("WorldBegin\n Camera \"perspective\""), path("scene.pbrt") + ":2:2: error: Camera is not allowed after WorldBegin");
  EXPECT_EQ(error("WorldBegin\nNamedMaterial \"x\""), path("scene.pbrt") + ":2:1: error: NamedMaterial: no material named \"x\"");
}

TEST_F(PbrtScene, UnknownAndUnusedThingsAreWarningsWithTheirLine) {
  PbrtLoad l = load("WorldBegin\nShape \"sphere\"\n  \"float radius\" 1 \"float wobble\" 2\nShape \"hyperboloid\" \"point3 p1\" [0 0 0]\n");
  EXPECT_EQ(warning(l, "wobble"), path("scene.pbrt") + ":3: warning: Shape \"sphere\": parameter \"float wobble\" is not supported and was ignored");
  EXPECT_EQ(warning(l, "hyperboloid"), path("scene.pbrt") + ":4: warning: Shape \"hyperboloid\" is not supported and was left out");
  EXPECT_EQ(l.scene.shapes.size(), 1u);
}

TEST_F(PbrtScene, CameraAndSettings) {
  PbrtLoad l = load(R"(LookAt 0 0 0  0 0 1  0 1 0
Camera "perspective" "float fov" 30 "float lensradius" 0.1 "float focaldistance" 4
Film "rgb" "integer xresolution" 320 "integer yresolution" 200 "string filename" "out.exr"
Sampler "independent" "integer pixelsamples" 8 "integer seed" 7
Integrator "path" "integer maxdepth" 3
PixelFilter "box"
Accelerator "kdtree" "integer maxprims" 4
WorldBegin)");
  const CameraDesc& c = l.scene.camera_desc;
  EXPECT_FLOAT_EQ(c.fov, 30.0f);
  EXPECT_FLOAT_EQ(c.lens_radius, 0.1f);
  EXPECT_FLOAT_EQ(c.focus_distance, 4.0f);
  EXPECT_EQ(l.scene.settings.width, 320);
  EXPECT_EQ(l.scene.settings.height, 200);
  EXPECT_EQ(l.scene.settings.spp, 8);
  EXPECT_EQ(l.scene.settings.seed, 7u);
  EXPECT_EQ(l.scene.settings.max_depth, 3);
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  // Stratified samplers take xsamples * ysamples; others warn that only the noise differs.
  PbrtLoad s = load("Sampler \"stratified\" \"integer xsamples\" 3 \"integer ysamples\" 5\nWorldBegin");
  EXPECT_EQ(s.scene.settings.spp, 15);
  PbrtLoad z = load("Sampler \"zsobol\" \"integer pixelsamples\" 32\nIntegrator \"bdpt\" \"integer maxdepth\" 7\nPixelFilter \"gaussian\"\nWorldBegin");
  EXPECT_EQ(z.scene.settings.spp, 32);
  EXPECT_EQ(z.scene.settings.max_depth, 7);
  EXPECT_EQ(z.scene.settings.sampler, SamplerKind::kSobol);
  EXPECT_EQ(s.scene.settings.sampler, SamplerKind::kStratified);
  EXPECT_EQ(l.scene.settings.sampler, SamplerKind::kIndependent);
  EXPECT_NE(warning(z, "scene.pbrt:1: warning: Sampler \"zsobol\": tray uses its padded Sobol sampler"), "");
  EXPECT_NE(warning(z, "scene.pbrt:2: warning: Integrator \"bdpt\" is not supported"), "");
  EXPECT_EQ(warning(z, "PixelFilter"), "");
  PbrtLoad r = load("Integrator \"volpath\" \"bool regularize\" true\nWorldBegin");
  EXPECT_NE(warning(r, "path regularization is not supported"), "");
  // The light sampler: pbrt's default is its BVH, as tray's.
  EXPECT_EQ(l.scene.settings.light_selection, LightSelection::kBvh);
  for (auto [name, selection] : {std::pair{"bvh", LightSelection::kBvh}, {"power", LightSelection::kPower},
                                 {"uniform", LightSelection::kUniform}, {"exhaustive", LightSelection::kBvh}}) {
    PbrtLoad ls = load(fmt::format("Integrator \"path\" \"string lightsampler\" \"{}\"\nWorldBegin", name));
    EXPECT_EQ(ls.scene.settings.light_selection, selection) << name;
    EXPECT_EQ(ls.warnings.empty(), std::string(name) != "exhaustive") << name;
  }
  EXPECT_NE(warning(load("Integrator \"path\" \"string lightsampler\" \"magic\"\nWorldBegin"), "unknown lightsampler \"magic\""), "");
  EXPECT_NE(error("Film \"rgb\" \"integer xresolution\" 0\nWorldBegin"), "");
}

// Pixel filters with pbrt-v4's parameters and defaults; without a PixelFilter, pbrt's Gaussian.
TEST_F(PbrtScene, PixelFilters) {
  EXPECT_EQ(load("WorldBegin").scene.settings.filter.kind, FilterKind::kGaussian);
  EXPECT_EQ(load("WorldBegin").scene.settings.filter.radius.x, 1.5f);
  PbrtLoad g = load("PixelFilter \"gaussian\" \"float xradius\" 2 \"float sigma\" 0.7\nWorldBegin");
  EXPECT_EQ(g.scene.settings.filter.kind, FilterKind::kGaussian);
  EXPECT_EQ(g.scene.settings.filter.radius.x, 2.0f);
  EXPECT_EQ(g.scene.settings.filter.radius.y, 1.5f);
  EXPECT_EQ(g.scene.settings.filter.sigma, 0.7f);
  PbrtLoad m = load("PixelFilter \"mitchell\" \"float B\" 0.5 \"float C\" 0.25\nWorldBegin");
  EXPECT_EQ(m.scene.settings.filter.kind, FilterKind::kMitchell);
  EXPECT_EQ(m.scene.settings.filter.radius.x, 2.0f);
  EXPECT_EQ(m.scene.settings.filter.b, 0.5f);
  EXPECT_EQ(m.scene.settings.filter.c, 0.25f);
  PbrtLoad l = load("PixelFilter \"sinc\" \"float tau\" 2\nWorldBegin");
  EXPECT_EQ(l.scene.settings.filter.kind, FilterKind::kLanczos);
  EXPECT_EQ(l.scene.settings.filter.radius.y, 4.0f);
  EXPECT_EQ(l.scene.settings.filter.tau, 2.0f);
  PbrtLoad t = load("PixelFilter \"triangle\"\nWorldBegin");
  EXPECT_EQ(t.scene.settings.filter.kind, FilterKind::kTriangle);
  EXPECT_EQ(t.scene.settings.filter.radius.x, 2.0f);
  PbrtLoad b = load("PixelFilter \"box\"\nWorldBegin");
  EXPECT_EQ(b.scene.settings.filter.kind, FilterKind::kBox);
  EXPECT_EQ(b.scene.settings.filter.radius.x, 0.5f);
  for (const auto* w : {&g, &m, &l, &t, &b}) EXPECT_TRUE(w->warnings.empty()) << w->warnings[0];
  // A parameter of another filter is not used, and says so.
  EXPECT_NE(warning(load("PixelFilter \"box\" \"float sigma\" 1\nWorldBegin"), "\"float sigma\" is not supported"), "");
  EXPECT_EQ(error("PixelFilter \"lanczos\"\nWorldBegin"),
            path("scene.pbrt") + ":1:1: error: unknown filter \"lanczos\" (expected box, gaussian, mitchell, sinc or triangle)");
  EXPECT_NE(error("PixelFilter \"gaussian\" \"float xradius\" 0\nWorldBegin").find("\"xradius\" 0 is out of range"), std::string::npos);
  EXPECT_NE(error("PixelFilter \"gaussian\" \"float sigma\" -1\nWorldBegin").find("\"sigma\" -1 is out of range"), std::string::npos);
}

// cropwindow and pixelbounds, read as pbrt-v4 reads them: clamped to the image, each pair in
// either order, the window's edges rounded up to pixels; pixel bounds win over a window.
TEST_F(PbrtScene, CropWindowsAndPixelBounds) {
  const std::string film = "Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 50 ";
  PbrtLoad w = load(film + "\"float cropwindow\" [0.6 0.25 -1 0.5]\nWorldBegin");
  EXPECT_EQ(w.scene.settings.crop_window, (std::array<double, 4>{0.25, 0.6, 0, 0.5}));
  EXPECT_FALSE(w.scene.settings.pixel_bounds);
  EXPECT_EQ(render_bounds(w.scene.settings), (PixelBounds{25, 60, 0, 25}));
  EXPECT_TRUE(w.warnings.empty()) << w.warnings[0];
  PbrtLoad r = load(film + "\"float cropwindow\" [0.101 0.2 0.31 0.4]\nWorldBegin");
  EXPECT_EQ(render_bounds(r.scene.settings), (PixelBounds{11, 20, 16, 20}));  // ceil(10.1), ceil(15.5)
  PbrtLoad b = load(film + "\"integer pixelbounds\" [90 10 40 200]\nWorldBegin");
  EXPECT_EQ(render_bounds(b.scene.settings), (PixelBounds{10, 90, 40, 50}));
  PbrtLoad both = load(film + "\"float cropwindow\" [0 0.5 0 0.5] \"integer pixelbounds\" [1 2 3 4]\nWorldBegin");
  EXPECT_EQ(render_bounds(both.scene.settings), (PixelBounds{1, 2, 3, 4}));
  EXPECT_NE(warning(both, "both cropwindow and pixelbounds are given; pixelbounds is used"), "");
  EXPECT_EQ(error(film + "\"integer pixelbounds\" [100 120 0 50]\nWorldBegin"),
            path("scene.pbrt") + ":1:63: error: the pixel bounds [100 120 0 50] hold no pixel of the 100x50 image");
  EXPECT_NE(error(film + "\"float cropwindow\" [0.5 0.5 0 1]\nWorldBegin").find("the crop window [0.5 0.5 0 1] holds no pixel"), std::string::npos);
  EXPECT_NE(error(film + "\"integer pixelbounds\" [1 2 3]\nWorldBegin").find("pixelbounds: expected 4 integers"), std::string::npos);
}

// The film's filename is where the image goes without -o; a format tray does not write is a
// warning, and the default stays.
TEST_F(PbrtScene, TheFilmsFilenameIsTheDefaultOutput) {
  PbrtLoad none = load("Film \"rgb\"\nWorldBegin");
  EXPECT_EQ(none.scene.settings.output, "");
  PbrtLoad png = load("Film \"rgb\" \"string filename\" \"images/box.PNG\"\nWorldBegin");
  EXPECT_EQ(png.scene.settings.output, "images/box.PNG");
  EXPECT_TRUE(png.warnings.empty()) << png.warnings[0];
  PbrtLoad qoi = load("Film \"rgb\" \"string filename\" \"box.qoi\"\nWorldBegin");
  EXPECT_EQ(qoi.scene.settings.output, "");
  EXPECT_NE(warning(qoi, "tray does not write images like \"box.qoi\""), "");
}

// The film's colour space is that of the linear outputs (io/tonemap.h); an unknown one is an
// error.
TEST_F(PbrtScene, TheFilmsColourSpaceIsTheOutputs) {
  PbrtLoad srgb = load("Film \"rgb\" \"string colorspace\" \"srgb\"\nWorldBegin");
  EXPECT_TRUE(srgb.warnings.empty());
  EXPECT_EQ(srgb.scene.settings.display.space, OutputSpace::kSrgb);
  PbrtLoad aces = load("Film \"rgb\" \"string colorspace\" \"aces2065-1\"\nWorldBegin");
  EXPECT_TRUE(aces.warnings.empty()) << aces.warnings[0];
  EXPECT_EQ(aces.scene.settings.display.space, OutputSpace::kAces2065);
  EXPECT_NE(error("Film \"rgb\" \"string colorspace\" \"prophoto\"\nWorldBegin").find("unknown colour space \"prophoto\""), std::string::npos);
}

TEST_F(PbrtScene, OrthographicAndSphericalCameras) {
  // The window spans [-2, 2] in camera space, which the camera transform scales by 3.
  PbrtLoad l = load("Scale 3 3 3\nCamera \"orthographic\" \"float screenwindow\" [-2 2 -2 2] \"float lensradius\" 0.1\n"
                    "Film \"rgb\" \"integer xresolution\" 64 \"integer yresolution\" 64\nWorldBegin");
  const CameraDesc& c = l.scene.camera_desc;
  EXPECT_EQ(c.projection, Projection::kOrthographic);
  EXPECT_NEAR(c.view_size, 4.0f / 3, 1e-5f);
  EXPECT_NEAR(c.lens_radius, 0.1f / 3, 1e-6f);
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  // A perspective camera's lens and focus distance are scaled alike.
  PbrtLoad p = load("Scale 2 2 2\nCamera \"perspective\" \"float lensradius\" 0.1 \"float focaldistance\" 5\nWorldBegin");
  EXPECT_NEAR(p.scene.camera_desc.lens_radius, 0.05f, 1e-6f);
  EXPECT_NEAR(p.scene.camera_desc.focus_distance, 2.5f, 1e-5f);
  PbrtLoad s = load("Camera \"spherical\"\nWorldBegin");
  EXPECT_EQ(s.scene.camera_desc.projection, Projection::kSpherical);
  EXPECT_EQ(s.scene.camera_desc.mapping, SphericalMapping::kEqualArea);  // pbrt's default
  EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
  PbrtLoad e = load("Camera \"spherical\" \"string mapping\" \"equirectangular\"\nWorldBegin");
  EXPECT_EQ(e.scene.camera_desc.mapping, SphericalMapping::kEquirectangular);
  EXPECT_NE(error("Camera \"spherical\" \"string mapping\" \"cube\"\nWorldBegin").find("unknown mapping \"cube\""), std::string::npos);
}

TEST_F(PbrtScene, ExposureScalesTheLights) {
  PbrtLoad l = load("Camera \"perspective\" \"float shutterclose\" 0.5\nFilm \"rgb\" \"float iso\" 400\nWorldBegin\n"
                    "LightSource \"point\" \"rgb I\" [1 2 3]");
  EXPECT_EQ(std::get<PointLight>(l.scene.lights.at(0)).intensity, Rgb(2, 4, 6));
}

TEST_F(PbrtScene, Shapes) {
  PbrtLoad l = load(R"(WorldBegin
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 1 1 0 0 1 0] "integer indices" [0 1 2 0 2 3]
  "normal N" [0 0 1 0 0 1 0 0 1 0 0 1] "point2 uv" [0 0 1 0 1 1 0 1]
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "point2 uv" [0 0 1 0 0 1]
Shape "bilinearmesh" "point3 P" [0 0 0 2 0 0 0 3 0 2 3 0]
Shape "bilinearmesh" "point3 P" [0 0 0 1 0 0 0 1 0 1 1 1]
Shape "loopsubdiv" "integer levels" 2 "point3 P" [1 1 1 -1 -1 1 -1 1 -1 1 -1 -1] "integer indices" [0 1 2 0 3 1 0 2 3 1 3 2]
Shape "sphere" "float zmax" 0.5
Shape "disk" "float innerradius" 0.5
Shape "cylinder"
)");
  ASSERT_EQ(l.scene.shapes.size(), 2u);
  ASSERT_EQ(l.scene.meshes.size(), 6u);
  const Mesh& quad = l.scene.meshes[0];
  EXPECT_EQ(quad.geom.triangle_count(), 2u);
  EXPECT_EQ(quad.geom.normals.size(), 4u);
  EXPECT_EQ(quad.geom.uvs.size(), 4u);
  const Triangle& t = std::get<Triangle>(l.scene.shapes[0].geometry);
  EXPECT_EQ(t.t[2].y, 1.0f);
  EXPECT_FALSE(t.has_normals);
  const Quad& q = std::get<Quad>(l.scene.shapes[1].geometry);
  EXPECT_FLOAT_EQ(q.area(), 6.0f);
  expect_near(q.n, Vec3(0, 0, 1));
  EXPECT_EQ(l.scene.meshes[1].geom.triangle_count(), 2u) << "a twisted patch becomes two triangles";
  // Loop subdivision of a tetrahedron: 4 * 4^2 triangles, smooth normals, pulled toward the centre.
  const Mesh& loop = l.scene.meshes[2];
  EXPECT_EQ(loop.geom.triangle_count(), 64u);
  EXPECT_EQ(loop.geom.normals.size(), loop.geom.positions.size());
  for (Vec3 p : loop.geom.positions) EXPECT_LT(length(p), std::sqrt(3.0f));
  for (size_t i = 3; i < 6; ++i) EXPECT_GT(l.scene.meshes[i].geom.triangle_count(), 16u);
  EXPECT_NE(warning(l, "partial spheres are not supported"), "");
  EXPECT_NE(warning(l, "annuli and partial discs"), "");
  EXPECT_NE(warning(l, "tray has no cylinders"), "");
}

TEST_F(PbrtScene, TessellatedSphereKeepsItsSizeAndFacesOutward) {
  PbrtLoad l = load("WorldBegin\nScale 1 2 1\nShape \"sphere\"");
  ASSERT_EQ(l.scene.meshes.size(), 1u);
  const Mesh& m = l.scene.meshes[0];
  float ymax = 0;
  for (Vec3 p : m.geom.positions) ymax = std::max(ymax, p.y);
  EXPECT_NEAR(ymax, 2.0f, 1e-5f);
  for (uint32_t f = 0; f < m.geom.triangle_count(); ++f) {
    Vec3 a, b, c;
    m.vertices(f, a, b, c);
    EXPECT_GT(dot(cross(b - a, c - a), a + b + c), 0) << "triangle " << f << " faces inward";
  }
}

// Curves become tubes (flat and cylinder) and ribbons, the tubes of one material one mesh and
// its ribbons another; emitting curves keep meshes of their own. Their parameters are checked as pbrt checks them.
TEST_F(PbrtScene, CurvesBecomeMeshes) {
  PbrtLoad l = load(R"(WorldBegin
Material "diffuse"
Shape "curve" "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0] "float width" 0.5
Shape "curve" "string type" "cylinder" "string basis" "bspline" "integer degree" 2 "point3 P" [0 0 1  1 0 1  2 1 1  3 0 1] "float width0" 0.2 "float width1" 0.1
Shape "curve" "string type" "ribbon" "point3 P" [0 0 2  1 0 2  2 0 2  3 0 2] "normal N" [0 0 1  0 1 0] "integer splitdepth" 5
Material "conductor"
Translate 0 5 0
Shape "curve" "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [1 1 1]
  Shape "curve" "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0]
AttributeEnd
)");
  ASSERT_EQ(l.scene.meshes.size(), 4u) << "tubes and ribbons of each material, and the emitter's own";
  ASSERT_EQ(l.scene.lights.size(), 1u);
  // Added as they come for emitters, at the end for the others (by material, tubes first).
  const Mesh& light = l.scene.meshes[0];
  const Mesh& diffuse = l.scene.meshes[1];
  const Mesh& ribbon = l.scene.meshes[2];
  const Mesh& conductor = l.scene.meshes[3];
  EXPECT_EQ(light.light, 0);
  EXPECT_NE(diffuse.material, conductor.material);
  EXPECT_EQ(ribbon.material, diffuse.material);
  EXPECT_TRUE(diffuse.geom.fibres && conductor.geom.fibres && light.geom.fibres);
  EXPECT_FALSE(ribbon.geom.fibres);
  // A straight tube is one piece of 12 triangles; the bent B-spline more; the ribbon's
  // straight segment turns its normal, not its tangent: one piece, 2 triangles.
  EXPECT_EQ(conductor.geom.triangle_count(), 12u);
  EXPECT_GT(diffuse.geom.triangle_count(), 12u + 12u);
  EXPECT_EQ(ribbon.geom.triangle_count(), 2u);
  // Width 1 by default: the hexagon's corners at 0.5 (pi / 6) / sin(pi / 6) from the axis,
  // which the transform moved to y = 5.
  for (Vec3 p : conductor.geom.positions) EXPECT_NEAR(std::hypot(p.y - 5, p.z), 0.5f * 1.0471976f, 1e-4f);
  EXPECT_NE(warning(l, "each flat curve becomes a tube of 6 sides"), "");
  EXPECT_NE(warning(l, "each ribbon becomes a strip"), "");
  EXPECT_EQ(warning(l, "splitdepth"), "") << "read, not reported unused";

  EXPECT_NE(error("WorldBegin\nShape \"curve\"").find("\"point3 P\" is required"), std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0 4 0 0]").find("5 control points do not make Bézier segments of degree 3"),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"string basis\" \"bspline\" \"point3 P\" [0 0 0 1 0 0 2 0 0]").find("too few for a B-spline of degree 3"),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"integer degree\" 4 \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0 4 0 0]").find("scene.pbrt:2:15: error: Shape \"curve\": degree 4 is not supported"),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"string type\" \"tube\" \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0]").find("unknown type \"tube\""),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"string basis\" \"hermite\" \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0]").find("unknown basis \"hermite\""),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"float width\" -1 \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0]").find("the widths must be positive"),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"string type\" \"ribbon\" \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0]").find("needs 2 normals \"N\""),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"curve\" \"string type\" \"ribbon\" \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0] \"normal N\" [0 0 0 0 0 1]")
                .find("a normal has no direction"),
            std::string::npos);
  PbrtLoad n = load("WorldBegin\nShape \"curve\" \"point3 P\" [0 0 0 1 0 0 2 0 0 3 0 0] \"normal N\" [0 0 1 0 0 1]");
  EXPECT_NE(warning(n, "normals \"N\" only orient ribbons"), "");
  // A tube's triangles and normals face out (its inside is what fibres pass), under a mirroring
  // transform and a reversed orientation too; an emitting one's normals turn with
  // ReverseOrientation (the side it lights).
  PbrtLoad m = load(R"(WorldBegin
Scale -1 1 1
ReverseOrientation
Shape "curve" "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0]
AreaLightSource "diffuse" "rgb L" [1 1 1]
Shape "curve" "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0]
)");
  ASSERT_EQ(m.scene.meshes.size(), 2u);
  for (const Mesh& mesh : m.scene.meshes) {
    const bool emits = mesh.light >= 0;
    EXPECT_EQ(mesh.geom.fibres, !emits);
    for (uint32_t f = 0; f < mesh.geom.triangle_count(); ++f) {
      Vec3 a, b, c;
      mesh.vertices(f, a, b, c);
      const Vec3 centre = (a + b + c) / 3.0f, out(0, centre.y, centre.z);
      if (!emits) {
        EXPECT_GT(dot(cross(b - a, c - a), out), 0) << "triangle " << f;
      }
      const Vec3 n = mesh.geom.normals[mesh.geom.indices[3 * f]];
      EXPECT_EQ(dot(n, out) > 0, !emits) << "normal of triangle " << f;
    }
  }
}

// Hair: its colour (given, or that of its absorption, given or made of melanin) under a
// rough coat; pbrt's mapping from colour to absorption (Chiang et al. 2016, eq. 9) undoes it.
TEST_F(PbrtScene, MeasuredReadsTheRglTensorFile) {
  // pbrt-v4's "measured" material: its file, relative to the scene's folder, read once for
  // every material that names it; a missing or damaged file is an error that names it.
  const std::vector<uint8_t> bytes = measured_test::Ggx{}.file();
  std::filesystem::create_directories(dir / "brdfs");
  tensor_test::write(path("brdfs/ggx.bsdf"), bytes);
  PbrtLoad l = load(R"(WorldBegin
Material "measured" "string filename" "brdfs/ggx.bsdf"
Shape "sphere"
MakeNamedMaterial "again" "string type" "measured" "string filename" "brdfs/../brdfs/ggx.bsdf"
NamedMaterial "again"
Shape "sphere"
)");
  ASSERT_EQ(l.scene.materials.size(), 2u);
  const auto& a = std::get<Measured>(l.scene.materials[0].component(0).brdf);
  const auto& b = std::get<Measured>(l.scene.materials[1].component(0).brdf);
  ASSERT_NE(a.data, nullptr);
  EXPECT_EQ(a.data, b.data);
  EXPECT_TRUE(a.data->isotropic);
  EXPECT_FALSE(l.scene.materials[0].is_anisotropic());
  EXPECT_EQ(warning(l, "measured"), "");
  EXPECT_NE(error("WorldBegin\nMaterial \"measured\"\n").find("\"filename\" is required"), std::string::npos);
  const std::string missing = error("WorldBegin\nMaterial \"measured\" \"string filename\" \"none.bsdf\"\n");
  EXPECT_NE(missing.find("none.bsdf: error: cannot open the file"), std::string::npos) << missing;
  write("bad.bsdf", "tensor_file");
  const std::string bad = error("WorldBegin\nMaterial \"measured\" \"string filename\" \"bad.bsdf\"\n");
  EXPECT_NE(bad.find("bad.bsdf: error:"), std::string::npos) << bad;
}

TEST_F(PbrtScene, HairIsTheFibreModel) {
  PbrtLoad l = load(R"(WorldBegin
Material "hair"
Shape "sphere"
Material "hair" "rgb reflectance" [0.6 0.4 0.2] "float beta_m" 0.5 "float alpha" 0
Shape "sphere"
Material "hair" "rgb sigma_a" [0.2 0.5 1.5] "float beta_n" 0.6 "float eta" 1.4
Shape "sphere"
Material "hair" "float pheomelanin" 0.5
Shape "sphere"
Material "hair" "float eumelanin" 0
Shape "sphere"
Texture "c" "spectrum" "checkerboard" "rgb tex1" [0.2 0.3 0.4] "rgb tex2" [0.8 0.7 0.6]
Material "hair" "texture reflectance" "c"
Shape "sphere"
)");
  ASSERT_EQ(l.scene.materials.size(), 6u);
  auto hair = [&](int i) { return std::get<Hair>(l.scene.materials[size_t(i)].component(0).brdf); };
  auto expect_rgb = [](Rgb a, Rgb b, float tol) {
    EXPECT_NEAR(a.r, b.r, tol);
    EXPECT_NEAR(a.g, b.g, tol);
    EXPECT_NEAR(a.b, b.b, tol);
  };
  expect_rgb(hair(0).sigma_a(), Rgb(0.419f, 0.697f, 1.37f) * 1.3f, 1e-5f);  // pbrt's default eumelanin
  EXPECT_NEAR(hair(0).eta(), 1.55f, 1e-6f);
  EXPECT_NEAR(hair(0).beta_m(), 0.3f, 1e-6f);
  expect_rgb(hair(1).sigma_a(), Hair::sigma_a_from_colour(Rgb(0.6f, 0.4f, 0.2f), 0.3f), 1e-6f);
  EXPECT_NEAR(hair(1).beta_m(), 0.5f, 1e-6f);
  expect_rgb(hair(2).sigma_a(), Rgb(0.2f, 0.5f, 1.5f), 1e-6f);
  EXPECT_NEAR(hair(2).beta_n(), 0.6f, 1e-6f);
  EXPECT_NEAR(hair(2).eta(), 1.4f, 1e-6f);
  expect_rgb(hair(3).sigma_a(), Rgb(0.187f, 0.4f, 1.05f) * 0.5f, 1e-5f);
  expect_rgb(hair(4).sigma_a(), Rgb(0.0f), 0);  // no melanin: a clear fibre
  // A textured colour sets the absorption at each point.
  const Material& textured = l.scene.materials[5];
  ASSERT_EQ(textured.binding_count(), 1);
  EXPECT_EQ(textured.binding(0).param, TextureBinding::kReflectance);
  const TexturePoint q(Vec2(0.25f, 0.75f));
  const Material at = textured.at(q, l.scene.textures);
  const Rgb colour = eval_texture(l.scene.textures[textured.binding(0).texture], q);
  EXPECT_GT(colour.g, 0.25f);
  expect_rgb(std::get<Hair>(at.component(0).brdf).sigma_a(), Hair::sigma_a_from_colour(colour, 0.3f), 1e-6f);
  for (const Material& m : l.scene.materials) EXPECT_TRUE(m.is_fibre() && m.is_anisotropic());
  EXPECT_EQ(warning(l, "hair"), "");
  for (const char* bad : {"\"float beta_m\" 0", "\"float beta_n\" 1.5", "\"float eta\" -1", "\"float alpha\" 100",
                          "\"float eumelanin\" -1"})
    EXPECT_NE(error(std::string("WorldBegin\nMaterial \"hair\" ") + bad + "\nShape \"sphere\"").find("Material \"hair\""), std::string::npos) << bad;
}

TEST_F(PbrtScene, MeshErrorsAndWarnings) {
  EXPECT_NE(error("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0 1 1 1]").find("\"integer indices\" is required"), std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 3]").find("index 3 is out of range"),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1]").find("not a multiple of 3"),
            std::string::npos);
  PbrtLoad l = load("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0 2 2 2] \"integer indices\" [0 1 2 0 1 1]\n"
                    "  \"normal N\" [0 0 1]\nShape \"sphere\" \"float alpha\" 0\n");
  EXPECT_NE(warning(l, "scene.pbrt:3: warning: Shape \"trianglemesh\": the number of normals"), "");
  EXPECT_NE(warning(l, "1 degenerate triangle skipped"), "");
  EXPECT_NE(warning(l, "alpha 0 makes the shape invisible"), "");
  EXPECT_EQ(l.scene.shapes.size(), 0u);
  ASSERT_EQ(l.scene.meshes.size(), 1u);
  EXPECT_EQ(l.scene.meshes[0].geom.triangle_count(), 1u);
}

TEST_F(PbrtScene, PlyMeshes) {
  write("tri.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  PbrtLoad l = load("WorldBegin\nTranslate 0 0 5\nShape \"plymesh\" \"string filename\" \"tri.ply\"");
  ASSERT_EQ(l.scene.meshes.size(), 1u);
  EXPECT_EQ(l.scene.meshes[0].geom.positions[1], Vec3(1, 0, 5));
  EXPECT_NE(error("WorldBegin\nShape \"plymesh\" \"string filename\" \"none.ply\""), "");
  // pbrt scenes often ship their meshes gzip-compressed.
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n";
  gzFile gz = gzopen(path("tri2.ply.gz").c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  ASSERT_EQ(gzwrite(gz, ply.data(), unsigned(ply.size())), int(ply.size()));
  ASSERT_EQ(gzclose(gz), Z_OK);
  PbrtLoad lz = load("WorldBegin\nShape \"plymesh\" \"string filename\" \"tri2.ply.gz\"");
  ASSERT_EQ(lz.scene.meshes.size(), 1u);
  EXPECT_EQ(lz.scene.meshes[0].geom.positions[1], Vec3(2, 0, 0));
}

TEST_F(PbrtScene, Materials) {
  PbrtLoad l = load(R"(WorldBegin
MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.8 0.1 0.1]
MakeNamedMaterial "glass" "string type" "dielectric" "float eta" 1.33
MakeNamedMaterial "thin" "string type" "thindielectric"
MakeNamedMaterial "gold" "string type" "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k"
MakeNamedMaterial "chrome" "string type" "conductor" "rgb reflectance" [0.9 0.9 0.9]
MakeNamedMaterial "half" "string type" "mix" "string materials" ["red" "glass"] "float amount" 0.25
MakeNamedMaterial "plastic" "string type" "coateddiffuse" "rgb reflectance" [0.5 0.5 0.5]
MakeNamedMaterial "rough" "string type" "orennayar" "rgb reflectance" [0.3 0.3 0.3] "float sigma" 20
MakeNamedMaterial "shiny" "string type" "phong" "rgb specular" [0.4 0.4 0.4] "float exponent" 50
Material "diffuse" "blackbody reflectance" 3000
MakeNamedMaterial "frosted" "string type" "dielectric" "float roughness" 0.04 "float eta" 1.5
MakeNamedMaterial "brushed" "string type" "conductor" "float uroughness" 0.01 "float vroughness" 0.09
MakeNamedMaterial "raw" "string type" "conductor" "float roughness" 0.3 "bool remaproughness" false
MakeNamedMaterial "lacquer" "string type" "coatedconductor" "float interface.eta" 1.5
)");
  const auto& mats = l.scene.materials;
  ASSERT_GE(mats.size(), 10u);
  EXPECT_EQ(std::get<Lambertian>(mats[0].component(0).brdf).albedo, Rgb(0.8f, 0.1f, 0.1f));
  EXPECT_FLOAT_EQ(std::get<Dielectric>(mats[1].component(0).brdf).eta, 1.33f);
  EXPECT_TRUE(std::get<Dielectric>(mats[2].component(0).brdf).thin);
  // The mix weighs the first material by 1 - amount.
  ASSERT_EQ(mats[5].size(), 2);
  EXPECT_EQ(mats[5].component(0).weight, Rgb(0.75f));
  EXPECT_EQ(mats[5].component(1).weight, Rgb(0.25f));
  EXPECT_TRUE(std::holds_alternative<Dielectric>(mats[5].component(1).brdf));
  EXPECT_FLOAT_EQ(std::get<OrenNayar>(mats[7].component(0).brdf).sigma, radians(20.0f));
  EXPECT_FLOAT_EQ(std::get<Phong>(mats[8].component(0).brdf).exponent, 50.0f);
  Rgb warm = std::get<Lambertian>(mats[9].component(0).brdf).albedo;
  EXPECT_GT(warm.r, warm.b);
  const Conductor& gold = std::get<Conductor>(mats[3].component(0).brdf);
  EXPECT_EQ(gold.eta, named_spectrum("metal-Au-eta")->rgb);
  EXPECT_TRUE(gold.distribution.is_smooth());
  // A conductor given by its reflectance reflects exactly that at normal incidence.
  const Conductor& chrome = std::get<Conductor>(mats[4].component(0).brdf);
  Rgb f0 = fresnel_conductor(1.0f, chrome.eta, chrome.k);
  EXPECT_NEAR(f0.g, 0.9f, 1e-4f);
  EXPECT_NEAR(std::get<Lambertian>(std::get<Coated>(mats[6].component(0).brdf).base).albedo.r, 0.5f, 1e-6f);
  const RoughDielectric& frosted = std::get<RoughDielectric>(mats[10].component(0).brdf);
  EXPECT_FLOAT_EQ(frosted.distribution.alpha_x, 0.2f);  // alpha = sqrt(roughness)
  const Conductor& brushed = std::get<Conductor>(mats[11].component(0).brdf);
  EXPECT_FLOAT_EQ(brushed.distribution.alpha_x, 0.1f);
  EXPECT_FLOAT_EQ(brushed.distribution.alpha_y, 0.3f);
  EXPECT_FLOAT_EQ(std::get<Conductor>(mats[12].component(0).brdf).distribution.alpha_x, 0.3f);
  // The coated conductor: copper under the coating, its indices relative to the coating's.
  ASSERT_EQ(mats[13].size(), 1);
  const Coated& lacquer = std::get<Coated>(mats[13].component(0).brdf);
  EXPECT_FLOAT_EQ(lacquer.eta, 1.5f);
  EXPECT_FLOAT_EQ(lacquer.thickness, 0.01f);
  EXPECT_EQ(lacquer.max_depth, 10);
  EXPECT_EQ(lacquer.samples, 1);
  EXPECT_TRUE(lacquer.layer_albedo.is_black());
  const Conductor& copper = std::get<Conductor>(lacquer.base);
  EXPECT_NEAR(copper.eta.r, named_spectrum("metal-Cu-eta")->rgb.r / 1.5f, 1e-6f);
  EXPECT_NEAR(copper.k.g, named_spectrum("metal-Cu-k")->rgb.g / 1.5f, 1e-6f);
  EXPECT_NE(error("WorldBegin\nMakeNamedMaterial \"x\" \"rgb reflectance\" [1 1 1]").find("\"string type\" parameter is required"),
            std::string::npos);
  EXPECT_NE(error("WorldBegin\nMaterial \"velvet\""), "");
  EXPECT_NE(error("WorldBegin\nMakeNamedMaterial \"m\" \"string type\" \"mix\" \"string materials\" [\"a\" \"b\"]"), "");
}

// A shape's alpha makes a cut-out copy of its material, shared by shapes with the same alpha;
// a float checkerboard or image stays a texture; an emitter is a cut-out too, and its light
// knows its material (whose opacity weighs its samples).
TEST_F(PbrtScene, ShapeAlphaMakesCutOuts) {
  PbrtLoad l = load(R"(WorldBegin
Texture "mask" "float" "checkerboard" "float tex1" 0 "float tex2" 1
Material "diffuse"
Shape "sphere" "float alpha" 0.25
Shape "sphere" "texture alpha" "mask"
Shape "sphere" "float alpha" 0.25
Shape "sphere"
AttributeBegin
AreaLightSource "diffuse"
Shape "sphere" "float alpha" 0.5
AttributeEnd
)");
  ASSERT_EQ(l.scene.shapes.size(), 5u);
  auto mat = [&](size_t i) -> const Material& { return l.scene.materials[l.scene.shapes[i].material]; };
  EXPECT_EQ(mat(0).alpha(), 0.25f);
  EXPECT_EQ(l.scene.shapes[0].material, l.scene.shapes[2].material);
  ASSERT_GE(mat(1).alpha_texture(), 0);
  EXPECT_EQ(mat(1).alpha(), 1.0f);
  const auto& check = std::get<CheckerboardTexture>(l.scene.textures[size_t(mat(1).alpha_texture())]);
  EXPECT_EQ(check.a, Rgb(0.0f));
  EXPECT_EQ(check.b, Rgb(1.0f));
  EXPECT_FALSE(mat(3).has_alpha());
  EXPECT_EQ(mat(4).alpha(), 0.5f);
  ASSERT_EQ(l.scene.lights.size(), 1u);
  EXPECT_EQ(std::get<AreaLight>(l.scene.lights[0]).material, int32_t(l.scene.shapes[4].material));
  EXPECT_EQ(warning(l, "alpha"), "");
}

// "normalmap" reads the image as linear (pbrt-v4's rule), once for every material naming it.
TEST_F(PbrtScene, NormalMapsAreLinearImages) {
  Image img;
  img.width = 1, img.height = 1;
  img.rgb = {0.5f, 0.5f, 1.0f};
  write_image(path("n.png"), img);  // written sRGB-encoded: 188, 188, 255
  PbrtLoad l = load(R"(WorldBegin
Material "diffuse" "string normalmap" "n.png"
Shape "sphere"
Material "conductor" "string normalmap" "n.png"
Shape "sphere"
Material "diffuse"
Shape "sphere"
)");
  auto mat = [&](size_t i) -> const Material& { return l.scene.materials[l.scene.shapes[i].material]; };
  ASSERT_GE(mat(0).normal_map(), 0);
  EXPECT_EQ(mat(0).normal_map(), mat(1).normal_map());
  EXPECT_LT(mat(2).normal_map(), 0);
  ASSERT_EQ(l.scene.textures.size(), 1u);
  Rgb c = eval_texture(l.scene.textures[0], Vec2(0.5f, 0.5f));
  EXPECT_NEAR(c.r, 188.0f / 255.0f, 1e-6f);
  EXPECT_EQ(c.b, 1.0f);
  EXPECT_EQ(warning(l, "normalmap"), "");
}

// "displacement" of a float image texture is a bump map; a constant displacement changes nothing.
TEST_F(PbrtScene, DisplacementTexturesAreBumpMaps) {
  Image img;
  img.width = 2, img.height = 1;
  img.rgb = {0, 0, 0, 1, 1, 1};
  write_image(path("h.png"), img);
  PbrtLoad l = load(R"(WorldBegin
Texture "h" "float" "imagemap" "string filename" "h.png" "float scale" 0.01
Material "diffuse" "texture displacement" "h"
Shape "sphere"
Material "diffuse" "float displacement" 0.2
Shape "sphere"
)");
  auto mat = [&](size_t i) -> const Material& { return l.scene.materials[l.scene.shapes[i].material]; };
  ASSERT_GE(mat(0).bump_map(), 0);
  EXPECT_NEAR(eval_texture(l.scene.textures[size_t(mat(0).bump_map())], Vec2(0.75f, 0.5f)).r, 0.01f, 1e-6f);
  EXPECT_LT(mat(1).bump_map(), 0);
  EXPECT_EQ(warning(l, "displacement"), "");
}

// Interface shapes that bound no media change nothing (tests/io/pbrt_media_test.cpp has those
// that do).
TEST_F(PbrtScene, InterfaceShapesAreLeftOut) {
  PbrtLoad l = load("WorldBegin\nMaterial \"interface\"\nShape \"sphere\"\nAreaLightSource \"diffuse\"\nShape \"sphere\"\n");
  ASSERT_EQ(l.scene.shapes.size(), 1u) << "only the emitter stays";
  EXPECT_TRUE(l.scene.materials[l.scene.shapes[0].material].is_interface());  // it glows, and rays pass through it
  EXPECT_EQ(l.scene.lights.size(), 1u);
  EXPECT_NE(warning(l, "scene.pbrt:3: warning: Shape \"sphere\": a shape with the \"interface\" material"), "");
}

TEST_F(PbrtScene, Textures) {
  PbrtLoad l = load(R"(WorldBegin
Texture "c" "spectrum" "constant" "rgb value" [0.2 0.4 0.6]
Texture "s" "spectrum" "scale" "texture tex" "c" "float scale" 0.5
Texture "m" "spectrum" "mix" "rgb tex1" [0 0 0] "rgb tex2" [1 1 1] "float amount" 0.25
Texture "k" "spectrum" "checkerboard" "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
Texture "r" "float" "constant" "float value" 0.3
Material "diffuse" "texture reflectance" "s"
Shape "sphere"
Material "diffuse" "texture reflectance" "m"
Shape "sphere"
Material "diffuse" "texture reflectance" "k"
Shape "sphere"
)");
  auto albedo = [&](size_t i) { return std::get<Lambertian>(l.scene.materials[l.scene.shapes[i].material].component(0).brdf).albedo; };
  EXPECT_EQ(albedo(0), Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(albedo(1), Rgb(0.25f));
  // The checkerboard is a texture bound to the reflectance (its average stands in the BRDF).
  EXPECT_EQ(albedo(2), Rgb(0.5f, 0.0f, 0.5f));
  ASSERT_EQ(l.scene.textures.size(), 1u);
  const auto& check = std::get<CheckerboardTexture>(l.scene.textures[0]);
  EXPECT_EQ(check.a, Rgb(1, 0, 0));
  EXPECT_EQ(check.b, Rgb(0, 0, 1));
  EXPECT_FALSE(l.scene.materials[l.scene.shapes[1].material].textured());
  EXPECT_TRUE(l.scene.materials[l.scene.shapes[2].material].textured());
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  EXPECT_NE(error("WorldBegin\nMaterial \"diffuse\" \"texture reflectance\" \"none\"").find("no texture named \"none\""), std::string::npos);
}

// Noise textures and 3D checkerboards are solid patterns of the space where they are defined;
// dots are polka dots in (u, v). A noise texture is a clamped reflectance where a colour is
// bound and unclamped heights where it displaces.
TEST_F(PbrtScene, ProceduralTexturesAreTraysSolidAndDotTextures) {
  PbrtLoad l = load(R"(WorldBegin
AttributeBegin
  Translate 5 0 0
  Texture "n" "float" "fbm" "integer octaves" 4 "float roughness" 0.6
  Texture "w" "float" "wrinkled"
  Texture "m" "spectrum" "marble" "float scale" 2 "float variation" 0.5
  Texture "c" "spectrum" "checkerboard" "integer dimension" 3 "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
  Texture "v" "float" "windy"
AttributeEnd
Texture "d" "spectrum" "dots" "rgb inside" [1 1 0] "rgb outside" [0 0 0] "float uscale" 4 "float vscale" 4
Material "diffuse" "texture reflectance" "c"
Shape "sphere"
Material "diffuse" "texture reflectance" "m" "texture displacement" "n"
Shape "sphere"
Material "diffuse" "texture reflectance" "d"
Shape "sphere"
Material "conductor" "texture roughness" "w"
Shape "sphere"
Material "diffuse" "texture displacement" "v"
Shape "sphere"
)");
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  auto mat = [&](size_t i) -> const Material& { return l.scene.materials[l.scene.shapes[i].material]; };
  auto albedo = [&](size_t i, Vec3 p) {
    return std::get<Lambertian>(mat(i).at(TexturePoint{Vec2(0.3f, 0.3f), p}, l.scene.textures).component(0).brdf).albedo;
  };
  EXPECT_EQ(albedo(0, Vec3(5.5f, 0.5f, 0.5f)), Rgb(1, 0, 0));  // texture space is world space minus (5, 0, 0)
  EXPECT_EQ(albedo(0, Vec3(6.5f, 0.5f, 0.5f)), Rgb(0, 0, 1));
  EXPECT_EQ(albedo(0, Vec3(0.5f, 0.5f, 0.5f)), Rgb(0, 0, 1));
  NoiseTexture marble;
  marble.pattern = NoiseTexture::Pattern::kMarble;
  marble.to_texture = Transform::translate(Vec3(-5, 0, 0));
  marble.scale = 2, marble.variation = 0.5f;
  const Vec3 p(1.3f, 2.1f, -0.7f);
  EXPECT_EQ(albedo(1, p), marble.eval(TexturePoint{Vec2(0, 0), p}));
  ASSERT_GE(mat(1).bump_map(), 0);
  const float h = eval_texture(l.scene.textures[size_t(mat(1).bump_map())], TexturePoint{Vec2(0, 0), p}).r;
  EXPECT_FLOAT_EQ(h, fbm(p - Vec3(5, 0, 0), 0.6f, 4));
  // Dots: yellow or black, by (u, v) alone.
  const Rgb dot = albedo(2, Vec3(0.0f));
  EXPECT_TRUE(dot == Rgb(1, 1, 0) || dot == Rgb(0.0f));
  EXPECT_EQ(albedo(2, Vec3(7, 8, 9)), dot);
  // A roughness texture of turbulence, per point.
  EXPECT_TRUE(mat(3).textured());
  ASSERT_GE(mat(4).bump_map(), 0);
  EXPECT_NE(error("WorldBegin\nTexture \"x\" \"float\" \"fbm\" \"integer octaves\" 0\n").find("octaves must lie in 1..32"), std::string::npos);
  EXPECT_NE(error("WorldBegin\nTexture \"x\" \"float\" \"checkerboard\" \"integer dimension\" 4\n").find("dimension 4"), std::string::npos);
}

// Spherical, cylindrical and planar mappings take (s, t) from the point in the space where the
// texture is defined (here moved by (2, 0, 0)).
TEST_F(PbrtScene, PointMappingsGiveSurfaceTexturesTheirCoordinates) {
  PbrtLoad l = load(R"(WorldBegin
AttributeBegin
  Translate 2 0 0
  Texture "sph" "spectrum" "bilerp" "string mapping" "spherical" "rgb v00" [0 0 0] "rgb v10" [1 0 0] "rgb v01" [0 1 0]
    "rgb v11" [0 0 1]
  Texture "cyl" "spectrum" "checkerboard" "string mapping" "cylindrical" "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
  Texture "pla" "spectrum" "checkerboard" "string mapping" "planar" "vector3 v1" [1 0 0] "vector3 v2" [0 0 1]
    "float udelta" 0.5 "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
AttributeEnd
Material "diffuse" "texture reflectance" "sph"
Shape "sphere"
Material "diffuse" "texture reflectance" "cyl"
Shape "sphere"
Material "diffuse" "texture reflectance" "pla"
Shape "sphere"
)");
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  auto albedo = [&](size_t i, Vec3 p) {
    const Material& m = l.scene.materials[l.scene.shapes[i].material];
    return std::get<Lambertian>(m.at(TexturePoint{Vec2(0.75f, 0.25f), p}, l.scene.textures).component(0).brdf).albedo;
  };
  const Rgb red(1, 0, 0), blue(0, 0, 1);
  // Spherical: s = theta / pi, t = phi / 2 pi of the direction (0, 0.1, -1) from the origin.
  const float st = std::acos(-1 / std::sqrt(1.01f)) / kPi, tt = 0.25f;
  const Rgb sph = albedo(0, Vec3(2, 0.1f, -1));
  EXPECT_NEAR(sph.r, st * (1 - tt), 1e-5f);
  EXPECT_NEAR(sph.g, (1 - st) * tt, 1e-5f);
  EXPECT_NEAR(sph.b, st * tt, 1e-5f);
  EXPECT_EQ(albedo(1, Vec3(3, 0, 0.5f)), red);    // s = 1/2, t = z = 1/2
  EXPECT_EQ(albedo(1, Vec3(3, 0, 1.5f)), blue);   // t = 3/2
  EXPECT_EQ(albedo(2, Vec3(2.2f, 5, 0.7f)), red);   // s = 0.5 + 0.2, t = 0.7
  EXPECT_EQ(albedo(2, Vec3(2.6f, 5, 0.7f)), blue);  // s = 1.1
}

TEST_F(PbrtScene, RoughnessTextures) {
  PbrtLoad l = load(R"(WorldBegin
Texture "r" "float" "checkerboard" "float tex1" 0.04 "float tex2" 0.25
Material "conductor" "texture roughness" "r"
Shape "sphere"
Material "conductor" "texture uroughness" "r" "float vroughness" 0.09 "bool remaproughness" false
Shape "sphere"
Material "dielectric" "texture roughness" "r"
Shape "sphere"
Material "coateddiffuse" "texture roughness" "r"
Shape "sphere"
Material "coatedconductor" "texture conductor.roughness" "r"
Shape "sphere"
)");
  // No texture is replaced by its average.
  EXPECT_EQ(l.warnings.size(), 0u) << l.warnings[0];
  // The check of (u, v) = (0.25, 0.25) holds tex1, its neighbour along u tex2.
  auto widths = [&](size_t shape, Vec2 uv, int component = 0) {
    const Material m = l.scene.materials[l.scene.shapes[shape].material].at(uv, l.scene.textures);
    return std::visit(
        [](const auto& b) -> std::pair<float, float> {
          if constexpr (requires { b.distribution.alpha_x; }) return {b.distribution.alpha_x, b.distribution.alpha_y};
          else if constexpr (requires { b.distribution(); }) return {b.distribution().alpha_x, b.distribution().alpha_y};
          else return {-1.0f, -1.0f};
        },
        m.component(component).brdf);
  };
  const Vec2 a(0.25f, 0.25f), b(1.25f, 0.25f);
  EXPECT_EQ(widths(0, a), std::make_pair(0.2f, 0.2f));  // alpha = sqrt(roughness)
  EXPECT_EQ(widths(0, b), std::make_pair(0.5f, 0.5f));
  EXPECT_EQ(widths(1, a), std::make_pair(0.04f, 0.09f));  // not remapped; v stays
  EXPECT_EQ(widths(1, b), std::make_pair(0.25f, 0.09f));
  EXPECT_TRUE(std::holds_alternative<RoughDielectric>(l.scene.materials[l.scene.shapes[2].material].component(0).brdf));
  EXPECT_EQ(widths(2, b), std::make_pair(0.5f, 0.5f));
  EXPECT_EQ(widths(3, a), std::make_pair(0.2f, 0.2f));
  EXPECT_EQ(widths(4, b), std::make_pair(0.0f, 0.0f));  // the coating stays smooth
  auto base_width = [&](Vec2 uv) {
    const Material m = l.scene.materials[l.scene.shapes[4].material].at(uv, l.scene.textures);
    return std::get<Conductor>(std::get<Coated>(m.component(0).brdf).base).distribution.alpha_x;
  };
  EXPECT_EQ(base_width(a), 0.2f);  // the conductor under the coating
  EXPECT_EQ(base_width(b), 0.5f);
}

// A conductor's textured reflectance, alone or under a coating, is its reflectance at each hit.
// imagemap's wrap: repeat (the default), clamp and black as tray's wraps.
// bilerp of constant corners is tray's bilinear texture, with pbrt's defaults and mapping;
// textured corners are averaged, with a warning.
TEST_F(PbrtScene, BilerpTextures) {
  PbrtLoad l = load(R"(WorldBegin
Texture "b" "spectrum" "bilerp" "rgb v00" [1 0 0] "rgb v11" [0 0 1] "float uscale" 2
Material "diffuse" "texture reflectance" "b"
Shape "sphere"
Texture "f" "float" "bilerp"
Material "conductor" "texture roughness" "f"
Shape "sphere"
Texture "c" "spectrum" "checkerboard"
Texture "t" "spectrum" "bilerp" "texture v00" "c"
Material "diffuse" "texture reflectance" "t"
Shape "sphere"
)");
  auto colour = [&](size_t shape, Vec2 uv) {
    const Material m = l.scene.materials[l.scene.shapes[shape].material].at(uv, l.scene.textures);
    return std::get<Lambertian>(m.component(0).brdf).albedo;
  };
  EXPECT_EQ(colour(0, Vec2(0, 0)), Rgb(1, 0, 0));
  EXPECT_EQ(colour(0, Vec2(0.5f, 1)), Rgb(0, 0, 1));  // uscale 2: s = 1 at u = 0.5
  EXPECT_EQ(colour(0, Vec2(0.5f, 0)), Rgb(0.0f));   // v10's default 0
  // The float bilerp's defaults are 0 at v = 0 and 1 at v = 1: the roughness varies along v.
  const Material rough = l.scene.materials[l.scene.shapes[1].material].at(Vec2(0.3f, 1), l.scene.textures);
  EXPECT_GT(std::get<Conductor>(rough.component(0).brdf).distribution.alpha_x, 0.9f);
  // A textured corner (a checkerboard, 1 at (0.25, 0.25)) is interpolated with the others.
  EXPECT_NEAR(colour(2, Vec2(0.25f, 0.25f)).g, 0.8125f, 1e-6f);  // 0.75² · 1 + 0.25 · 0.75 · 1 + 0.25² · 1
  EXPECT_NEAR(colour(2, Vec2(0.75f, 0.25f)).g, 0.25f * 0.75f + 0.25f, 1e-6f);  // the check is 0 there
  EXPECT_EQ(warning(l, "average"), "");
}

// pbrt-v4's texture graphs: products, mixes by textured amounts, and checkerboards and dots of
// textures, evaluated at every hit.
TEST_F(PbrtScene, TexturesOfTexturesAreEvaluatedAtEveryHit) {
  PbrtLoad l = load(R"(WorldBegin
Texture "c1" "spectrum" "checkerboard" "float uscale" 2 "float vscale" 2 "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
Texture "c2" "float" "checkerboard" "float tex1" 0.25 "float tex2" 0.75
Texture "prod" "spectrum" "scale" "texture tex" "c1" "texture scale" "c2"
Material "diffuse" "texture reflectance" "prod"
Shape "sphere"
Texture "m" "spectrum" "mix" "texture tex1" "c1" "rgb tex2" [0 1 0] "texture amount" "c2"
Material "diffuse" "texture reflectance" "m"
Shape "sphere"
Texture "k" "spectrum" "checkerboard" "texture tex1" "c1" "rgb tex2" [0 1 0] "float uscale" 4
Material "diffuse" "texture reflectance" "k"
Shape "sphere"
Texture "d" "spectrum" "dots" "texture inside" "c1" "rgb outside" [0 1 0] "float uscale" 8 "float vscale" 8
Material "diffuse" "texture reflectance" "d"
Shape "sphere"
Texture "r" "float" "scale" "texture tex" "c2" "float scale" 2
Material "conductor" "texture roughness" "r" "bool remaproughness" false
Shape "sphere"
Texture "s" "spectrum" "mix" "rgb tex1" [0 1 0] "rgb tex2" [1 1 1] "texture amount" "c1"
Material "diffuse" "texture reflectance" "s"
Shape "sphere"
Texture "v3" "color" "scale" "texture tex1" "c1" "color tex2" [0.5 0.25 1]
Material "diffuse" "texture reflectance" "v3"
Shape "sphere"
AttributeBegin
Rotate 90 0 0 1
Texture "dm" "spectrum" "directionmix" "texture tex1" "c1" "rgb tex2" [0 1 0]
AttributeEnd
Material "diffuse" "texture reflectance" "dm"
Shape "sphere"
)");
  auto colour = [&](size_t shape, Vec2 uv) {
    const Material m = l.scene.materials[l.scene.shapes[shape].material].at(uv, l.scene.textures);
    return std::get<Lambertian>(m.component(0).brdf).albedo;
  };
  const Rgb red(1, 0, 0), green(0, 1, 0), blue(0, 0, 1);
  // c1 is red at (0.1, 0.1) and (1.2, 0.1), blue at (0.6, 0.1); c2 is 0.25 up to u = 1, then 0.75.
  EXPECT_EQ(colour(0, Vec2(0.1f, 0.1f)), red * 0.25f);
  EXPECT_EQ(colour(0, Vec2(0.6f, 0.1f)), blue * 0.25f);
  EXPECT_EQ(colour(0, Vec2(1.2f, 0.1f)), red * 0.75f);
  EXPECT_EQ(colour(1, Vec2(0.1f, 0.1f)), red * 0.75f + green * 0.25f);
  EXPECT_EQ(colour(1, Vec2(1.2f, 0.1f)), red * 0.25f + green * 0.75f);
  // Checks of 1/4: the even ones show c1 at the same point, the odd ones green.
  EXPECT_EQ(colour(2, Vec2(0.1f, 0.1f)), red);
  EXPECT_EQ(colour(2, Vec2(0.3f, 0.1f)), green);
  EXPECT_EQ(colour(2, Vec2(0.6f, 0.1f)), blue);
  // Dots show c1 inside and green outside, in some of the squares.
  int inside = 0, outside = 0;
  Pcg32 rng(5, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 uv(rng.next_float(), rng.next_float());
    const Rgb c = colour(3, uv);
    if (c == green) {
      ++outside;
    } else {
      EXPECT_EQ(c, colour(0, uv) * (1 / (uv.x < 1 ? 0.25f : 0.75f)));  // c1 there
      ++inside;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
  // A float product: the roughness of each check, clamped to 1.
  auto alpha = [&](Vec2 uv) {
    const Material m = l.scene.materials[l.scene.shapes[4].material].at(uv, l.scene.textures);
    return std::get<Conductor>(m.component(0).brdf).distribution.alpha_x;
  };
  EXPECT_FLOAT_EQ(alpha(Vec2(0.1f, 0.1f)), 0.5f);
  EXPECT_FLOAT_EQ(alpha(Vec2(1.1f, 0.1f)), 1.0f);
  // A spectrum texture as the amount, which pbrt would refuse: the mean of its channels.
  EXPECT_EQ(colour(5, Vec2(0.1f, 0.1f)), Rgb(0, 1, 0) * (1 - 1 / 3.0f) + Rgb(1.0f) * (1 / 3.0f));
  // A direction mix by (0, 1, 0) turned to (-1, 0, 0): c1 on faces across x, green along it.
  auto dm = [&](Vec3 n) {
    const Material m = l.scene.materials[l.scene.shapes[7].material].at(TexturePoint{Vec2(0.1f, 0.1f), Vec3(0.0f), n}, l.scene.textures);
    return std::get<Lambertian>(m.component(0).brdf).albedo;
  };
  for (auto [n, expected] : {std::pair{Vec3(1, 0, 0), red}, std::pair{Vec3(0, 1, 0), green}})
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(dm(n)[c], expected[c], 1e-6f);  // the rotation's rounding
  // pbrt-v3's scale of tex1 by tex2.
  EXPECT_EQ(colour(6, Vec2(0.6f, 0.1f)), Rgb(0, 0, 1));
  EXPECT_EQ(colour(6, Vec2(0.1f, 0.1f)), Rgb(0.5f, 0, 0));
  EXPECT_EQ(warning(l, "average"), "");
}

// A chain of mixes that names the texture before it twice at every step would double a
// lookup's work at each: past kMaxCompositeCost textures it becomes its average.
TEST_F(PbrtScene, TextureGraphsThatGrowExponentiallyBecomeAverages) {
  std::string text = "WorldBegin\nTexture \"t0\" \"spectrum\" \"checkerboard\"\n";
  for (int i = 1; i <= 40; ++i)
    text += fmt::format("Texture \"t{}\" \"spectrum\" \"mix\" \"texture tex1\" \"t{}\" \"texture tex2\" \"t{}\" \"float amount\" 0.3\n", i, i - 1, i - 1);
  text += "Material \"diffuse\" \"texture reflectance\" \"t40\"\nShape \"sphere\"\n";
  PbrtLoad l = load(text);
  EXPECT_NE(warning(l, "Texture \"t5\" (\"mix\"): a lookup would evaluate more than 64 textures"), "");
  for (const Texture& t : l.scene.textures) EXPECT_LE(texture_cost(t), kMaxCompositeCost);
  const Material m = l.scene.materials[l.scene.shapes[0].material].at(Vec2(0.2f, 0.2f), l.scene.textures);
  EXPECT_NEAR(std::get<Lambertian>(m.component(0).brdf).albedo.r, 0.5f, 1e-5f);  // the checks' average
}

TEST_F(PbrtScene, ImageWrapModes) {
  write_image(path("rb.exr"), Image{2, 1, {1, 0, 0, 0, 0, 1}}, true);
  PbrtLoad l = load(R"(WorldBegin
Texture "a" "spectrum" "imagemap" "string filename" "rb.exr"
Texture "b" "spectrum" "imagemap" "string filename" "rb.exr" "string wrap" "clamp"
Texture "c" "spectrum" "imagemap" "string filename" "rb.exr" "string wrap" "black"
Texture "d" "spectrum" "imagemap" "string filename" "rb.exr" "string wrap" "octahedralsphere"
)");
  ASSERT_EQ(l.scene.textures.size(), 4u);
  auto wrap = [&](size_t i) { return std::get<ImageTexture>(l.scene.textures[i]).wrap; };
  EXPECT_EQ(wrap(0), TextureWrap::kRepeat);
  EXPECT_EQ(wrap(1), TextureWrap::kClamp);
  EXPECT_EQ(wrap(2), TextureWrap::kBlack);
  EXPECT_EQ(wrap(3), TextureWrap::kRepeat);
  EXPECT_NE(warning(l, "wrap \"octahedralsphere\" is not supported"), "");
}

// pbrt-v4's coated materials keep their layer: thickness, a medium's albedo and g, the walks'
// depth and count.
TEST_F(PbrtScene, CoatedMaterialsKeepTheirLayer) {
  PbrtLoad l = load(R"(WorldBegin
Material "coateddiffuse" "rgb reflectance" [0.6 0.3 0.2] "float thickness" 0.2 "rgb albedo" [0.5 0.4 0.3] "float g" 0.3
  "integer maxdepth" 20 "integer nsamples" 4 "float roughness" 0.04
Shape "sphere"
Material "coatedconductor" "float thickness" 0.05 "float conductor.roughness" 0.01 "float interface.roughness" 0.09
  "integer maxdepth" 400
Shape "sphere"
Material "coateddiffuse" "float thickness" 0.3
Shape "sphere"
)");
  auto brdf = [&](size_t shape) { return l.scene.materials[l.scene.shapes[shape].material].component(0).brdf; };
  const Coated lacquer = std::get<Coated>(brdf(0));
  EXPECT_EQ(std::get<Lambertian>(lacquer.base).albedo, Rgb(0.6f, 0.3f, 0.2f));
  EXPECT_FLOAT_EQ(lacquer.thickness, 0.2f);
  EXPECT_EQ(lacquer.layer_albedo, Rgb(0.5f, 0.4f, 0.3f));
  EXPECT_FLOAT_EQ(lacquer.g, 0.3f);
  EXPECT_EQ(lacquer.max_depth, 20);
  EXPECT_EQ(lacquer.samples, 4);
  EXPECT_NEAR(lacquer.distribution.alpha_x, 0.2f, 1e-6f);
  const Coated metal = std::get<Coated>(brdf(1));
  EXPECT_FLOAT_EQ(metal.thickness, 0.05f);
  EXPECT_NEAR(std::get<Conductor>(metal.base).distribution.alpha_x, 0.1f, 1e-6f);
  EXPECT_NEAR(metal.distribution.alpha_y, 0.3f, 1e-6f);
  EXPECT_EQ(metal.max_depth, 255);
  EXPECT_NE(warning(l, "maxdepth 400 is taken as 255"), "");
  EXPECT_FLOAT_EQ(std::get<Coated>(brdf(2)).thickness, 0.3f);
  EXPECT_TRUE(std::get<Coated>(brdf(2)).layer_albedo.is_black());
  for (const char* bad : {"\"float thickness\" 0", "\"float thickness\" -1", "\"float g\" 1", "\"integer nsamples\" 0",
                          "\"integer maxdepth\" -1"}) {
    const std::string e = error(std::string("WorldBegin\nMaterial \"coatedconductor\" ") + bad + "\nShape \"sphere\"");
    EXPECT_NE(e.find("scene.pbrt:2"), std::string::npos) << bad << ": " << e;
  }
}

TEST_F(PbrtScene, ConductorReflectanceTextures) {
  PbrtLoad l = load(R"(WorldBegin
Texture "r" "spectrum" "checkerboard" "rgb tex1" [0.9 0.6 0.2] "rgb tex2" [0.3 0.3 0.3]
Material "conductor" "texture reflectance" "r" "float roughness" 0.1
Shape "sphere"
Material "coatedconductor" "texture conductor.reflectance" "r"
Shape "sphere"
)");
  EXPECT_EQ(warning(l, "average"), "");
  const Vec2 a(0.25f, 0.25f), b(1.25f, 0.25f);
  auto k = [&](size_t shape, Vec2 uv, int component) {
    const Material m = l.scene.materials[l.scene.shapes[shape].material].at(uv, l.scene.textures);
    const Brdf& brdf = m.component(0).brdf;
    const Conductor& c = component == 0 ? std::get<Conductor>(brdf) : std::get<Conductor>(std::get<Coated>(brdf).base);
    // Under a coating, the indices are relative to the coating's, as pbrt-v4 takes them.
    EXPECT_EQ(c.eta, Rgb(component == 0 ? 1.0f : 1 / 1.5f));
    return component == 0 ? c.k : c.k * 1.5f;
  };
  EXPECT_EQ(k(0, a, 0), conductor_k_of_reflectance(Rgb(0.9f, 0.6f, 0.2f)));
  EXPECT_EQ(k(0, b, 0), conductor_k_of_reflectance(Rgb(0.3f)));
  const Rgb under = k(1, b, 1), expected = conductor_k_of_reflectance(Rgb(0.3f));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(under[i], expected[i], 1e-5f * expected[i]);
}

// diffusetransmission keeps both colours, scaled and clamped as pbrt does, and evaluates
// textured ones per hit.
TEST_F(PbrtScene, DiffuseTransmissionReflectsAndTransmits) {
  PbrtLoad l = load(R"(WorldBegin
Texture "t" "spectrum" "checkerboard" "rgb tex1" [0.6 0.3 0.1] "rgb tex2" [0.1 0.2 0.3]
Material "diffusetransmission"
Shape "sphere"
Material "diffusetransmission" "rgb reflectance" [0.2 0.4 0.6] "rgb transmittance" [0.5 0.1 0.3] "float scale" 2
Shape "sphere"
Material "diffusetransmission" "texture transmittance" "t" "rgb reflectance" [0.1 0.1 0.1]
Shape "sphere"
)");
  auto sheet = [&](size_t shape, Vec2 uv) {
    const Material m = l.scene.materials[l.scene.shapes[shape].material].at(uv, l.scene.textures);
    return std::get<DiffuseTransmission>(m.component(0).brdf);
  };
  EXPECT_EQ(sheet(0, {}).reflectance, Rgb(0.25f));  // pbrt's defaults
  EXPECT_EQ(sheet(0, {}).transmittance, Rgb(0.25f));
  EXPECT_EQ(sheet(1, {}).reflectance, Rgb(0.4f, 0.8f, 1.0f));
  EXPECT_EQ(sheet(1, {}).transmittance, Rgb(1.0f, 0.2f, 0.6f));
  EXPECT_EQ(sheet(2, Vec2(0.25f, 0.25f)).transmittance, Rgb(0.6f, 0.3f, 0.1f));
  EXPECT_EQ(sheet(2, Vec2(1.25f, 0.25f)).transmittance, Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(sheet(2, Vec2(1.25f, 0.25f)).reflectance, Rgb(0.1f));
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
}

// A mix with a textured amount weighs its two materials by 1 - amount and amount at every hit,
// and keeps the mixed materials' own textures: at each check, the BRDF of the constant mix.
TEST_F(PbrtScene, MixAmountTextures) {
  PbrtLoad l = load(R"(WorldBegin
Texture "amount" "float" "checkerboard" "float tex1" 0.25 "float tex2" 1
Texture "c" "spectrum" "checkerboard" "rgb tex1" [0.9 0.9 0.1] "rgb tex2" [0.1 0.9 0.9]
MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.8 0.1 0.1]
MakeNamedMaterial "shiny" "string type" "conductor" "float roughness" 0.1
MakeNamedMaterial "painted" "string type" "diffuse" "texture reflectance" "c"
MakeNamedMaterial "m" "string type" "mix" "string materials" ["red" "shiny"] "texture amount" "amount"
NamedMaterial "m"
Shape "sphere"
MakeNamedMaterial "p" "string type" "mix" "string materials" ["painted" "red"] "float amount" 0.5
NamedMaterial "p"
Shape "sphere"
Material "mix" "string materials" ["red" "shiny"] "float amount" 0.25
Shape "sphere"
)");
  EXPECT_EQ(warning(l, "average"), "") << "nothing is averaged";
  const Vec3 wo = normalize(Vec3(0.3f, 0.2f, 1)), wi = normalize(Vec3(-0.2f, -0.1f, 1));
  auto f = [&](size_t shape, Vec2 uv) {
    const Material& m = l.scene.materials[l.scene.shapes[shape].material];
    return (m.textured() ? m.at(uv, l.scene.textures) : m).eval(wo, wi);
  };
  auto expect_rgb = [](Rgb a, Rgb b) {
    EXPECT_NEAR(a.r, b.r, 1e-5f * std::max(1.0f, b.r));
    EXPECT_NEAR(a.g, b.g, 1e-5f * std::max(1.0f, b.g));
    EXPECT_NEAR(a.b, b.b, 1e-5f * std::max(1.0f, b.b));
  };
  // The check of (u, v) = (0.25, 0.25) holds tex1, its neighbour along u tex2.
  const Vec2 a(0.25f, 0.25f), b(1.25f, 0.25f);
  expect_rgb(f(0, a), f(2, a));  // amount 0.25: the constant mix of a quarter of the conductor
  const Rgb conductor = f(0, b);  // amount 1: the conductor alone
  expect_rgb(f(2, a), Rgb(0.8f, 0.1f, 0.1f) * (0.75f / kPi) + conductor * 0.25f);
  expect_rgb(f(1, a), (Rgb(0.9f, 0.9f, 0.1f) + Rgb(0.8f, 0.1f, 0.1f)) * (0.5f / kPi));
  expect_rgb(f(1, b), (Rgb(0.1f, 0.9f, 0.9f) + Rgb(0.8f, 0.1f, 0.1f)) * (0.5f / kPi));
}

// AreaLightSource "filename": the image is the radiance at each (u, v), as an imagemap maps it
// (its top row at v = 1); "power" counts with its mean luminance, as pbrt's does.
TEST_F(PbrtScene, AreaLightImages) {
  Image img;  // 1 x 2: red above, blue below
  img.width = 1, img.height = 2;
  img.rgb = {3, 0, 0, 0, 0, 1};
  write_image(path("glow.exr"), img, true);
  PbrtLoad l = load(R"(WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "string filename" "glow.exr" "float scale" 2
  Shape "bilinearmesh" "point3 P" [0 0 0  1 0 0  0 1 0  1 1 0] "point2 uv" [0 0  1 0  0 1  1 1]
  Shape "trianglemesh" "point3 P" [0 0 1  1 0 1  1 1 1  0 1 1] "integer indices" [0 1 2 0 2 3] "point2 uv" [0 0  1 0  1 1  0 1]
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "string filename" "glow.exr" "float power" 10
  Shape "trianglemesh" "point3 P" [0 0 2  2 0 2  2 2 2  0 2 2] "integer indices" [0 1 2 0 2 3] "point2 uv" [0 0  1 0  1 1  0 1]
AttributeEnd
)");
  EXPECT_EQ(warning(l, "average"), "");
  ASSERT_EQ(l.scene.lights.size(), 3u);
  l.scene.prepare();
  const Vec3 n(0, 0, 1);
  const auto& quad = std::get<AreaLight>(l.scene.lights[0]);
  EXPECT_FLOAT_EQ(quad.emitted(n, n, Vec2(0.5f, 0.75f)).r, 6.0f);  // the top texel's centre, times the scale
  EXPECT_FLOAT_EQ(quad.emitted(n, n, Vec2(0.5f, 0.25f)).b, 2.0f);
  const auto& mesh = std::get<MeshLight>(l.scene.lights[1]);
  EXPECT_FLOAT_EQ(mesh.emitted(0, n, n, Vec2(0.5f, 0.75f)).r, 6.0f);
  EXPECT_FLOAT_EQ(mesh.emitted(1, n, n, Vec2(0.5f, 0.25f)).g, 0.0f);
  // 10 W from each 2 x 2 triangle's area: L_mean pi A = 10, L_mean the image's mean luminance
  // times the scale.
  const auto& powered = std::get<MeshLight>(l.scene.lights[2]);
  const float mean_y = 0.5f * (Rgb(3, 0, 0).luminance() + Rgb(0, 0, 1).luminance());
  EXPECT_NEAR(powered.radiance[0].r * mean_y * kPi * 2.0f, 10.0f, 1e-4f);
  EXPECT_NE(error("WorldBegin\nAreaLightSource \"diffuse\" \"string filename\" \"glow.exr\" \"rgb L\" [1 1 1]\nShape \"sphere\"")
                .find("give either \"L\" or \"filename\""),
            std::string::npos);
}

TEST_F(PbrtScene, Lights) {
  PbrtLoad l = load(R"(WorldBegin
LightSource "point" "rgb I" [1 2 3] "point3 from" [0 4 0] "float scale" 2
Translate 1 0 0
LightSource "point" "blackbody I" 2700 "float power" 100
LightSource "infinite" "rgb L" [0.5 0.5 0.5]
LightSource "infinite"
LightSource "spot" "point3 from" [0 0 0] "point3 to" [0 -1 0] "float coneangle" 40 "float conedelta" 10
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 4] "bool twosided" true
  Shape "sphere" "float radius" 2
  Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 1 1 0 0 1 0] "integer indices" [0 1 2 0 2 3]
AttributeEnd
Shape "sphere"
AreaLightSource "diffuse" "rgb L" [1 1 1] "float power" 10
Shape "disk"
)");
  const auto& lights = l.scene.lights;
  ASSERT_EQ(lights.size(), 8u);
  const auto& p0 = std::get<PointLight>(lights[0]);
  EXPECT_EQ(p0.p, Vec3(0, 4, 0));
  EXPECT_EQ(p0.intensity, Rgb(2, 4, 6));
  const auto& p1 = std::get<PointLight>(lights[1]);
  EXPECT_EQ(p1.p, Vec3(1, 0, 0));
  // power: 100 W of a luminance-1 colour spread over 4 pi.
  EXPECT_NEAR(p1.intensity.luminance(), 100 / (4 * kPi), 0.05f);
  EXPECT_GT(p1.intensity.r, p1.intensity.b);
  EXPECT_EQ(std::get<ConstantInfiniteLight>(lights[2]).L, Rgb(0.5f));
  EXPECT_EQ(std::get<ConstantInfiniteLight>(lights[3]).L, Rgb(1.0f));
  const auto& spot = std::get<SpotLight>(lights[4]);
  EXPECT_EQ(spot.p, Vec3(1, 0, 0));
  expect_near(spot.direction, Vec3(0, -1, 0));
  EXPECT_FLOAT_EQ(spot.cos_total_width, std::cos(radians(40.0f)));
  EXPECT_FLOAT_EQ(spot.cos_falloff_start, std::cos(radians(30.0f)));
  const auto& a = std::get<AreaLight>(lights[5]);
  EXPECT_EQ(a.Le, Rgb(4.0f));
  EXPECT_TRUE(a.two_sided);
  const auto& ml = std::get<MeshLight>(lights[6]);
  EXPECT_EQ(ml.triangles.size(), 2u);
  EXPECT_EQ(ml.radiance[1], Rgb(4.0f));
  // power = Le * pi * area for a one-sided emitter.
  EXPECT_NEAR(std::get<AreaLight>(lights[7]).Le.r, 10 / (kPi * kPi), 1e-4f);
  EXPECT_EQ(l.scene.shapes[1].light, -1) << "the area light ends with its attribute block";
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
}

TEST_F(PbrtScene, SpectrumParameters) {
  write("spd.txt", "# a flat spectrum\n300 2\n900 2\n");
  PbrtLoad l = load(R"(WorldBegin
LightSource "point" "spectrum I" "stdillum-D65"
LightSource "point" "spectrum I" [300 3 900 3]
LightSource "point" "spectrum I" "spd.txt"
Material "diffuse" "spectrum reflectance" [300 0.25 900 0.25]
Shape "sphere"
)");
  EXPECT_EQ(std::get<PointLight>(l.scene.lights[0]).intensity, Rgb(1.0f));
  // A flat (equal-energy) spectrum as a light: luminance 1 whatever its level.
  EXPECT_NEAR(std::get<PointLight>(l.scene.lights[1]).intensity.luminance(), 1.0f, 1e-3f);
  EXPECT_NEAR(std::get<PointLight>(l.scene.lights[2]).intensity.luminance(), 1.0f, 1e-3f);
  Rgb r = std::get<Lambertian>(l.scene.materials[l.scene.shapes[0].material].component(0).brdf).albedo;
  EXPECT_NEAR(r.r, 0.25f, 1e-4f);
  EXPECT_NEAR(r.b, 0.25f, 1e-4f);
  EXPECT_NE(error("WorldBegin\nLightSource \"point\" \"spectrum I\" \"no-such-spectrum\"").find("neither a named spectrum"), std::string::npos);
  PbrtLoad c = load("WorldBegin\nMaterial \"diffuse\" \"rgb reflectance\" [2 0.5 0.5]");
  EXPECT_NE(warning(c, "clamped to [0, 1]"), "");
}

TEST_F(PbrtScene, OptionsAndMedia) {
  PbrtLoad l = load("Option \"integer seed\" 42\nOption \"bool wavefront\" true\nMakeNamedMedium \"fog\" \"string type\" \"homogeneous\"\n"
                    "ColorSpace \"aces2065-1\"\nWorldBegin\nMediumInterface \"fog\" \"\"\n");
  EXPECT_EQ(l.scene.settings.seed, 42u);
  EXPECT_NE(warning(l, "scene.pbrt:2: warning: Option \"bool wavefront\" is not supported"), "");
  EXPECT_EQ(warning(l, "ColorSpace"), "");
  EXPECT_EQ(warning(l, "edium"), "");
  EXPECT_EQ(l.scene.media.size(), 1u);
}

// RGB values in another ColorSpace become linear sRGB: reflectances keep their white (adapted
// to D65), lights keep their space's illuminant (ACES's white is warmer than D65); the space
// is part of the graphics state, and an unknown one is an error.
TEST_F(PbrtScene, ColorSpacesConvertToSrgb) {
  PbrtLoad l = load(R"(WorldBegin
AttributeBegin
  ColorSpace "aces2065-1"
  Material "diffuse" "rgb reflectance" [1 1 1]
  Shape "sphere"
  Material "diffuse" "rgb reflectance" [0.2 0.3 0.1]
  Shape "sphere"
  LightSource "point" "rgb I" [1 1 1]
AttributeEnd
Material "diffuse" "rgb reflectance" [0.2 0.3 0.1]
Shape "sphere"
ColorSpace "rec2020"
Material "diffuse" "rgb reflectance" [0 1 0]
Shape "sphere"
LightSource "point" "rgb I" [1 1 1]
LightSource "point" "rgb I" [0 0 1]
)");
  auto albedo = [&](int shape) { return std::get<Lambertian>(l.scene.materials[l.scene.shapes[size_t(shape)].material].component(0).brdf).albedo; };
  EXPECT_EQ(albedo(0), Rgb(1.0f)) << "white stays white";
  const Rgb aces = albedo(1), srgb = albedo(2);
  EXPECT_EQ(srgb, Rgb(0.2f, 0.3f, 0.1f)) << "after AttributeEnd, sRGB again";
  // ACES's primaries lie far outside sRGB's: the same numbers are a more saturated green.
  EXPECT_GT(aces.g - aces.b, srgb.g - srgb.b);
  EXPECT_NEAR(aces.luminance(), srgb.luminance(), 0.1f);
  // Rec. 2020's green is beyond sRGB's: negative red and blue, clamped with a warning.
  const Rgb green = albedo(3);
  EXPECT_EQ(green.r, 0.0f);
  EXPECT_GT(green.g, 0.9f);
  EXPECT_NE(warning(l, "clamped to [0, 1]"), "");
  const Rgb aces_white = std::get<PointLight>(l.scene.lights[0]).intensity;
  EXPECT_GT(aces_white.r, aces_white.b) << "ACES's illuminant is warmer than D65";
  EXPECT_NEAR(aces_white.luminance(), 1.0f, 1e-4f);
  const Rgb rec_white = std::get<PointLight>(l.scene.lights[1]).intensity;
  EXPECT_NEAR(rec_white.r, 1.0f, 1e-4f);
  EXPECT_NEAR(rec_white.b, 1.0f, 1e-4f) << "Rec. 2020 shares D65";
  const Rgb blue = std::get<PointLight>(l.scene.lights[2]).intensity;
  EXPECT_GE(std::min({blue.r, blue.g, blue.b}), 0.0f);
  EXPECT_NE(warning(l, "outside sRGB's gamut"), "");
  EXPECT_NE(error("ColorSpace \"adobe\"\nWorldBegin").find("scene.pbrt:1:1: error: ColorSpace \"adobe\" is not known"), std::string::npos);
}

// The conversion's matrices against published ones: Rec. 2020 to sRGB (ITU-R BT.2087, both D65)
// and the colour of ACES's white light (its chromaticity, 0.32168, 0.33767) in sRGB.
TEST(ColorSpaces, MatchPublishedConversions) {
  const RgbColorSpace rec = *rgb_color_space("rec2020");
  const Rgb r = to_linear_srgb(Rgb(1, 0, 0), rec, false);
  EXPECT_NEAR(r.r, 1.6605f, 2e-3f);
  EXPECT_NEAR(r.g, -0.1246f, 2e-3f);
  EXPECT_NEAR(r.b, -0.0182f, 2e-3f);
  const Rgb g = to_linear_srgb(Rgb(0, 1, 0), rec, false);
  EXPECT_NEAR(g.r, -0.5876f, 2e-3f);
  EXPECT_NEAR(g.g, 1.1329f, 2e-3f);
  const RgbColorSpace aces = *rgb_color_space("aces2065-1");
  const Rgb w = to_linear_srgb(Rgb(1.0f), aces, true);
  // Its xy back from sRGB: the ACES white, not D65.
  const double X = 0.4124 * w.r + 0.3576 * w.g + 0.1805 * w.b, Y = 0.2126 * w.r + 0.7152 * w.g + 0.0722 * w.b,
               Z = 0.0193 * w.r + 0.1192 * w.g + 0.9505 * w.b;
  EXPECT_NEAR(X / (X + Y + Z), 0.32168, 1e-3);
  EXPECT_NEAR(Y / (X + Y + Z), 0.33767, 1e-3);
  const Rgb same = to_linear_srgb(Rgb(0.3f, 0.6f, 0.9f), *rgb_color_space("srgb"), false);
  EXPECT_EQ(same, Rgb(0.3f, 0.6f, 0.9f));
}

TEST_F(PbrtScene, ImportKeepsItsStateToItself) {
  write("imp.pbrt", "Translate 5 0 0\nMaterial \"diffuse\" \"rgb reflectance\" [0.9 0.9 0.9]\nShape \"sphere\"\n");
  PbrtLoad l = load("WorldBegin\nImport \"imp.pbrt\"\nShape \"sphere\"\nInclude \"imp.pbrt\"\nShape \"sphere\"\n");
  ASSERT_EQ(l.scene.shapes.size(), 4u);
  expect_near(std::get<Sphere>(l.scene.shapes[0].geometry).c, Vec3(5, 0, 0));
  expect_near(std::get<Sphere>(l.scene.shapes[1].geometry).c, Vec3(0, 0, 0));
  expect_near(std::get<Sphere>(l.scene.shapes[2].geometry).c, Vec3(5, 0, 0));
  expect_near(std::get<Sphere>(l.scene.shapes[3].geometry).c, Vec3(5, 0, 0));  // Include changes the state
  EXPECT_NE(l.text.find("Translate 5 0 0"), std::string::npos);
}

// Goniometric and projection lights: at the origin of their transformation, an equal-area map
// of intensities (its y and z swapped) and a slide projected along +z; "power" sets their power.
TEST_F(PbrtScene, GoniometricAndProjectionLights) {
  Image g;
  g.width = g.height = 4;
  g.rgb.assign(4 * 4 * 3, 1.0f);
  for (int y = 1; y <= 2; ++y)
    for (int x = 1; x <= 2; ++x)
      for (int c = 0; c < 3; ++c) g.rgb[3 * size_t(y * 4 + x) + size_t(c)] = 6.0f;  // the map's centre: the axis
  write_image(path("g.exr"), g, true);
  Image slide;
  slide.width = 2, slide.height = 1;
  slide.rgb = {1, 0, 0, 0, 0, 1};
  write_image(path("p.exr"), slide, true);
  PbrtLoad l = load(R"(WorldBegin
AttributeBegin
  Translate 0 5 0
  LightSource "goniometric" "string filename" "g.exr" "rgb I" [2 2 2] "float scale" 0.5
AttributeEnd
AttributeBegin
  Translate 1 0 0
  LightSource "projection" "string filename" "p.exr" "float fov" 60 "float power" 100
AttributeEnd
)");
  EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
  ASSERT_EQ(l.scene.lights.size(), 2u);
  const auto& gon = std::get<ImagePointLight>(l.scene.lights[0]);
  EXPECT_EQ(gon.p, Vec3(0, 5, 0));
  // Toward the world's +y (the light frame's +z after the swap): the map's centre, times I times scale.
  EXPECT_EQ(gon.intensity_toward(normalize(gon.to_light.vector(Vec3(0, 1, 0)))), Rgb(6.0f));
  EXPECT_EQ(gon.intensity_toward(normalize(gon.to_light.vector(Vec3(0, -1, 0)))), Rgb(1.0f));
  const auto& proj = std::get<ImagePointLight>(l.scene.lights[1]);
  EXPECT_EQ(proj.p, Vec3(1, 0, 0));
  EXPECT_NEAR(proj.power(), 100.0, 1e-3);
  EXPECT_NEAR(proj.window_y, std::tan(radians(30.0f)), 1e-6f);  // 60 degrees across the shorter side
  EXPECT_NEAR(proj.window_x, 2 * std::tan(radians(30.0f)), 1e-6f);
  // Left of the window's centre red, right of it blue.
  EXPECT_GT(proj.intensity_toward(normalize(Vec3(-0.3f, 0, 1))).r, 0.0f);
  EXPECT_GT(proj.intensity_toward(normalize(Vec3(0.3f, 0, 1))).b, 0.0f);
  const std::string world = "WorldBegin\n";
  EXPECT_NE(error(world + "LightSource \"projection\"\n").find("\"string filename\" is required"), std::string::npos);
  EXPECT_NE(error(world + "LightSource \"goniometric\" \"string filename\" \"p.exr\"\n").find("must be square"), std::string::npos);
  EXPECT_NE(error(world + "LightSource \"projection\" \"string filename\" \"p.exr\" \"float fov\" 200\n").find("fov must lie"),
            std::string::npos);
}

TEST_F(PbrtScene, DistantLightAndPower) {
  PbrtLoad l = load(R"(WorldBegin
Rotate 90 1 0 0
LightSource "distant" "point3 from" [0 0 0] "point3 to" [0 0 1] "rgb L" [2 2 2] "float illuminance" 3
LightSource "spot" "float power" 10 "float coneangle" 90 "float conedelta" 0
)");
  const auto& sun = std::get<DirectionalLight>(l.scene.lights.at(0));
  expect_near(sun.direction, Vec3(0, -1, 0));  // +z turned by 90 degrees about x
  EXPECT_EQ(sun.irradiance, Rgb(6.0f));
  // A spot of half-angle 90 degrees and no falloff covers 2 pi steradians.
  EXPECT_NEAR(std::get<SpotLight>(l.scene.lights.at(1)).intensity.r, 10 / (2 * kPi), 1e-5f);
}

TEST_F(PbrtScene, EnvironmentMapsUsePbrtsEqualAreaSquare) {
  // A 4x4 map: left column red, right column green, top row blue, bottom row white, and the
  // centre grey. pbrt's map puts +z at the centre, -z at the corners, +x at the right edge,
  // +y at the bottom edge.
  Image img{4, 4, std::vector<float>(48, 0.0f)};
  auto set = [&](int x, int y, Rgb c) {
    float* p = &img.rgb[3 * size_t(y * 4 + x)];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  };
  for (int i = 0; i < 4; ++i) set(0, i, Rgb(1, 0, 0)), set(3, i, Rgb(0, 1, 0)), set(i, 0, Rgb(0, 0, 1)), set(i, 3, Rgb(1, 1, 1));
  for (int x = 1; x < 3; ++x)
    for (int y = 1; y < 3; ++y) set(x, y, Rgb(0.5f));
  write_image(path("sky.exr"), img, true);
  PbrtLoad l = load("WorldBegin\nLightSource \"infinite\" \"string filename\" \"sky.exr\" \"float scale\" 2");
  const auto& env = std::get<EnvironmentLight>(l.scene.lights.at(0));
  auto L = [&](Vec3 d) { return env.emitted(d); };
  EXPECT_NEAR(L(Vec3(0, 0, 1)).r, 1.0f, 1e-4f);   // centre: grey 0.5, scale 2
  EXPECT_GT(L(Vec3(1, 0, 0)).g, 1.0f);            // right edge: green
  EXPECT_GT(L(Vec3(-1, 0, 0)).r, 1.0f);           // left edge: red
  EXPECT_GT(L(Vec3(0, -1, 0)).b, 1.0f);           // top edge: blue
  EXPECT_NEAR(L(Vec3(0, 1, 0)).b, 2.0f, 0.1f);    // bottom edge: white
  EXPECT_NEAR(L(Vec3(0.01f, 0.01f, -1)).r, 2.0f, 0.2f);  // a corner (the bottom-right one is white)
  EXPECT_NE(error("WorldBegin\nLightSource \"infinite\" \"string filename\" \"none.exr\""), "");
  // Negative texels would emit negative light; bright ones times a large scale, infinite light.
  img.rgb[5] = -1;
  write_image(path("dark.exr"), img, true);
  EXPECT_EQ(error("WorldBegin\nLightSource \"infinite\" \"string filename\" \"dark.exr\""),
            path("scene.pbrt") + ":2:1: error: LightSource \"infinite\": the emitted light is negative");
  img.rgb[5] = 10;
  write_image(path("bright.exr"), img, true);
  EXPECT_EQ(error("WorldBegin\nLightSource \"infinite\" \"string filename\" \"bright.exr\" \"float scale\" 3e38"),
            path("scene.pbrt") + ":2:1: error: LightSource \"infinite\": the emitted light is beyond the range of 32-bit floats");
}

}  // namespace
}  // namespace tray
