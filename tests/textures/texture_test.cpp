// Textures: lookups, filtering, wrapping, and textured materials in a render.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include "core/error.h"
#include "io/image_io.h"
#include "test_util.h"
#include "textures/noise.h"
#include "textures/texture.h"
#include "core/rng.h"

namespace tray {
namespace {

TEST(Texture, CheckerboardAlternates) {
  CheckerboardTexture c{Rgb(1.0f), Rgb(0.0f), UvTransform{Vec2(4, 4), Vec2(0, 0)}};
  EXPECT_EQ(c.eval(Vec2(0.1f, 0.1f)).r, 1.0f);
  EXPECT_EQ(c.eval(Vec2(0.3f, 0.1f)).r, 0.0f);
  EXPECT_EQ(c.eval(Vec2(0.3f, 0.3f)).r, 1.0f);
  EXPECT_EQ(c.eval(Vec2(-0.1f, 0.1f)).r, 0.0f);
  EXPECT_EQ(c.eval(Vec2(-0.3f, -0.1f)).r, 0.0f);
  EXPECT_EQ(c.eval(Vec2(-0.3f, -0.3f)).r, 1.0f);
}

TEST(Texture, CheckerboardFarBeyondTheRangeOfLong) {
  // Coordinates of 1e30 (or infinite): their floors do not fit a long, whose conversion would
  // be undefined (UBSan reports it); beyond 2^24 every float is an even integer.
  CheckerboardTexture c{Rgb(1.0f), Rgb(0.0f), UvTransform{Vec2(1e30f, 1e30f), Vec2(0, 0)}};
  EXPECT_EQ(c.eval(Vec2(0.5f, 0.25f)).r, 1.0f);
  EXPECT_EQ(c.eval(Vec2(-0.5f, 0.25f)).r, 1.0f);
  CheckerboardTexture far{Rgb(1.0f), Rgb(0.0f), UvTransform{Vec2(1, 1), Vec2(3e38f, 1e20f)}};
  EXPECT_EQ(far.eval(Vec2(0.5f, 0.5f)).r, 1.0f);
  EXPECT_EQ(far.eval(Vec2(3e38f, 0.5f)).r, 1.0f);  // the sum overflows to infinity
  CheckerboardTexture near_long{Rgb(1.0f), Rgb(0.0f), UvTransform{Vec2(1, 1), Vec2(9.3e18f, 0)}};
  EXPECT_EQ(near_long.eval(Vec2(0, 0)).r, 1.0f);
}

TEST(Texture, ImageIsBilinearBetweenTexelCentresAndRepeats) {
  auto texels = std::make_shared<std::vector<Rgb>>(std::vector<Rgb>{Rgb(0.0f), Rgb(1.0f), Rgb(2.0f), Rgb(3.0f)});
  ImageTexture t{2, 2, texels, {}};
  // Texel (0, 0) is the top-left: its centre is at (u, v) = (0.25, 0.75).
  EXPECT_NEAR(t.eval(Vec2(0.25f, 0.75f)).r, 0.0f, 1e-6f);
  EXPECT_NEAR(t.eval(Vec2(0.75f, 0.75f)).r, 1.0f, 1e-6f);
  EXPECT_NEAR(t.eval(Vec2(0.25f, 0.25f)).r, 2.0f, 1e-6f);
  EXPECT_NEAR(t.eval(Vec2(0.5f, 0.75f)).r, 0.5f, 1e-6f);
  EXPECT_NEAR(t.eval(Vec2(0.5f, 0.5f)).r, 1.5f, 1e-6f);
  // Repeats: one period away gives the same value; huge coordinates stay finite.
  EXPECT_NEAR(t.eval(Vec2(1.25f, -0.25f)).r, 0.0f, 1e-6f);
  EXPECT_TRUE(t.eval(Vec2(1e20f, -3e19f)).is_finite());
}

// The mean opacity of a mask: an image's alpha channel, 1 for an image marked opaque, else the
// average of the colour (a grey mask, a checkerboard).
TEST(Texture, AlphaMeanIsTheMeanOfEvalAlpha) {
  auto texels = std::make_shared<std::vector<Rgb>>(std::vector<Rgb>{Rgb(0.2f), Rgb(0.4f)});
  ImageTexture grey{2, 1, texels, {}};
  EXPECT_NEAR(texture_alpha_mean(Texture(grey)), 0.3f, 1e-6f);
  ImageTexture masked = grey;
  masked.alpha = std::make_shared<std::vector<float>>(std::vector<float>{0.1f, 0.7f});
  EXPECT_NEAR(texture_alpha_mean(Texture(masked)), 0.4f, 1e-6f);
  ImageTexture solid = grey;
  solid.opaque = true;
  EXPECT_EQ(texture_alpha_mean(Texture(solid)), 1.0f);
  CheckerboardTexture checks;
  checks.a = Rgb(0.0f), checks.b = Rgb(1.0f, 0.5f, 0.0f);
  EXPECT_NEAR(texture_alpha_mean(Texture(checks)), 0.25f, 1e-6f);
}

// Outside the unit square an image repeats, keeps its edge texels (clamp) or is black, which
// it blends with the edge over the last half texel; huge coordinates stay finite in each mode.
TEST(Texture, ImageWrapModes) {
  auto texels = std::make_shared<std::vector<Rgb>>(std::vector<Rgb>{Rgb(1, 0, 0), Rgb(0, 0, 1)});  // red left, blue right
  ImageTexture t{2, 1, texels, {}};
  auto r = [&](float u) { return t.eval(Vec2(u, 0.5f)); };
  EXPECT_EQ(r(1.25f), Rgb(1, 0, 0));
  EXPECT_EQ(r(1.0f), Rgb(0.5f, 0, 0.5f));  // between the last texel and the first again
  t.wrap = TextureWrap::kClamp;
  EXPECT_EQ(r(1.0f), Rgb(0, 0, 1));
  EXPECT_EQ(r(7.0f), Rgb(0, 0, 1));
  EXPECT_EQ(r(-3.0f), Rgb(1, 0, 0));
  EXPECT_EQ(r(0.5f), Rgb(0.5f, 0, 0.5f));
  t.wrap = TextureWrap::kBlack;
  EXPECT_EQ(r(1.0f), Rgb(0, 0, 0.5f));
  EXPECT_EQ(r(2.0f), Rgb(0.0f));
  EXPECT_EQ(r(0.5f), Rgb(0.5f, 0, 0.5f));
  for (TextureWrap w : {TextureWrap::kRepeat, TextureWrap::kClamp, TextureWrap::kBlack}) {
    t.wrap = w;
    EXPECT_TRUE(t.eval(Vec2(1e30f, -3e29f)).is_finite());
  }
  // From the scene files.
  auto dir = test::temp_dir("tex-wrap");
  write_image((dir / "rb.exr").string(), Image{2, 1, {1, 0, 0, 0, 0, 1}}, true);
  Scene json = parse_scene_json(fmt::format(R"({{"camera": {{"look_at": {{"eye": [0,0,5], "target": [0,0,0]}}}},
    "textures": [{{"name": "t", "type": "image", "file": "{}", "wrap": "black"}}]}})", (dir / "rb.exr").string()), "t.json");
  EXPECT_EQ(std::get<ImageTexture>(json.textures[0]).wrap, TextureWrap::kBlack);
  try {
    parse_scene_json(fmt::format(R"({{"camera": {{"look_at": {{"eye": [0,0,5], "target": [0,0,0]}}}},
      "textures": [{{"name": "t", "type": "image", "file": "{}", "wrap": "mirror"}}]}})", (dir / "rb.exr").string()), "t.json");
    ADD_FAILURE() << "wrap mirror accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("textures[0].wrap: unknown wrap \"mirror\""), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A checkerboard-textured plane seen straight on under a uniform environment with max_depth 1
// reflects exactly its albedo at every point: pixels inside a check are that check's albedo.
TEST(Texture, CheckerboardAlbedoInARender) {
  std::string json = R"({
    "render": {"resolution": [16, 16], "spp": 256, "max_depth": 1, "seed": 2},
    "camera": {"fov": 10, "look_at": {"eye": [0.5, 0.5, 5], "target": [0.5, 0.5, 0]}},
    "textures": [{"name": "checks", "type": "checkerboard", "colors": [0.9, 0.1], "scale": 2}],
    "materials": [{"name": "m", "type": "lambertian", "albedo": {"texture": "checks"}}],
    "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge_u": [3, 0, 0], "edge_v": [0, 3, 0], "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Scene scene;
  Film film = test::render_json(json, 0, &scene);
  // Classify pixels by the quad's uv at their centre.
  int checked = 0;
  std::vector<double> bright, dark;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      Ray r = scene.camera.generate_ray(float(x) + 0.5f, float(y) + 0.5f, Vec2(0.5f, 0.5f));
      Vec3 p = r.at(-r.o.z / r.d.z);
      float u = (p.x + 1) / 3, v = (p.y + 1) / 3;
      float fu = u * 2 - std::floor(u * 2), fv = v * 2 - std::floor(v * 2);
      if (fu < 0.15f || fu > 0.85f || fv < 0.15f || fv > 0.85f) continue;  // near an edge
      bool even = ((long(std::floor(u * 2)) + long(std::floor(v * 2))) & 1) == 0;
      (even ? bright : dark).push_back(test::pixel_mean(film, x, y, 0));
      ++checked;
    }
  ASSERT_GT(bright.size(), 5u);
  ASSERT_GT(dark.size(), 5u);
  auto b = test::mean_se(bright), d = test::mean_se(dark);
  EXPECT_NEAR(b.mean, 0.9, 5 * b.se + 1e-4);
  EXPECT_NEAR(d.mean, 0.1, 5 * d.se + 1e-4);
}

