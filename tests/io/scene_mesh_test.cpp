// Meshes in JSON scenes: placement, the file's materials, emissive triangles as one light,
// and renders that agree across accelerators.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <fstream>

#include "core/error.h"
#include "geometry/curve.h"
#include "io/image_io.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

// An octahedron-like closed mesh (a tessellated sphere) in OBJ form.
std::string sphere_obj(int n) {
  std::string s;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      double th = M_PI * i / n, ph = 2 * M_PI * j / (2 * n);
      s += fmt::format("v {} {} {}\n", std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      int a = i * 2 * n + j + 1, b = i * 2 * n + (j + 1) % (2 * n) + 1, c = a + 2 * n, d = b + 2 * n;
      if (i > 0) s += fmt::format("f {} {} {}\n", a, c, b);
      if (i < n - 1) s += fmt::format("f {} {} {}\n", b, c, d);
    }
  return s;
}

struct SceneMesh : ::testing::Test {
  fs::path dir = test::temp_dir("mesh");
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  Scene load(const std::string& json) {
    write("scene.json", json);
    Scene s = load_scene_json((dir / "scene.json").string());
    s.prepare();
    return s;
  }
  // A 2x1 PNG in the folder: red on the left (u < 0.5), blue on the right.
  void write_red_blue(const std::string& name) {
    fs::create_directories((dir / name).parent_path());
    write_image((dir / name).string(), Image{2, 1, {1, 0, 0, 0, 0, 1}});
  }
};

TEST_F(SceneMesh, PlacesAMeshWithItsTransform) {
  write("ball.obj", sphere_obj(8));
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
    "shapes": [{"type": "mesh", "file": "ball.obj", "material": "m",
                "transform": [{"scale": 2}, {"translate": [1, 0, 0]}]}]})");
  ASSERT_EQ(s.meshes.size(), 1u);
  Hit h;
  ASSERT_TRUE(s.intersect(Ray{Vec3(1, 0, 10), Vec3(0, 0, -1), kInfinity}, h));
  EXPECT_NEAR(h.t, 8.0f, 0.01f);
  auto info = s.resolve(Ray{Vec3(1, 0, 10), Vec3(0, 0, -1), kInfinity}, h);
  EXPECT_GT(info.sp.ng.z, 0.9f) << "the outside is the front";
}

TEST_F(SceneMesh, MirroringTransformKeepsTheFrontOutside) {
  write("ball.obj", sphere_obj(8));
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian"}],
    "shapes": [{"type": "mesh", "file": "ball.obj", "material": "m", "transform": {"scale": [-1, 1, 1]}}]})");
  Ray r{Vec3(0, 0, 10), Vec3(0, 0, -1), kInfinity};
  Hit h;
  ASSERT_TRUE(s.intersect(r, h));
  EXPECT_GT(s.resolve(r, h).sp.ng.z, 0.9f);
}

TEST_F(SceneMesh, ObjMaterialsAndEmissiveTrianglesBecomeALight) {
  write("box.mtl", "newmtl white\nKd 0.8 0.8 0.8\nnewmtl lamp\nKd 0 0 0\nKe 5 4 3\n");
  write("box.obj",
        "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\n"
        "usemtl white\nf 1 2 3\nf 1 3 4\nusemtl lamp\nf 5 6 7\n");
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "box.obj"}]})");
  ASSERT_EQ(s.lights.size(), 1u);
  const auto* ml = std::get_if<MeshLight>(&s.lights[0]);
  ASSERT_NE(ml, nullptr);
  EXPECT_EQ(ml->triangles.size(), 1u);
  EXPECT_NEAR(ml->total_area, 0.5f, 1e-6f);
  EXPECT_EQ(s.meshes[0].face_material.size(), 3u);
  // Looking at the lamp triangle from above (+z side, its front): radiance Ke.
  Ray r{Vec3(0.7f, 0.3f, 3), Vec3(0, 0, -1), kInfinity};
  Hit h;
  ASSERT_TRUE(s.intersect(r, h));
  auto info = s.resolve(r, h);
  ASSERT_GE(info.light, 0);
  Rgb L = surface_emitted(s.lights[size_t(info.light)], info.tri, info.sp.ng, -r.d, info.sp.uv);
  EXPECT_FLOAT_EQ(L.r, 5.0f);
  EXPECT_FLOAT_EQ(L.b, 3.0f);
}

