// The tray command line: exit status, messages that name the file and the problem, and no
// output file when the input is bad.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "io/image_io.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

struct Cli : ::testing::Test {
  fs::path dir = test::temp_dir("cli");
  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
  test::CommandResult render(const fs::path& scene, const std::string& extra = "") {
    return test::run(test::tray_binary() + " render '" + scene.string() + "' -o '" + (dir / "out.exr").string() + "' -q " + extra);
  }
  bool output_exists() const { return fs::exists(dir / "out.exr"); }
};

const char* kGood = R"({
  "render": {"resolution": [8, 6], "spp": 2},
  "camera": {"look_at": {"eye": [0, 0, 3], "target": [0, 0, 0]}},
  "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
  "shapes": [{"type": "sphere", "material": "m"}],
  "lights": [{"type": "infinite", "radiance": 1}]
})";

TEST_F(Cli, RendersAGoodSceneToExrAndPng) {
  fs::path s = write("good.json", kGood);
  auto r = test::run(test::tray_binary() + " render '" + s.string() + "' -o '" + (dir / "a.exr").string() + "' -o '" +
                     (dir / "a.png").string() + "' --spp 3 --threads 2 --seed 4 --max-depth 3 --resolution 10x7");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "a.exr"));
  EXPECT_TRUE(fs::exists(dir / "a.png"));
  EXPECT_NE(r.output.find("10x7, 3 spp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Mrays/s; scene loaded in "), std::string::npos) << r.output;
  Image img = read_exr((dir / "a.exr").string());
  EXPECT_EQ(img.width, 10);
  EXPECT_EQ(img.height, 7);
  // JPEG and Radiance .hdr too: the same pixels within their encodings' precision.
  auto j = test::run(test::tray_binary() + " render '" + s.string() + "' -q -o '" + (dir / "a.jpg").string() + "' -o '" +
                     (dir / "a.hdr").string() + "' --spp 3 --threads 2 --seed 4 --max-depth 3 --resolution 10x7");
  ASSERT_EQ(j.status, 0) << j.output;
  Image hdr = read_image((dir / "a.hdr").string(), false), jpg = read_image((dir / "a.jpg").string(), true);
  ASSERT_EQ(hdr.rgb.size(), img.rgb.size());
  ASSERT_EQ(jpg.rgb.size(), img.rgb.size());
  double hdr_err = 0, jpg_err = 0;
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    const size_t p = i - i % 3;  // RGBE's error is a share of the pixel's largest channel
    const float largest = std::max({img.rgb[p], img.rgb[p + 1], img.rgb[p + 2]});
    hdr_err = std::max(hdr_err, double(std::abs(hdr.rgb[i] - img.rgb[i])) / (largest + 1e-3));
    jpg_err += std::abs(linear_to_srgb(std::min(img.rgb[i], 1.0f)) - linear_to_srgb(jpg.rgb[i]));
  }
  EXPECT_LT(hdr_err, 0.02);  // half floats against 8 bits of shared mantissa
  EXPECT_LT(jpg_err / double(img.rgb.size()), 0.03);
  // No temporary files left behind.
  for (auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

TEST_F(Cli, HelpAndVersion) {
  auto h = test::run(test::tray_binary() + " --help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.output.find("render"), std::string::npos);
  auto v = test::run(test::tray_binary() + " --version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.output.find("tray "), std::string::npos);
  auto rh = test::run(test::tray_binary() + " render --help");
  EXPECT_EQ(rh.status, 0);
  EXPECT_NE(rh.output.find("--spp"), std::string::npos);
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // in the message, after the file name
};

TEST_F(Cli, BadScenesExitWithStatusTwoAndNameTheProblem) {
  const BadCase cases[] = {
      {"syntax.json", "{\n  \"camera\": {\n    \"fov\": 40,,\n  }\n}", ":3:"},
      {"type.json", R"({"camera": {"fov": "wide", "look_at": {"eye": [0,0,1], "target": [0,0,0]}}})", "camera.fov: expected a number"},
      {"unknown.json", R"({"camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}}, "shapez": []})", "shapez: unknown key"},
      {"missing.json", R"({"shapes": []})", "missing required field \"camera\""},
      {"albedo.json", R"({"camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}},
          "materials": [{"name": "a", "type": "lambertian"}, {"name": "b", "type": "lambertian", "albedo": [1, 2]}]})",
       "materials[1].albedo: expected a number or 3 numbers"},
      {"range.json", R"({"camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}},
          "materials": [{"name": "a", "type": "lambertian", "albedo": 1.5}]})", "materials[0].albedo: 1.5 is out of range"},
      {"radius.json", R"({"camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}},
          "materials": [{"name": "a", "type": "lambertian"}], "shapes": [{"type": "sphere", "radius": -1, "material": "a"}]})",
       "shapes[0].radius"},
      {"nomat.json", R"({"camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}},
          "shapes": [{"type": "sphere", "material": "nope"}]})", "shapes[0].material: no material named \"nope\""},
      {"dup.json", R"({"camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}}, "camera": {}})", "duplicate key \"camera\""},
      {"spp.json", R"({"render": {"spp": 0}, "camera": {"look_at": {"eye": [0,0,1], "target": [0,0,0]}}})", "render.spp: 0 is out of range"},
      {"deep.json", nullptr, "nests deeper than"},
      {"empty.json", "", "invalid JSON"},
  };
  for (const BadCase& c : cases) {
    std::string text = c.text ? c.text : std::string(100000, '[') + std::string(100000, ']');
    fs::path s = write(c.name, text);
    auto r = render(s);
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(s.string()), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << c.name << ": " << r.output;
    EXPECT_FALSE(output_exists()) << c.name;
  }
}