// A coated material's textures set its base's colour and its coating's roughness, and leave the
// layer's own albedo alone.
TEST(Texture, CoatedTexturesSetTheBaseAndTheCoating) {
  std::string json = R"({
    "render": {"resolution": [8, 8], "spp": 1},
    "camera": {"fov": 10, "look_at": {"eye": [0.5, 0.5, 5], "target": [0.5, 0.5, 0]}},
    "textures": [{"name": "checks", "type": "checkerboard", "colors": [0.9, 0.1], "scale": 2}],
    "materials": [{"name": "wood", "type": "coated", "albedo": {"texture": "checks"}, "roughness": {"texture": "checks"},
                   "layer_albedo": 0.3},
                  {"name": "metal", "type": "coated", "base": "conductor", "reflectance": {"texture": "checks"}}],
    "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge_u": [3, 0, 0], "edge_v": [0, 3, 0], "material": "wood"},
               {"type": "quad", "corner": [-1, -1, -1], "edge_u": [3, 0, 0], "edge_v": [0, 3, 0], "material": "metal"}]
  })";
  Scene scene;
  test::render_json(json, 0, &scene);
  auto at = [&](int m, Vec2 uv) { return std::get<Coated>(scene.materials[size_t(m)].at(TexturePoint{uv}, scene.textures).component(0).brdf); };
  const Vec2 even(0.25f, 0.25f), odd(0.75f, 0.25f);
  EXPECT_EQ(std::get<Lambertian>(at(0, even).base).albedo, Rgb(0.9f));
  EXPECT_EQ(std::get<Lambertian>(at(0, odd).base).albedo, Rgb(0.1f));
  EXPECT_EQ(at(0, odd).layer_albedo, Rgb(0.3f));
  EXPECT_NEAR(at(0, even).distribution.alpha_x, std::sqrt(0.9f), 1e-6f);
  const Conductor c = std::get<Conductor>(at(1, odd).base);
  EXPECT_NEAR(c.k.r, conductor_k_of_reflectance(Rgb(0.1f)).r / 1.5f, 1e-5f);
}

