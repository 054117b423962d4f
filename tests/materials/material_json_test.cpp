// Reading the BRDF models from JSON (defaults, fields, ranges, errors), and furnace renders of
// the new models: in a uniform environment of radiance 1, lossless glass and a white plastic
// look exactly like the environment.
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/material_json.h"
#include "io/scene_json.h"
#include "io/tensor_writer.h"
#include "materials/measured_test_util.h"
#include "materials/metal_ior.h"
#include "test_util.h"

namespace tray {
namespace {

const std::string kFile = "test.json";

Brdf read(const std::string& text) {
  Json j = parse_json(text, kFile);
  JsonObject o(j, JsonPath{&kFile, "materials[0]"});
  Brdf b = read_brdf(o, o.string("type"));
  o.finish();
  return b;
}

// The message of the error reading text throws, or "" when it reads.
std::string error(const std::string& text) {
  return test::input_error_of([&] { read(text); });
}

TEST(MaterialJson, Phong) {
  auto p = std::get<Phong>(read(R"({"type": "phong", "specular": [0.1, 0.2, 0.3], "exponent": 50})"));
  EXPECT_EQ(p.specular, Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(p.exponent, 50.0f);
  EXPECT_EQ(std::get<Phong>(read(R"({"type": "phong", "ks": 0.7})")).specular, Rgb(0.7f));
  EXPECT_EQ(std::get<Phong>(read(R"({"type": "phong"})")).exponent, 20.0f);
  EXPECT_NE(error(R"({"type": "phong", "ks": 0.7, "specular": 0.2})").find("not both"), std::string::npos);
  EXPECT_NE(error(R"({"type": "phong", "exponent": 0})").find("materials[0].exponent"), std::string::npos);
  EXPECT_NE(error(R"({"type": "phong", "ks": 1.5})").find("out of range"), std::string::npos);
}

TEST(MaterialJson, OrenNayarMirrorDielectric) {
  auto on = std::get<OrenNayar>(read(R"({"type": "oren_nayar", "albedo": 0.3, "sigma": 45})"));
  EXPECT_NEAR(on.sigma, M_PI / 4, 1e-6);
  EXPECT_EQ(on.albedo, Rgb(0.3f));
  EXPECT_NEAR(std::get<OrenNayar>(read(R"({"type": "oren_nayar"})")).sigma, radians(20), 1e-6);
  EXPECT_NE(error(R"({"type": "oren_nayar", "sigma": 95})").find("out of range"), std::string::npos);
  EXPECT_EQ(std::get<Mirror>(read(R"({"type": "mirror"})")).reflectance, Rgb(1.0f));
  EXPECT_EQ(std::get<Mirror>(read(R"({"type": "mirror", "reflectance": [1, 0.5, 0]})")).reflectance, Rgb(1, 0.5f, 0));
  auto d = std::get<Dielectric>(read(R"({"type": "dielectric", "eta": 1.33, "thin": true})"));
  EXPECT_FLOAT_EQ(d.eta, 1.33f);
  EXPECT_TRUE(d.thin);
  EXPECT_FLOAT_EQ(std::get<Dielectric>(read(R"({"type": "dielectric"})")).eta, 1.5f);
  EXPECT_NE(error(R"({"type": "dielectric", "eta": 0})").find("positive"), std::string::npos);
  EXPECT_NE(error(R"({"type": "dielectric", "thin": 1})").find("true or false"), std::string::npos);
  EXPECT_NE(error(R"({"type": "mirror", "albedo": 1})").find("unknown key"), std::string::npos);
}

TEST(MaterialJson, Conductor) {
  auto au = std::get<Conductor>(read(R"({"type": "conductor", "metal": "Au", "roughness": 0.25})"));
  EXPECT_EQ(au.eta, find_metal("Au")->eta);
  EXPECT_FLOAT_EQ(au.distribution.alpha_x, 0.5f);
  EXPECT_FLOAT_EQ(au.distribution.alpha_y, 0.5f);
  auto c = std::get<Conductor>(read(R"({"type": "conductor", "eta": [0.2, 0.3, 0.4], "k": 3, "alpha": 0.2})"));
  EXPECT_EQ(c.k, Rgb(3.0f));
  EXPECT_FLOAT_EQ(c.distribution.alpha_x, 0.2f);
  auto an = std::get<Conductor>(read(R"({"type": "conductor", "metal": "Al", "roughness_u": 0.04, "roughness_v": 0.16})"));
  EXPECT_FLOAT_EQ(an.distribution.alpha_x, 0.2f);
  EXPECT_FLOAT_EQ(an.distribution.alpha_y, 0.4f);
  auto cu = std::get<Conductor>(read(R"({"type": "conductor"})"));
  EXPECT_EQ(cu.k, find_metal("Cu")->k);
  EXPECT_TRUE(cu.distribution.is_smooth());
  EXPECT_NE(error(R"({"type": "conductor", "metal": "Pb"})").find("Ag, Al, Au, Cu"), std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "metal": "Au", "k": 1})").find("not both"), std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "eta": 1})").find("both \"eta\" and \"k\""), std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "eta": 0, "k": 0})").find("both be zero"), std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "roughness": 0.1, "alpha": 0.1})").find("not both"), std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "roughness": 0.1, "roughness_u": 0.1, "roughness_v": 0.1})").find("anisotropic"),
            std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "roughness_u": 0.1})").find("both a _u and a _v"), std::string::npos);
  EXPECT_NE(error(R"({"type": "conductor", "roughness": 1.5})").find("out of range"), std::string::npos);
}