TEST_F(Cli, MissingFileAndBadOptions) {
  auto r = render(dir / "nonexistent.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("nonexistent.json: error: cannot open"), std::string::npos) << r.output;
  fs::path s = write("good.json", kGood);
  EXPECT_EQ(render(s, "--spp 0").status, 2);
  EXPECT_EQ(render(s, "--resolution 12").status, 2);
  EXPECT_EQ(render(s, "--accel kdtree").status, 2);
  auto ls = render(s, "--light-selection nearest");
  EXPECT_EQ(ls.status, 2);
  EXPECT_NE(ls.output.find("--light-selection: unknown light selection \"nearest\""), std::string::npos) << ls.output;
  EXPECT_EQ(test::run(test::tray_binary() + " render '" + s.string() + "' -o '" + (dir / "x.tga").string() + "'").status, 2);
  EXPECT_FALSE(output_exists());
}

// A mesh file on its own renders in the default scene, says so, and takes the options.
TEST_F(Cli, RendersAMeshFileOnItsOwn) {
  fs::path m = write("tri.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  auto r = test::run(test::tray_binary() + " render '" + m.string() + "' -o '" + (dir / "out.exr").string() + "' --spp 1 --resolution 16x12");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("is a mesh, shown in a default scene"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("16x12, 1 spp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("its y axis up, --up to change"), std::string::npos) << r.output;
  EXPECT_TRUE(output_exists());
  auto z = test::run(test::tray_binary() + " render '" + m.string() + "' -o '" + (dir / "z.exr").string() + "' --spp 1 --resolution 16x12 --up z");
  EXPECT_EQ(z.status, 0) << z.output;
  EXPECT_NE(z.output.find("its z axis up)"), std::string::npos) << z.output;
  auto w = test::run(test::tray_binary() + " render '" + m.string() + "' -o '" + (dir / "w.exr").string() + "' --up w");
  EXPECT_EQ(w.status, 2) << w.output;
  EXPECT_FALSE(fs::exists(dir / "w.exr"));
  // A scene says where up is itself.
  auto scene = test::run(test::tray_binary() + " render '" + write("good.json", kGood).string() + "' -o '" + (dir / "s.exr").string() + "' --up z");
  EXPECT_EQ(scene.status, 2) << scene.output;
  EXPECT_NE(scene.output.find("--up: only for a mesh rendered on its own"), std::string::npos) << scene.output;
  EXPECT_FALSE(fs::exists(dir / "s.exr"));
  fs::path bad = write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 1\nend_header\n");
  auto b = test::run(test::tray_binary() + " render '" + bad.string() + "' -o '" + (dir / "bad.exr").string() + "'");
  EXPECT_EQ(b.status, 2) << b.output;
  EXPECT_NE(b.output.find("bad.ply"), std::string::npos) << b.output;
  EXPECT_FALSE(fs::exists(dir / "bad.exr"));
}

// Without -o, a pbrt scene's image goes where its film says (a JSON scene's, where its
// render.output says), relative to the current folder as pbrt writes it, or to the scene's
// name with .exr; a partial render always to .exr.
TEST_F(Cli, TheImageTheSceneNamesIsTheDefaultOutput) {
  const std::string body = "Film \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 6 FILENAME\n"
                           "Sampler \"independent\" \"integer pixelsamples\" 2\nWorldBegin\n"
                           "LightSource \"infinite\" \"rgb L\" [0.5 0.5 0.5]\nShape \"sphere\"\n";
  auto scene = [&](const std::string& name, const std::string& filename) {
    std::string text = body;
    text.replace(text.find("FILENAME"), 8, filename);
    return write(name, text).string();
  };
  fs::create_directories(dir / "run");
  auto in_run = [&](const std::string& args) { return test::run("cd '" + (dir / "run").string() + "' && " + test::tray_binary() + " render " + args + " -q"); };
  auto named = in_run(scene("named.pbrt", "\"string filename\" \"film.png\""));
  ASSERT_EQ(named.status, 0) << named.output;
  EXPECT_TRUE(fs::exists(dir / "run" / "film.png"));
  EXPECT_NE(named.output.find("wrote film.png"), std::string::npos) << named.output;
  auto unnamed = in_run(scene("plain.pbrt", ""));
  ASSERT_EQ(unnamed.status, 0) << unnamed.output;
  EXPECT_TRUE(fs::exists(dir / "run" / "plain.exr"));
  auto part = in_run(scene("part.pbrt", "\"string filename\" \"part.png\"") + " --spp-range 0:1");
  ASSERT_EQ(part.status, 0) << part.output;
  EXPECT_TRUE(fs::exists(dir / "run" / "part.exr"));
  EXPECT_FALSE(fs::exists(dir / "run" / "part.png"));
  auto given = in_run(scene("given.pbrt", "\"string filename\" \"not.png\"") + " -o given.jpg");
  ASSERT_EQ(given.status, 0) << given.output;
  EXPECT_TRUE(fs::exists(dir / "run" / "given.jpg"));
  EXPECT_FALSE(fs::exists(dir / "run" / "not.png"));
  // A JSON scene's render.output alike.
  std::string json = kGood;
  json.replace(json.find("\"render\": {") + 11, 0, "\"output\": \"json.hdr\", ");
  auto j = in_run(write("j.json", json).string());
  ASSERT_EQ(j.status, 0) << j.output;
  EXPECT_TRUE(fs::exists(dir / "run" / "json.hdr"));
}

// --light-selection overrides the scene's: the same image as the scene file's setting, and a
// different one (the same expectation, other noise) from the default's.
TEST_F(Cli, LightSelectionOverridesTheScene) {
  const std::string scene = R"({
    "render": {"resolution": [8, 6], "spp": 4, "seed": 3},
    "camera": {"look_at": {"eye": [0, 0, 3], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
    "shapes": [{"type": "sphere", "material": "m"}],
    "lights": [{"type": "point", "position": [1, 2, 2], "intensity": 3}, {"type": "infinite", "radiance": 0.2}]
  })";
  fs::path s = write("two.json", scene);
  std::string with_power = scene;
  with_power.replace(with_power.find("\"seed\": 3"), 9, "\"seed\": 3, \"light_selection\": \"power\"");
  fs::path p = write("two-power.json", with_power);
  auto image = [&](const fs::path& f, const std::string& extra, const char* name) {
    auto out = dir / name;
    auto r = test::run(test::tray_binary() + " render '" + f.string() + "' -q -o '" + out.string() + "' " + extra);
    EXPECT_EQ(r.status, 0) << r.output;
    std::ifstream in(out, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string cli = image(s, "--light-selection power", "a.exr"), file = image(p, "", "b.exr"), bvh = image(s, "", "c.exr");
  EXPECT_FALSE(cli.empty());
  EXPECT_EQ(cli, file);
  EXPECT_NE(cli, bvh);
}

TEST_F(Cli, UnwritableOutputFailsBeforeRendering) {
  fs::path s = write("good.json", kGood);
  auto r = test::run(test::tray_binary() + " render '" + s.string() + "' -q -o '" + (dir / "no-such-dir" / "x.exr").string() + "'");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace tray