// A textured roughness gives, where the texture holds r, the bits of a material of roughness
// r: the plane's metal under a sky and a lamp, whose reflections never meet the plane again.
TEST(Texture, TexturedRoughnessIsTheRoughnessOfEachCheck) {
  auto scene_with = [](const std::string& roughness) {
    return fmt::format(R"({{
      "render": {{"resolution": [48, 48], "spp": 4, "max_depth": 3, "seed": 5}},
      "camera": {{"fov": 50, "look_at": {{"eye": [0, 3, 3], "target": [0, 0, 0]}}}},
      "textures": [{{"name": "rough", "type": "checkerboard", "colors": [0.02, 0.4], "scale": 3}}],
      "materials": [{{"name": "metal", "type": "conductor", "metal": "Au", "roughness": {}}}],
      "shapes": [
        {{"type": "quad", "corner": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4], "material": "metal"}},
        {{"type": "sphere", "center": [0, 2, -3], "radius": 0.8, "emission": {{"radiance": 6}}}}
      ],
      "lights": [{{"type": "infinite", "radiance": [0.2, 0.3, 0.5]}}]
    }})", roughness);
  };
  Film textured = test::render_json(scene_with(R"({"texture": "rough"})"));
  Film smooth = test::render_json(scene_with("0.02")), rough = test::render_json(scene_with("0.4"));
  int as_smooth = 0, as_rough = 0, differ = 0;
  const int n = 48 * 48;
  for (int i = 0; i < n; ++i) {
    const FilmPixel &t = textured.pixels()[i], &a = smooth.pixels()[i], &b = rough.pixels()[i];
    auto same = [&](const FilmPixel& q) { return t.sum[0].v == q.sum[0].v && t.sum[1].v == q.sum[1].v && t.sum[2].v == q.sum[2].v; };
    as_smooth += same(a);
    as_rough += same(b);
    differ += !(a.sum[0].v == b.sum[0].v);
  }
  // Every pixel whose samples all fall in one check is that check's material; those on the
  // checks' edges (and beyond the plane) are neither or both.
  EXPECT_GT(differ, n / 2) << "the two roughnesses must give different images for the test to mean something";
  EXPECT_GT(as_smooth, n / 4);
  EXPECT_GT(as_rough, n / 4);
  EXPECT_GT(as_smooth + as_rough, n * 3 / 4);
}

TEST(Texture, ImageTextureFromAFileAndErrors) {
  auto dir = test::temp_dir("tex");
  std::vector<float> px{0.25f, 0.5f, 1.0f};
  write_image((dir / "one.exr").string(), Image{1, 1, px}, true);
  std::string good = fmt::format(R"({{
    "render": {{"resolution": [4, 4], "spp": 64, "max_depth": 1}},
    "camera": {{"fov": 10, "look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": {{"type": "image", "file": "{}"}}}}],
    "shapes": [{{"type": "quad", "material": "m"}}],
    "lights": [{{"type": "infinite", "radiance": 1}}]
  }})", (dir / "one.exr").string());
  Film f = test::render_json(good);
  EXPECT_NEAR(test::pixel_mean(f, 2, 2, 0), 0.25, 0.03);
  EXPECT_NEAR(test::pixel_mean(f, 2, 2, 2), 1.0, 0.1);
  auto expect_error = [](const std::string& json, const std::string& what) {
    try {
      parse_scene_json(json, "t.json");
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": {"texture": "nope"}}]})", "materials[0].albedo: no texture named");
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": {"type": "image", "file": "missing.png"}}]})", "missing.png: error");
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "t", "type": "marble"}]})", "textures[0].type: unknown texture type");
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "quad", "emission": {"texture": {"texture": "nope"}}}]})", "shapes[0].emission.texture: no texture named");
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "quad", "emission": {"radiance": 1, "texture": 3}}]})", "shapes[0].emission.texture");
  // Constant and checkerboard values are reflectances, within [0, 1].
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "t", "type": "checkerboard", "colors": [0.5, [1, 1.5, 1]]}]})", "textures[0].colors[1]: 1.5 is out of range [0, 1]");
}