// map_Ke multiplies Ke at each point (read from sRGB as map_Kd is); materials of the mesh
// without it keep their constant Ke; map_Ke with a black Ke emits nothing (a warning).
TEST_F(SceneMesh, MtlEmissionMapsMultiplyKe) {
  write_red_blue("rb.png");
  write("lamps.mtl", "newmtl screen\nKd 0 0 0\nKe 4 4 4\nmap_Ke rb.png\nnewmtl bulb\nKe 2 2 2\nnewmtl dark\nmap_Ke rb.png\n");
  write("lamps.obj",
        "mtllib lamps.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "usemtl screen\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\nusemtl bulb\nf 1/1 2/2 3/3\nusemtl dark\nf 1/1 2/2 3/3\n");
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "lamps.obj"}]})");
  ASSERT_EQ(s.lights.size(), 1u);
  const auto& ml = std::get<MeshLight>(s.lights[0]);
  ASSERT_EQ(ml.triangles.size(), 3u);
  const Vec3 n(0, 0, 1), w(0, 0, 1);
  auto expect_rgb = [](Rgb a, Rgb b) {
    EXPECT_FLOAT_EQ(a.r, b.r);
    EXPECT_FLOAT_EQ(a.g, b.g);
    EXPECT_FLOAT_EQ(a.b, b.b);
  };
  expect_rgb(ml.emitted(0, n, w, Vec2(0.25f, 0.5f)), Rgb(4, 0, 0));
  expect_rgb(ml.emitted(1, n, w, Vec2(0.75f, 0.5f)), Rgb(0, 0, 4));
  expect_rgb(ml.emitted(2, n, w, Vec2(0.75f, 0.5f)), Rgb(2, 2, 2));
  expect_rgb(ml.emitted(3, n, w, Vec2(0.75f, 0.5f)), Rgb(0, 0, 0));
  // The light's choice weighs each triangle by the texture under it: the screen's first
  // triangle (u >= v) lies mostly on the blue half, its second mostly on the red; the bulb is
  // its constant Ke.
  EXPECT_LT(ml.mean_radiance(0).r, 2.0f);
  EXPECT_GT(ml.mean_radiance(0).b, 2.0f);
  EXPECT_GT(ml.mean_radiance(1).r, 2.0f);
  EXPECT_LT(ml.mean_radiance(1).b, 2.0f);
  EXPECT_NEAR(ml.mean_radiance(2).r, 2.0f, 1e-6f);
}

// map_Ks colours the highlight at each point, times Ks.
TEST_F(SceneMesh, MtlSpecularMapsColourTheHighlight) {
  write_red_blue("rb.png");
  write("shiny.mtl", "newmtl shiny\nillum 2\nKd 0.2 0.2 0.2\nKs 0.5 0.5 0.5\nNs 30\nmap_Ks rb.png\n");
  write("shiny.obj", "mtllib shiny.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl shiny\nf 1/1 2/2 3/3\n");
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "shiny.obj"}]})");
  const Material& m = s.materials[s.meshes[0].face_material[0]];
  ASSERT_TRUE(m.textured());
  const Vec3 w(0, 0, 1);
  const Rgb left = m.at(Vec2(0.25f, 0.5f), s.textures).eval(w, w), right = m.at(Vec2(0.75f, 0.5f), s.textures).eval(w, w);
  // The diffuse part is grey; the highlight adds red on the left and blue on the right.
  EXPECT_GT(left.r, 10 * left.b);
  EXPECT_GT(right.b, 10 * right.r);
  EXPECT_NEAR(left.g, 0.2f / kPi, 1e-5f);
}