TEST(MaterialJson, RoughDielectricAndPlastic) {
  auto rd = std::get<RoughDielectric>(read(R"({"type": "rough_dielectric", "eta": 1.33, "roughness": 0.09})"));
  EXPECT_FLOAT_EQ(rd.eta, 1.33f);
  EXPECT_NEAR(rd.distribution.alpha_x, 0.3f, 1e-6f);
  EXPECT_NEAR(std::get<RoughDielectric>(read(R"({"type": "rough_dielectric"})")).distribution.alpha_y, 0.1f, 1e-6f);
  auto p = std::get<Plastic>(read(R"({"type": "plastic", "albedo": [0.5, 0.2, 0.1], "eta": 1.4, "roughness": 0.04})"));
  EXPECT_EQ(p.albedo(), Rgb(0.5f, 0.2f, 0.1f));
  EXPECT_FLOAT_EQ(p.eta(), 1.4f);
  EXPECT_NEAR(p.distribution().alpha_x, 0.2f, 1e-6f);
  EXPECT_TRUE(std::get<Plastic>(read(R"({"type": "plastic"})")).distribution().is_smooth());
  EXPECT_NE(error(R"({"type": "plastic", "eta": -1})").find("out of range"), std::string::npos);
}

TEST(MaterialJson, Coated) {
  auto d = std::get<Coated>(read(R"({"type": "coated"})"));
  EXPECT_FLOAT_EQ(d.eta, 1.5f);
  EXPECT_TRUE(d.distribution.is_smooth());
  EXPECT_EQ(std::get<Lambertian>(d.base).albedo, Rgb(0.5f));
  EXPECT_FLOAT_EQ(d.thickness, 0.01f);
  EXPECT_TRUE(d.layer_albedo.is_black());
  EXPECT_EQ(d.max_depth, 10);
  EXPECT_EQ(d.samples, 1);
  auto w = std::get<Coated>(read(R"({"type": "coated", "albedo": [0.6, 0.3, 0.1], "eta": 1.4, "roughness": 0.04,
      "thickness": 0.2, "layer_albedo": 0.5, "g": -0.2, "max_depth": 30, "samples": 2})"));
  EXPECT_EQ(std::get<Lambertian>(w.base).albedo, Rgb(0.6f, 0.3f, 0.1f));
  EXPECT_NEAR(w.distribution.alpha_x, 0.2f, 1e-6f);
  EXPECT_FLOAT_EQ(w.thickness, 0.2f);
  EXPECT_EQ(w.layer_albedo, Rgb(0.5f));
  EXPECT_FLOAT_EQ(w.g, -0.2f);
  EXPECT_EQ(w.max_depth, 30);
  EXPECT_EQ(w.samples, 2);
  // A conductor base: its indices seen from inside the coating; a reflectance as given.
  auto gold = std::get<Coated>(read(R"({"type": "coated", "base": "conductor", "metal": "Au", "base_roughness": 0.09, "eta": 1.6})"));
  const Conductor& au = std::get<Conductor>(gold.base);
  EXPECT_NEAR(au.eta.r, find_metal("Au")->eta.r / 1.6f, 1e-6f);
  EXPECT_NEAR(au.k.b, find_metal("Au")->k.b / 1.6f, 1e-6f);
  EXPECT_NEAR(au.distribution.alpha_y, 0.3f, 1e-6f);
  auto r = std::get<Coated>(read(R"({"type": "coated", "base": "conductor", "reflectance": 0.8})"));
  EXPECT_NEAR(std::get<Conductor>(r.base).eta.g, 1 / 1.5f, 1e-6f);
  EXPECT_NEAR(std::get<Conductor>(r.base).k.g, conductor_k_of_reflectance(Rgb(0.8f)).g / 1.5f, 1e-5f);
  EXPECT_TRUE(std::holds_alternative<Conductor>(std::get<Coated>(read(R"({"type": "coated", "base": "conductor"})")).base));
  // Errors name the field.
  EXPECT_NE(error(R"({"type": "coated", "metal": "Au"})").find("materials[0].metal"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "base": "conductor", "albedo": 0.5})").find("materials[0].albedo"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "base": "wood"})").find("diffuse or conductor"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "thickness": 0})").find("materials[0].thickness"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "g": 1})").find("materials[0].g"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "samples": 0})").find("materials[0].samples"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "max_depth": 300})").find("materials[0].max_depth"), std::string::npos);
  EXPECT_NE(error(R"({"type": "coated", "base": "conductor", "metal": "Au", "conductor_k": 1})").find("not both"), std::string::npos);
}