TEST(Texture, TexturedMixWeightsCountWithTheirLargestValues) {
  auto mix = [](const std::string& second) {
    return R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
      "materials": [{"name": "m", "type": "mix", "components": [
        {"weight": {"type": "constant", "value": 0.5}, "type": "lambertian"},
        {"weight": )" + second + R"(, "type": "mirror"}]}]})";
  };
  EXPECT_NO_THROW(parse_scene_json(mix(R"({"type": "constant", "value": 0.5})"), "t.json"));
  EXPECT_NO_THROW(parse_scene_json(mix("0.4"), "t.json"));
  try {
    parse_scene_json(mix(R"({"type": "checkerboard", "colors": [0.1, [0.2, 0.6, 0.2]]})"), "t.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: error: materials[0].components: the weights add up to more than 1"), std::string::npos) << e.what();
  }
}

TEST(Texture, ImageTexelsOutsideTheUnitRangeAreClampedWithAWarning) {
  auto dir = test::temp_dir("tex-clamp");
  std::vector<float> px{2.0f, 0.5f, -1.0f, 0.25f, 0.25f, 0.25f};
  write_image((dir / "hot.exr").string(), Image{2, 1, px}, true);
  std::string json = fmt::format(R"({{
    "camera": {{"look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
    "materials": [{{"name": "m", "type": "lambertian", "albedo": {{"type": "image", "file": "{}"}}}}]
  }})", (dir / "hot.exr").string());
  ::testing::internal::CaptureStderr();
  Scene scene = parse_scene_json(json, "t.json");
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "t.json: warning: materials[0].albedo: 2 texel values of " + (dir / "hot.exr").string() + " outside [0, 1] were clamped\n");
  const auto& t = std::get<ImageTexture>(scene.textures.at(0));
  EXPECT_EQ((*t.texels)[0], Rgb(1.0f, 0.5f, 0.0f));
  EXPECT_EQ((*t.texels)[1], Rgb(0.25f));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray

namespace tray {
namespace {

// A JSON conductor given by its reflectance: a colour, or a texture evaluated at each hit.
// Four corners interpolated bilinearly, held at the edge outside the unit square; its mean
// over (u, v) follows the coordinate transform.
TEST(Texture, BilerpInterpolatesItsCorners) {
  BilerpTexture b{Rgb(0.0f), Rgb(1, 0, 0), Rgb(0, 1, 0), Rgb(0, 0, 1), {}};
  const Texture t = b;
  EXPECT_EQ(eval_texture(t, Vec2(0, 0)), Rgb(0.0f));
  EXPECT_EQ(eval_texture(t, Vec2(1, 0)), Rgb(1, 0, 0));
  EXPECT_EQ(eval_texture(t, Vec2(0, 1)), Rgb(0, 1, 0));
  EXPECT_EQ(eval_texture(t, Vec2(1, 1)), Rgb(0, 0, 1));
  const Rgb mid = eval_texture(t, Vec2(0.25f, 0.5f));  // (1 - s)(1 - t) v00 + s (1 - t) v10 + (1 - s) t v01 + s t v11
  EXPECT_FLOAT_EQ(mid.r, 0.25f * 0.5f);
  EXPECT_FLOAT_EQ(mid.g, 0.75f * 0.5f);
  EXPECT_FLOAT_EQ(mid.b, 0.25f * 0.5f);
  EXPECT_EQ(eval_texture(t, Vec2(3, -2)), Rgb(1, 0, 0));  // the nearest corner, no extrapolation
  EXPECT_EQ(eval_texture(t, Vec2(std::nanf(""), 1)), Rgb(0, 1, 0));
  const Rgb mean = texture_mean(t);
  EXPECT_NEAR(mean.r, 0.25f, 1e-6f);
  EXPECT_NEAR(mean.b, 0.25f, 1e-6f);
  b.uv.scale = Vec2(0.5f, 1);  // only the left half of the square: v10's weight shrinks
  EXPECT_NEAR(texture_mean(Texture(b)).r, 0.125f, 1e-6f);
  Scene scene = parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "fade", "type": "bilerp", "colors": [0, [1, 0, 0], [0, 1, 0], [0, 0, 1]], "scale": [2, 1]}],
    "materials": [{"name": "m", "type": "lambertian", "albedo": {"texture": "fade"}}]})", "t.json");
  EXPECT_EQ(eval_texture(scene.textures.at(0), Vec2(0.5f, 0)), Rgb(1, 0, 0));
}