// JSON curves: each strand a tube of the given widths (start, end), placed by the transform,
// all strands one mesh; bad strands and widths are errors with their path.
TEST_F(SceneMesh, CurvesAreTubesOfTheirWidth) {
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian"}],
    "shapes": [{"type": "curves", "material": "m", "width": [0.2, 0.1], "transform": {"translate": [0, 3, 0]},
                "strands": [[[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]],
                            [[0, 0, 1], [1, 0, 1], [2, 0, 1], [3, 0, 1], [4, 0, 1], [5, 0, 1], [6, 0, 1]],
                            [[0, 1, 0], [1, 1, 0], [2, 1, 0], [3, 1, 0], [4, 1, 0]]], "basis": "bspline"}]})");
  ASSERT_EQ(s.meshes.size(), 1u);
  const TriangleMesh& g = s.meshes[0].geom;
  // B-spline strands of 4, 7 and 5 points: 1, 4 and 2 segments, each straight, one piece of 12
  // triangles.
  EXPECT_EQ(g.triangle_count(), 7u * 12u);
  const float scale = curve_tube_radius_scale();
  for (size_t i = 0; i < g.positions.size(); ++i) {
    const Vec3 p = g.positions[i];
    // Distance from the strand's axis (y = 3, 4 or z = 1) against the radius at its u.
    const float dy = p.y - (p.y > 3.6f ? 4.0f : 3.0f), dz = p.z - (p.z > 0.6f ? 1.0f : 0.0f);
    const float r = 0.5f * (0.2f + (0.1f - 0.2f) * g.uvs[i].x) * scale;
    EXPECT_NEAR(std::hypot(dy, dz), r, 1e-4f) << "vertex " << i;
  }
  auto error = [&](const std::string& shape) {
    try {
      load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}}, "materials": [{"name": "m", "type": "lambertian"}], "shapes": [)" +
           shape + "]}");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(R"({"type": "curves", "material": "m", "strands": [[[0,0,0], [1,0,0], [2,0,0]]]})")
                .find("shapes[0].strands[0]: 3 control points do not make Bézier segments of degree 3"),
            std::string::npos);
  EXPECT_NE(error(R"({"type": "curves", "material": "m", "width": -1, "strands": [[[0,0,0], [1,0,0], [2,0,0], [3,0,0]]]})")
                .find("shapes[0].width: the widths must be positive"),
            std::string::npos);
  EXPECT_NE(error(R"({"type": "curves", "material": "m", "strands": []})").find("shapes[0].strands: expected an array of strands"), std::string::npos);
  EXPECT_NE(error(R"({"type": "curves", "material": "m", "file": "x.obj", "strands": [[[0,0,0], [1,0,0], [2,0,0], [3,0,0]]]})").find("file"),
            std::string::npos);
}

TEST_F(SceneMesh, MtlModelsAndDiffuseTexturesBecomeMaterials) {
  write_red_blue("maps/rb.png");
  write("looks.mtl",
        "newmtl glass\nillum 7\nNi 1.4\nKd 0 0 0\n"
        "newmtl shiny\nillum 2\nKd 0.5 0.5 0.5\nKs 0.25 0.25 0.25\nNs 50\n"
        "newmtl painted\nKd 1 1 1\nmap_Kd maps/rb.png\n"
        "newmtl painted_too\nKd 0.5 0.5 0.5\nmap_Kd maps/rb.png\n"
        "newmtl lost\nKd 0.3 0.3 0.3\nmap_Kd maps/none.png\n"
        "newmtl tiled\nKd 1 1 1\nmap_Kd -s 2 1 1 maps/rb.png\n");
  write("quads.obj",
        "mtllib looks.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "usemtl glass\nf 1/1 2/2 3/3\nusemtl shiny\nf 1/1 3/3 4/4\n"
        "usemtl painted\nf 1/1 2/2 3/3\nusemtl painted_too\nf 1/1 2/2 3/3\nusemtl lost\nf 1/1 3/3 4/4\n"
        "usemtl tiled\nf 1/1 2/2 3/3\n");
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "quads.obj"}]})");
  const Mesh& m = s.meshes[0];
  ASSERT_EQ(m.face_material.size(), 6u);
  auto mat = [&](int f) -> const Material& { return s.materials[m.face_material[size_t(f)]]; };
  EXPECT_TRUE(std::holds_alternative<Dielectric>(mat(0).component(0).brdf));
  EXPECT_EQ(std::get<Dielectric>(mat(0).component(0).brdf).eta, 1.4f);
  ASSERT_EQ(mat(1).size(), 2);
  EXPECT_TRUE(std::holds_alternative<Phong>(mat(1).component(1).brdf));
  // Both painted materials share one texture, which the file's Kd multiplies; the tiled one
  // has a texture of its own, its u scaled by 2 (-s), so that u = 3/8 falls on the blue texel.
  ASSERT_EQ(s.textures.size(), 2u);
  ASSERT_TRUE(mat(2).textured());
  ASSERT_TRUE(mat(3).textured());
  Material left = mat(3).at(Vec2(0.25f, 0.5f), s.textures), right = mat(3).at(Vec2(0.75f, 0.5f), s.textures);
  EXPECT_NEAR(left.albedo_estimate().r, 0.5f, 1e-6f);
  EXPECT_NEAR(left.albedo_estimate().b, 0.0f, 1e-6f);
  EXPECT_NEAR(right.albedo_estimate().b, 0.5f, 1e-6f);
  Material tiled = mat(5).at(Vec2(0.375f, 0.5f), s.textures);
  EXPECT_NEAR(tiled.albedo_estimate().b, 1.0f, 1e-6f);
  EXPECT_NEAR(tiled.albedo_estimate().r, 0.0f, 1e-6f);
  // A missing texture file is a warning: the material keeps its Kd.
  EXPECT_FALSE(mat(4).textured());
  EXPECT_NEAR(mat(4).albedo_estimate().g, 0.3f, 1e-6f);
}