TEST(MaterialJson, Hair) {
  auto d = std::get<Hair>(read(R"({"type": "hair"})"));
  EXPECT_EQ(d.sigma_a(), Hair::sigma_a_from_melanin(1.3f, 0));
  EXPECT_FLOAT_EQ(d.eta(), 1.55f);
  EXPECT_FLOAT_EQ(d.beta_m(), 0.3f);
  EXPECT_FLOAT_EQ(d.beta_n(), 0.3f);
  auto w = std::get<Hair>(read(R"({"type": "hair", "reflectance": [0.8, 0.5, 0.2], "beta_m": 0.2, "beta_n": 0.6, "eta": 1.4, "alpha": 0})"));
  EXPECT_EQ(w.sigma_a(), Hair::sigma_a_from_colour(Rgb(0.8f, 0.5f, 0.2f), 0.6f));
  EXPECT_FLOAT_EQ(w.beta_m(), 0.2f);
  EXPECT_FLOAT_EQ(w.eta(), 1.4f);
  EXPECT_EQ(std::get<Hair>(read(R"({"type": "hair", "sigma_a": [0.1, 0.2, 0.3]})")).sigma_a(), Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(std::get<Hair>(read(R"({"type": "hair", "pheomelanin": 2})")).sigma_a(), Hair::sigma_a_from_melanin(0, 2));
  EXPECT_NE(error(R"({"type": "hair", "beta_m": 0})").find("materials[0].beta_m"), std::string::npos);
  EXPECT_NE(error(R"({"type": "hair", "beta_n": 2})").find("materials[0].beta_n"), std::string::npos);
  EXPECT_NE(error(R"({"type": "hair", "alpha": 95})").find("materials[0].alpha"), std::string::npos);
  EXPECT_NE(error(R"({"type": "hair", "sigma_a": -1})").find("materials[0].sigma_a"), std::string::npos);
  EXPECT_NE(error(R"({"type": "hair", "reflectance": 0.5, "eumelanin": 1})").find("give one of"), std::string::npos);
  EXPECT_NE(error(R"({"type": "hair", "roughness": 0.5})").find("materials[0].roughness"), std::string::npos);
}

TEST(MaterialJson, MeasuredReadsItsFileBesideTheScene) {
  // "file" is relative to the scene's folder; a missing file is an error naming it.
  const auto dir = test::temp_dir("measured");
  tensor_test::write((dir / "ggx.bsdf").string(), measured_test::Ggx{}.file());
  auto scene = [&](const std::string& material) {
    std::ofstream(dir / "scene.json") << R"({"camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
      "materials": [)" + material + R"(],
      "shapes": [{"type": "sphere", "radius": 1, "material": "m"}]})";
    return (dir / "scene.json").string();
  };
  const Scene s = load_scene_json(scene(R"({"name": "m", "type": "measured", "file": "ggx.bsdf"})"));
  const auto& m = std::get<Measured>(s.materials.at(0).component(0).brdf);
  ASSERT_NE(m.data, nullptr);
  EXPECT_NE(m.data->description.find("GGX"), std::string::npos);
  const std::string missing = test::input_error_of([&] { load_scene_json(scene(R"({"name": "m", "type": "measured", "file": "no.bsdf"})")); });
  EXPECT_NE(missing.find("no.bsdf: error: cannot open the file"), std::string::npos) << missing;
  EXPECT_NE(error(R"({"type": "measured"})").find("materials[0]: missing required field \"file\""), std::string::npos);
  const std::string extra =
      test::input_error_of([&] { load_scene_json(scene(R"({"name": "m", "type": "measured", "file": "ggx.bsdf", "albedo": 0.5})")); });
  EXPECT_NE(extra.find("materials[0].albedo"), std::string::npos) << extra;
}