// JSON solid textures: placed by their transform; noise read unclamped as a bump map.
TEST(Texture, JsonSolidTexturesArePlacedByTheirTransform) {
  Scene scene = parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "cubes", "type": "solid_checkerboard", "colors": [[1, 0, 0], 0], "transform": {"scale": 2}},
                 {"name": "stone", "type": "noise", "pattern": "marble", "variation": 0.7, "octaves": 5, "transform": {"translate": [1, 0, 0]}},
                 {"name": "spots", "type": "dots", "colors": [1, 0], "scale": 10}],
    "materials": [{"name": "m", "type": "lambertian", "albedo": {"texture": "cubes"}},
                  {"name": "s", "type": "lambertian", "albedo": {"texture": "stone"},
                   "bump_map": {"type": "noise", "transform": {"scale": 0.1}}, "bump_scale": 0.01}]})", "t.json");
  const Texture& cubes = scene.textures.at(0);
  EXPECT_EQ(eval_texture(cubes, TexturePoint{Vec2(0, 0), Vec3(1.5f, 0.5f, 0.5f)}), Rgb(1, 0, 0));  // cubes of 2 units
  EXPECT_EQ(eval_texture(cubes, TexturePoint{Vec2(0, 0), Vec3(2.5f, 0.5f, 0.5f)}), Rgb(0.0f));
  const auto& stone = std::get<NoiseTexture>(scene.textures.at(1));
  EXPECT_EQ(stone.pattern, NoiseTexture::Pattern::kMarble);
  EXPECT_EQ(stone.octaves, 5);
  EXPECT_FLOAT_EQ(stone.variation, 0.7f);
  EXPECT_EQ(stone.to_texture.point(Vec3(1, 2, 3)), Vec3(0, 2, 3));
  EXPECT_TRUE(std::holds_alternative<DotsTexture>(scene.textures.at(2)));
  const Material& s = scene.materials.at(1);
  ASSERT_GE(s.bump_map(), 0);
  const auto& bump = std::get<NoiseTexture>(scene.textures.at(size_t(s.bump_map())));
  EXPECT_FALSE(bump.clamp);
  const Vec3 p(0.37f, 0.81f, -0.2f);
  EXPECT_NEAR(bump.eval(TexturePoint{Vec2(0, 0), p}).r, fbm(p * 10.0f, 0.5f, 8), 1e-5f);  // heights below 0 kept
  auto error = [](const std::string& texture) {
    return test::input_error_of([&] {
      parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}}, "textures": [)" + texture + "]}", "t.json");
    });
  };
  EXPECT_NE(error(R"({"name": "n", "type": "noise", "scale": 2})").find("textures[0].scale: a solid texture takes a \"transform\""),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "n", "type": "noise", "pattern": "plaid"})").find("unknown pattern \"plaid\""), std::string::npos);
  EXPECT_NE(error(R"({"name": "n", "type": "checkerboard", "transform": {"scale": 2}})").find("textures[0].transform: unknown key"),
            std::string::npos);
}

TEST(Texture, JsonScaleAndMixCombineTextures) {
  Scene scene = parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "checks", "type": "checkerboard", "colors": [[1, 0, 0], [0, 0, 1]], "scale": 2},
                 {"name": "dim", "type": "scale", "textures": [{"texture": "checks"}, 0.5]},
                 {"name": "m", "type": "mix", "textures": [{"texture": "checks"}, [0, 1, 0]],
                  "amount": {"type": "checkerboard", "colors": [0, 1]}}],
    "materials": [{"name": "a", "type": "lambertian", "albedo": {"texture": "dim"}},
                  {"name": "b", "type": "lambertian", "albedo": {"type": "mix", "textures": [[1, 1, 1], [0, 0, 0]], "amount": 0.25}}]})",
                                 "t.json");
  const Texture& dim = scene.textures.at(1);
  EXPECT_EQ(eval_texture(dim, Vec2(0.1f, 0.1f)), Rgb(0.5f, 0, 0));
  EXPECT_EQ(eval_texture(dim, Vec2(0.6f, 0.1f)), Rgb(0, 0, 0.5f));
  const Texture& m = scene.textures.at(3);  // after its inline amount: 0 on even unit squares, 1 on odd ones
  EXPECT_EQ(eval_texture(m, Vec2(0.6f, 0.1f)), Rgb(0, 0, 1));
  EXPECT_EQ(eval_texture(m, Vec2(1.2f, 0.1f)), Rgb(0, 1, 0));
  const Material b = scene.materials.at(1).at(Vec2(0.5f, 0.5f), scene.textures);
  EXPECT_EQ(std::get<Lambertian>(b.component(0).brdf).albedo, Rgb(0.75f));
  auto error = [](const std::string& texture) {
    return test::input_error_of([&] {
      parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}}, "textures": [)" + texture + "]}", "t.json");
    });
  };
  EXPECT_NE(error(R"({"name": "s", "type": "scale", "textures": [0.5]})").find("textures[0].textures: expected 2 textures or colours"),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "s", "type": "mix", "textures": [0, 1], "amount": 2})").find("textures[0].amount: 2 is out of range"),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "s", "type": "scale", "textures": [{"texture": "nope"}, 1]})").find("textures[0].textures[0]: no texture named"),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "s", "type": "direction_mix", "textures": [0, 1], "direction": [0, 0, 0]})").find("textures[0].direction: expected a vector other than 0"),
            std::string::npos);
  // Each texture naming the one before it twice: the sixth would take 94 textures a lookup.
  std::string chain = R"({"name": "t0", "type": "checkerboard"})";
  for (int i = 1; i <= 5; ++i) chain += fmt::format(R"(, {{"name": "t{}", "type": "mix", "textures": [{{"texture": "t{}"}}, {{"texture": "t{}"}}]}})", i, i - 1, i - 1);
  EXPECT_NE(error(chain).find("textures[5]: a lookup of this texture would evaluate more than 64 textures"), std::string::npos);
}