// MTL cut-outs: d in (0, 1) is a constant opacity, map_d a mask (its grey value here, read as
// data), d 0 without a mask is taken as opaque; glass is never cut out, emitters are.
TEST_F(SceneMesh, MtlDissolveAndMasksMakeCutOuts) {
  Image mask;
  mask.width = 4, mask.height = 1;
  mask.rgb = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};  // transparent on the left half, solid on the right
  write_image((dir / "mask.png").string(), mask);
  write("cut.mtl",
        "newmtl half\nKd 0.5 0.5 0.5\nd 0.5\n"
        "newmtl leaf\nKd 0.2 0.6 0.2\nmap_d mask.png\n"
        "newmtl zero\nKd 0.5 0.5 0.5\nd 0\n"
        "newmtl glass\nillum 7\nNi 1.5\nd 0.2\n"
        "newmtl lamp\nKd 0 0 0\nKe 1 1 1\nmap_d mask.png\n");
  write("cut.obj",
        "mtllib cut.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
        "usemtl half\nf 1/1 2/2 3/3\nusemtl leaf\nf 1/1 2/2 3/3\nusemtl zero\nf 1/1 2/2 3/3\n"
        "usemtl glass\nf 1/1 2/2 3/3\nusemtl lamp\nf 1/1 2/2 3/3\n");
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "cut.obj"}]})");
  const Mesh& m = s.meshes[0];
  auto mat = [&](int f) -> const Material& { return s.materials[m.face_material[size_t(f)]]; };
  EXPECT_EQ(mat(0).alpha(), 0.5f);
  EXPECT_LT(mat(0).alpha_texture(), 0);
  ASSERT_GE(mat(1).alpha_texture(), 0);
  const Texture& t = s.textures[size_t(mat(1).alpha_texture())];
  EXPECT_EQ(eval_texture_alpha(t, Vec2(0.25f, 0.5f)), 0.0f);
  EXPECT_EQ(eval_texture_alpha(t, Vec2(0.75f, 0.5f)), 1.0f);
  EXPECT_FALSE(mat(2).has_alpha());
  EXPECT_FALSE(mat(3).has_alpha());
  EXPECT_EQ(mat(4).alpha_texture(), mat(1).alpha_texture());
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(std::get<MeshLight>(s.lights[0]).triangles, std::vector<uint32_t>{4});
  // norm: a normal map, read as data, for any model.
  write("normals.mtl", "newmtl bumpy\nKd 0.5 0.5 0.5\nnorm -s 2 2 1 mask.png\nnewmtl clear\nillum 7\nnorm mask.png\n");
  write("normals.obj", "mtllib normals.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
                       "usemtl bumpy\nf 1/1 2/2 3/3\nusemtl clear\nf 1/1 2/2 3/3\n");
  Scene n = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "normals.obj"}]})");
  const Material& bumpy = n.materials[n.meshes[0].face_material[0]];
  const Material& clear = n.materials[n.meshes[0].face_material[1]];
  ASSERT_GE(bumpy.normal_map(), 0);
  ASSERT_GE(clear.normal_map(), 0);
  EXPECT_NE(bumpy.normal_map(), clear.normal_map());  // -s makes a texture of its own
  EXPECT_EQ(eval_texture(n.textures[size_t(bumpy.normal_map())], Vec2(0.125f, 0.5f)).r, 0.0f);
  EXPECT_EQ(eval_texture(n.textures[size_t(bumpy.normal_map())], Vec2(0.375f, 0.5f)).r, 1.0f);

  // bump: a normal map when it looks like one (bluish), else a height map that is not used.
  Image bluish;
  bluish.width = 1, bluish.height = 1;
  bluish.rgb = {0.22f, 0.22f, 1.0f};  // sRGB-encoded: about (0.5, 0.5, 1)
  write_image((dir / "ddn.png").string(), bluish);
  write("bumps.mtl", "newmtl a\nKd 0.5 0.5 0.5\nmap_bump ddn.png\nnewmtl b\nKd 0.5 0.5 0.5\nbump mask.png\n");
  write("bumps.obj", "mtllib bumps.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
                     "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 2/2 3/3\n");
  Scene bumps = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "bumps.obj"}]})");
  EXPECT_GE(bumps.materials[bumps.meshes[0].face_material[0]].normal_map(), 0);
  EXPECT_LT(bumps.materials[bumps.meshes[0].face_material[1]].normal_map(), 0);
  EXPECT_LT(bumps.materials[bumps.meshes[0].face_material[1]].bump_map(), 0);

  // The prepared scene tests the cut-out triangles through their alpha.
  s.prepare();
  EXPECT_TRUE(s.geometry.has_alpha(0));
  EXPECT_TRUE(s.geometry.has_alpha(1));
  EXPECT_FALSE(s.geometry.has_alpha(2));
}