TEST(MaterialJson, UnknownTypeListsTheKnownOnes) {
  std::string e = error(R"({"type": "velvet"})");
  EXPECT_NE(e.find("materials[0].type"), std::string::npos) << e;
  for (const char* t : {"lambertian", "phong", "oren_nayar", "mirror", "dielectric", "conductor", "rough_dielectric",
                        "plastic", "coated", "mix"})
    EXPECT_NE(e.find(t), std::string::npos) << t << " in " << e;
}

// Glass conserves energy and radiance/eta^2 round trips, so a glass sphere in a uniform
// environment vanishes; a white smooth plastic reflects all that it receives.
TEST(MaterialFurnace, GlassAndWhitePlasticVanish) {
  for (const char* material : {R"({"name": "m", "type": "dielectric", "eta": 1.5})",
                               R"({"name": "m", "type": "plastic", "albedo": 1, "eta": 1.5})",
                               R"({"name": "m", "type": "dielectric", "eta": 1.5, "thin": true})"}) {
    std::string json = std::string(R"({
      "render": {"resolution": [12, 12], "spp": 32, "max_depth": 40, "seed": 4},
      "camera": {"fov": 20, "look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
      "materials": [)") + material + R"(],
      "shapes": [{"type": "sphere", "radius": 1, "material": "m"}],
      "lights": [{"type": "infinite", "radiance": 1}]
    })";
    Film film = test::render_json(json);
    std::vector<double> v;
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) v.push_back(test::pixel_mean(film, x, y, 1));
    auto [m, se] = test::mean_se(v);
    EXPECT_NEAR(m, 1.0, 5 * se + 2e-3) << material;
  }
}

}  // namespace
}  // namespace tray