TEST(Texture, ConductorReflectanceIsTexturable) {
  Scene scene = parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "r", "type": "checkerboard", "colors": [[0.9, 0.6, 0.2], 0.3]}],
    "materials": [{"name": "gold", "type": "conductor", "reflectance": [0.9, 0.6, 0.2], "roughness": 0.1},
                  {"name": "patchy", "type": "conductor", "reflectance": {"texture": "r"}}]})", "t.json");
  auto k = [&](int i, Vec2 uv) {
    const Material& m = scene.materials[size_t(i)];
    return std::get<Conductor>((m.textured() ? m.at(uv, scene.textures) : m).component(0).brdf).k;
  };
  EXPECT_EQ(k(0, Vec2(0.5f, 0.5f)), conductor_k_of_reflectance(Rgb(0.9f, 0.6f, 0.2f)));
  EXPECT_EQ(k(1, Vec2(0.25f, 0.25f)), conductor_k_of_reflectance(Rgb(0.9f, 0.6f, 0.2f)));
  EXPECT_EQ(k(1, Vec2(1.25f, 0.25f)), conductor_k_of_reflectance(Rgb(0.3f)));  // the next check along u
  try {
    parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
      "materials": [{"name": "m", "type": "conductor", "reflectance": 0.5, "metal": "Au"}]})", "t.json");
    ADD_FAILURE() << "reflectance with metal accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("materials[0].reflectance: give one of"), std::string::npos) << e.what();
  }
}

TEST(Texture, SheetTransmittanceIsTexturable) {
  Scene scene = parse_scene_json(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "textures": [{"name": "t", "type": "checkerboard", "colors": [[0.5, 0.6, 0.2], 0.1]}],
    "materials": [{"name": "leaf", "type": "diffuse_transmission", "reflectance": 0.2, "transmittance": {"texture": "t"}}]})", "t.json");
  auto sheet = [&](Vec2 uv) { return std::get<DiffuseTransmission>(scene.materials[0].at(uv, scene.textures).component(0).brdf); };
  EXPECT_EQ(sheet(Vec2(0.25f, 0.25f)).transmittance, Rgb(0.5f, 0.6f, 0.2f));
  EXPECT_EQ(sheet(Vec2(1.25f, 0.25f)).transmittance, Rgb(0.1f));
  EXPECT_EQ(sheet(Vec2(1.25f, 0.25f)).reflectance, Rgb(0.2f));
}

// An emission texture multiplies the emitter's radiance at each point: seen straight on, every
// pixel inside a check is the check's radiance exactly.
TEST(Texture, EmissionTexturesShowOnTheEmitter) {
  Film film = test::render_json(R"({
    "render": {"resolution": [16, 16], "spp": 4, "max_depth": 1},
    "camera": {"type": "orthographic", "view_size": 2, "look_at": {"eye": [0, 0, 2], "target": [0, 0, 0]}},
    "textures": [{"name": "checks", "type": "checkerboard", "colors": [1, 0.25], "scale": 4}],
    "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0],
                "emission": {"radiance": [2, 4, 8], "texture": {"texture": "checks"}}}]
  })");
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      // Image right is +x and up +y; the quad's (u, v) = ((x + 1) / 2, (y + 1) / 2).
      const float u = (float(x) + 0.5f) / 16, v = 1 - (float(y) + 0.5f) / 16;
      const bool even = ((int(u * 4) + int(v * 4)) & 1) == 0;
      EXPECT_FLOAT_EQ(float(test::pixel_mean(film, x, y, 2)), even ? 8.0f : 2.0f) << x << ", " << y;
    }
}

// A constant emission texture c on radiance L gives the bits of radiance L c, in an image made
// of light reached by shadow rays and by BRDF-sampled rays (MIS) alike, for a quad and a mesh.
TEST(Texture, ConstantEmissionTexturesGiveTheBitsOfTheirProduct) {
  for (const char* shape : {R"("type": "quad", "corner": [-0.5, 2, -0.5], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0])",
                            R"("type": "sphere", "center": [0, 2, 0], "radius": 0.4)"}) {
    SCOPED_TRACE(shape);
    auto scene = [&](const std::string& emission) {
      return fmt::format(R"({{
        "render": {{"resolution": [24, 24], "spp": 8, "max_depth": 3, "seed": 5}},
        "camera": {{"fov": 60, "look_at": {{"eye": [0, 1.5, 3], "target": [0, 0, 0]}}}},
        "textures": [{{"name": "quarter", "type": "constant", "value": 0.25}}],
        "materials": [{{"name": "m", "type": "plastic", "albedo": 0.6, "roughness": 0.3}}],
        "shapes": [{{"type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "m"}},
                   {{{}, "emission": {}}}]
      }})",
                         shape, emission);
    };
    Film a = test::render_json(scene(R"({"radiance": 8, "texture": {"texture": "quarter"}, "two_sided": true})"));
    Film b = test::render_json(scene(R"({"radiance": 2, "two_sided": true})"));
    double lit = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) {
      ASSERT_EQ(a.pixels()[i].sum[0].value(), b.pixels()[i].sum[0].value()) << "pixel " << i;
      lit += a.pixels()[i].sum[0].value();
    }
    EXPECT_GT(lit, 0);
  }
}

// Solid textures read the world point through the transform into texture space.
TEST(Texture, SolidCheckerboardsAlternateInUnitCubesOfTextureSpace) {
  Checkerboard3DTexture c{Rgb(1.0f), Rgb(0.0f), Transform::translate(Vec3(-10, 0, 0))};
  EXPECT_EQ(eval_texture(Texture(c), TexturePoint{Vec2(0, 0), Vec3(10.5f, 0.5f, 0.5f)}).r, 1.0f);
  EXPECT_EQ(eval_texture(Texture(c), TexturePoint{Vec2(0, 0), Vec3(11.5f, 0.5f, 0.5f)}).r, 0.0f);
  EXPECT_EQ(eval_texture(Texture(c), TexturePoint{Vec2(0, 0), Vec3(11.5f, -0.5f, 0.5f)}).r, 1.0f);
  EXPECT_EQ(eval_texture(Texture(c), TexturePoint{Vec2(0, 0), Vec3(10.5f, 0.5f, -2.5f)}).r, 0.0f);
  EXPECT_EQ(eval_texture(Texture(c), TexturePoint{Vec2(0, 0), Vec3(1e30f, 0.5f, 0.5f)}).r, 1.0f);  // huge: even
}