// map_Pr (the PBR extension's roughness map, read as data) sets the roughness of the rough
// lobes at every hit: a metal's and rough glass's; without Pr it still makes them rough.
TEST_F(SceneMesh, MtlRoughnessMapsSetTheRoughLobes) {
  Image map;
  map.width = 2, map.height = 1;
  map.rgb = {0.04f, 0.04f, 0.04f, 0.64f, 0.64f, 0.64f};  // roughness 0.04 on the left, 0.64 on the right
  write_image((dir / "rough.exr").string(), map, /*exr_float32=*/true);
  write("rough.mtl",
        "newmtl metal\nKd 0.8 0.6 0.2\nPm 1\nPr 0.3\nmap_Pr rough.exr\n"
        "newmtl glass\nillum 7\nNi 1.5\nmap_Pr rough.exr\n"
        "newmtl plain\nKd 0.5 0.5 0.5\nmap_Pr rough.exr\n");
  write("rough.obj", "mtllib rough.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
                     "usemtl metal\nf 1/1 2/2 3/3\nusemtl glass\nf 1/1 2/2 3/3\nusemtl plain\nf 1/1 2/2 3/3\n");
  Scene s = load(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "rough.obj"}]})");
  auto mat = [&](int f) -> const Material& { return s.materials[s.meshes[0].face_material[size_t(f)]]; };
  auto alpha = [&](int f, float u) {
    const Material m = mat(f).at(Vec2(u, 0.5f), s.textures);
    return std::visit(
        [](const auto& b) -> float {
          if constexpr (requires { b.distribution.alpha_x; }) return b.distribution.alpha_x;
          else return -1;
        },
        m.component(m.size() - 1).brdf);
  };
  ASSERT_TRUE(mat(0).textured());
  EXPECT_NEAR(alpha(0, 0.25f), 0.2f, 1e-6f);  // alpha = sqrt(roughness)
  EXPECT_NEAR(alpha(0, 0.75f), 0.8f, 1e-6f);
  ASSERT_TRUE(std::holds_alternative<RoughDielectric>(mat(1).component(0).brdf));
  EXPECT_NEAR(alpha(1, 0.75f), 0.8f, 1e-6f);
  EXPECT_FALSE(mat(2).textured());  // a Lambertian has no rough lobe (a warning says so)
}