TEST(Texture, NoisePatternsAreClampedReflectancesOrRawHeights) {
  NoiseTexture n;
  n.to_texture = Transform::scale(Vec3(3.0f));
  Pcg32 rng(9, 1);
  int below = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(rng.next_float(), rng.next_float(), rng.next_float());
    const Rgb clamped = n.eval(TexturePoint{Vec2(0, 0), p});
    NoiseTexture raw = n;
    raw.clamp = false;
    const float h = raw.eval(TexturePoint{Vec2(0, 0), p}).r;
    EXPECT_FLOAT_EQ(h, fbm(p * 3.0f, 0.5f, 8));
    EXPECT_EQ(clamped.r, std::clamp(h, 0.0f, 1.0f));
    EXPECT_LE(std::fabs(h), noise_texture_bound(raw));
    below += h < 0;
  }
  EXPECT_GT(below, 400);  // heights are negative about half the time
  // Marble: pbrt's greys and blues, never beyond 1.5 times the spline's 0.6.
  n.pattern = NoiseTexture::Pattern::kMarble;
  n.clamp = false;
  for (int i = 0; i < 2000; ++i) {
    const Rgb c = n.eval(TexturePoint{Vec2(0, 0), Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * 10.0f});
    EXPECT_GE(std::min({c.r, c.g, c.b}), 0.2f * 1.5f - 1e-5f);
    EXPECT_LE(c.max(), 0.9f + 1e-5f);
    EXPECT_GE(c.b, c.r - 0.03f - 1e-5f);  // blue-grey: never warmer than 1.5 times its one warm grey (0.6, 0.59, 0.58)
  }
  // The mean of a pattern is sampled over space: wrinkled turbulence is positive.
  n.pattern = NoiseTexture::Pattern::kWrinkled;
  EXPECT_GT(texture_mean(Texture(n)).r, 0.2f);
}

// Means are kept by the pattern's parameters: every parameter that changes the values changes
// the mean, the placement does not.
TEST(Texture, NoiseMeansFollowEveryParameterButThePlacement) {
  NoiseTexture n;
  n.clamp = false;
  n.pattern = NoiseTexture::Pattern::kWrinkled;
  const float base = texture_mean(Texture(n)).r;
  NoiseTexture moved = n;
  moved.to_texture = Transform::translate(Vec3(5, 1, 2));
  EXPECT_EQ(texture_mean(Texture(moved)).r, base);
  NoiseTexture twice = n;
  twice.gain = 2;
  EXPECT_NEAR(texture_mean(Texture(twice)).r, 2 * base, 1e-5f * base);
  NoiseTexture fewer = n;
  fewer.octaves = 1;
  EXPECT_NE(texture_mean(Texture(fewer)).r, base);
  NoiseTexture smoother = n;
  smoother.omega = 0.25f;
  EXPECT_NE(texture_mean(Texture(smoother)).r, base);
  NoiseTexture fbm_raw = n;
  fbm_raw.pattern = NoiseTexture::Pattern::kFbm;
  NoiseTexture fbm_clamped = fbm_raw;
  fbm_clamped.clamp = true;
  EXPECT_GT(texture_mean(Texture(fbm_clamped)).r, texture_mean(Texture(fbm_raw)).r);  // the negative half becomes 0
  EXPECT_EQ(texture_mean(Texture(n)).r, base);  // asked again
}

TEST(Texture, DotsAreEitherColourAndCoverAFractionOfTheSquares) {
  DotsTexture d{Rgb(1, 0, 0), Rgb(0, 0, 1), UvTransform{Vec2(8, 8), Vec2(0, 0)}};
  int inside = 0;
  const int n = 256;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Rgb c = d.eval(Vec2((float(i) + 0.5f) / n, (float(j) + 0.5f) / n));
      EXPECT_TRUE(c == Rgb(1, 0, 0) || c == Rgb(0, 0, 1));
      inside += c.r > 0;
    }
  // A dot of radius 0.35 (area 0.385) in the squares whose noise is positive, about half.
  const double fraction = double(inside) / (n * n);
  EXPECT_GT(fraction, 0.05);
  EXPECT_LT(fraction, 0.39);
}