TEST_F(SceneMesh, BadMeshReferences) {
  auto expect_error = [&](const std::string& json, const std::string& what) {
    write("scene.json", json);
    try {
      load_scene_json((dir / "scene.json").string());
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian"}],
    "shapes": [{"type": "mesh", "file": "missing.ply", "material": "m"}]})", "missing.ply: error: cannot open");
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian"}],
    "shapes": [{"type": "mesh", "file": "thing.stl", "material": "m"}]})", "shapes[0].file: unsupported mesh format");
  write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_error(R"({"camera": {"look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "shapes": [{"type": "mesh", "file": "plain.obj"}]})", "shapes[0]: missing required field \"material\"");
}

// A tessellated sphere is convex: in a white furnace it reflects exactly its albedo, and every
// accelerator gives the same image bits (the same hit points).
TEST_F(SceneMesh, MeshFurnaceAndAcceleratorsAgree) {
  write("ball.obj", sphere_obj(24));
  std::string json = R"({"render": {"resolution": [32, 32], "spp": 16, "seed": 3, "accel": "ACCEL"},
    "camera": {"fov": 30, "look_at": {"eye": [0,0,5], "target": [0,0,0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.8}],
    "shapes": [{"type": "mesh", "file": "ball.obj", "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 1}]})";
  std::vector<std::string> accels{"bvh", "brute", "lbvh"};
  if (EmbreeAccel::available()) accels.push_back("embree");
  std::vector<Film> films;
  for (const auto& a : accels) {
    std::string j = json;
    j.replace(j.find("ACCEL"), 5, a);
    Scene s = load(j);
    Film f(32, 32);
    RenderOptions opt;
    opt.sample_end = 16;
    render(s, f, opt);
    films.push_back(std::move(f));
  }
  std::vector<double> inside;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      double v = test::pixel_mean(films[0], x, y, 0);
      if (std::abs(x - 15.5) < 6 && std::abs(y - 15.5) < 6) inside.push_back(v);
    }
  auto [m, se] = test::mean_se(inside);
  EXPECT_NEAR(m, 0.8, 5 * se);
  for (size_t k = 1; k < films.size(); ++k) {
    size_t differ = 0;
    for (size_t i = 0; i < films[0].pixels().size(); ++i)
      differ += films[0].pixels()[i].sum[0].v != films[k].pixels()[i].sum[0].v;
    // Embree computes hit distances in its own way: allow a few pixels whose paths diverge.
    if (accels[k] == "embree")
      EXPECT_LT(differ, films[0].pixels().size() / 20) << accels[k];
    else
      EXPECT_EQ(differ, 0u) << accels[k];
  }
}

}  // namespace
}  // namespace tray

namespace tray {
namespace {

TEST_F(SceneMesh, MirroringTransformsKeepTheFrontSideOfEveryFlatShape) {
  // Facing +z, mirrored in x: a triangle, a quad and a mesh triangle still face +z (a one-sided
  // emitter still emits toward +z), and a point keeps its texture coordinates.
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  for (const std::string shape : {R"("type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "uvs": [[0, 0], [1, 0], [0, 1]])",
                                  R"("type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0])",
                                  R"("type": "mesh", "file": "tri.obj")"}) {
    for (const char* mirror : {"1", "-1"}) {
      Scene s = load(fmt::format(R"({{"camera": {{"look_at": {{"eye": [0,0,5], "target": [0,0,0]}}}},
        "materials": [{{"name": "m", "type": "lambertian", "albedo": 0.5}}],
        "shapes": [{{{}, "material": "m", "transform": {{"scale": [{}, 1, 1]}}}}]}})", shape, mirror));
      const float x = mirror[0] == '-' ? -0.2f : 0.2f;
      Ray r{Vec3(x, 0.3f, 5), Vec3(0, 0, -1), kInfinity};
      Hit h;
      ASSERT_TRUE(s.intersect(r, h)) << shape << " " << mirror;
      Scene::HitInfo info = s.resolve(r, h);
      EXPECT_GT(info.sp.ng.z, 0.999f) << shape << " " << mirror;
      EXPECT_NEAR(info.sp.uv.x, 0.2f, 1e-5f) << shape << " " << mirror;
      EXPECT_NEAR(info.sp.uv.y, 0.3f, 1e-5f) << shape << " " << mirror;
    }
  }
}

}  // namespace
}  // namespace tray