// Composite textures evaluate their textures at the same point: a product, and a mix by the
// amount's value, taking one texture alone where the amount is 0 or 1.
TEST(Texture, CompositesAreProductsAndMixesOfTheirTexturesAtEachPoint) {
  const CheckerboardTexture checks{Rgb(1, 0.5f, 0), Rgb(0, 0.25f, 1), UvTransform{Vec2(3, 5), Vec2(0.1f, 0)}};
  const BilerpTexture ramp{Rgb(0.0f), Rgb(1.0f), Rgb(0.0f), Rgb(1.0f), UvTransform{}};  // the value is u
  const ConstantTexture grey{Rgb(0.5f)};
  const auto product = make_composite(CompositeTexture::Op::kScale, checks, grey);
  const auto mix = make_composite(CompositeTexture::Op::kMix, checks, grey, Texture(ramp));
  ASSERT_TRUE(product && mix);
  EXPECT_EQ(product->cost, 3u);
  EXPECT_EQ(mix->cost, 4u);
  Pcg32 rng(7, 3);
  for (int i = 0; i < 200; ++i) {
    const Vec2 uv(rng.next_float(), rng.next_float());
    const Rgb c = checks.eval(uv);
    EXPECT_EQ(product->eval(uv), c * Rgb(0.5f));
    const float t = ramp.eval(uv).average();  // u, within rounding
    EXPECT_NEAR(t, uv.x, 1e-6f);
    EXPECT_EQ(mix->eval(uv), c * (1 - t) + Rgb(0.5f) * t);
  }
  EXPECT_EQ(mix->eval(Vec2(0, 0.3f)), checks.eval(Vec2(0, 0.3f)));  // amount 0: the first alone
  EXPECT_EQ(mix->eval(Vec2(1, 0.3f)), Rgb(0.5f));                   // amount 1: the second alone
  // Means from the textures' means; values clamped to [0, 1] unless asked for raw heights.
  EXPECT_EQ(texture_mean(*product), texture_mean(checks) * Rgb(0.5f));
  const auto bright = make_composite(CompositeTexture::Op::kScale, ConstantTexture{Rgb(2.0f)}, ConstantTexture{Rgb(0.75f, 0.25f, -1)});
  const auto raw = make_composite(CompositeTexture::Op::kScale, ConstantTexture{Rgb(2.0f)}, ConstantTexture{Rgb(0.75f, 0.25f, -1)}, std::nullopt, false);
  EXPECT_EQ(bright->eval(Vec2(0.5f, 0.5f)), Rgb(1, 0.5f, 0));
  EXPECT_EQ(raw->eval(Vec2(0.5f, 0.5f)), Rgb(1.5f, 0.5f, -2));
  EXPECT_EQ(eval_texture(Texture(*mix), Vec2(0.25f, 0.5f)), mix->eval(Vec2(0.25f, 0.5f)));
}

// A direction mix weighs its first texture by |n . dir| for the surface's normal n.
TEST(Texture, DirectionMixesFollowTheSurfaceNormal) {
  auto m = make_composite(CompositeTexture::Op::kDirectionMix, ConstantTexture{Rgb(1, 0, 0)}, ConstantTexture{Rgb(0, 0, 1)});
  ASSERT_TRUE(m);
  m->dir = Vec3(0, 1, 0);
  auto at = [&](Vec3 n) { return m->eval(TexturePoint{Vec2(0.3f, 0.3f), Vec3(0.0f), n}); };
  EXPECT_EQ(at(Vec3(0, 1, 0)), Rgb(1, 0, 0));
  EXPECT_EQ(at(Vec3(0, -1, 0)), Rgb(1, 0, 0));  // either side
  EXPECT_EQ(at(Vec3(1, 0, 0)), Rgb(0, 0, 1));
  const float c = std::cos(1.0f);
  const Rgb tilted = at(Vec3(std::sin(1.0f), c, 0));
  EXPECT_NEAR(tilted.r, c, 1e-6f);
  EXPECT_NEAR(tilted.b, 1 - c, 1e-6f);
  EXPECT_EQ(texture_mean(*m), Rgb(0.5f, 0, 0.5f));
}

// In a render: a plane under a sky of radiance 1 shows its albedo, here the direction mix of
// 0.9 and 0.1 for a direction 45 degrees from the plane's normal.
TEST(Texture, DirectionMixInARender) {
  std::string json = R"({
    "render": {"resolution": [8, 8], "spp": 64, "max_depth": 1, "seed": 3},
    "camera": {"fov": 10, "look_at": {"eye": [0.5, 0.5, 5], "target": [0.5, 0.5, 0]}},
    "materials": [{"name": "m", "type": "lambertian",
                   "albedo": {"type": "direction_mix", "textures": [0.9, 0.1], "direction": [1, 0, 1]}}],
    "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge_u": [3, 0, 0], "edge_v": [0, 3, 0], "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]
  })";
  Film film = test::render_json(json, 0);
  std::vector<double> values;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) values.push_back(test::pixel_mean(film, x, y, 0));
  const auto m = test::mean_se(values);
  const double t = std::sqrt(0.5);
  EXPECT_NEAR(m.mean, 0.9 * t + 0.1 * (1 - t), 5 * m.se + 1e-4);
}

// A composite that names the one before it twice at every step doubles its work at each: the
// cost that a lookup takes stops it at kMaxCompositeCost textures.
TEST(Texture, CompositeCostsAreBounded) {
  Texture t = CheckerboardTexture{};
  uint32_t expected = 1;
  int steps = 0;
  for (;; ++steps) {
    auto next = make_composite(CompositeTexture::Op::kMix, t, t, Texture(ConstantTexture{Rgb(0.3f)}));
    const uint32_t cost = 2 * expected + 2;
    if (!next) {
      EXPECT_GT(cost, kMaxCompositeCost);
      break;
    }
    EXPECT_EQ(next->cost, cost);
    EXPECT_LE(next->cost, kMaxCompositeCost);
    expected = cost;
    t = *next;
  }
  EXPECT_EQ(steps, 4);  // costs 4, 10, 22, 46; the fifth would be 94
  EXPECT_EQ(texture_cost(t), 46u);
}

}  // namespace
}  // namespace tray
