// Object instances: an instance's surface points are its object's carried into the world, the
// same as a world-space copy's; a scene of many instances holds its object once.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <fstream>

#include "core/error.h"
#include "core/rng.h"
#include "core/warp.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

// A closed, bumpy tessellated sphere with vertex normals and texture coordinates, in OBJ form.
std::string bumpy_obj(int n) {
  std::string s;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= 2 * n; ++j) {
      double th = M_PI * i / n, ph = 2 * M_PI * j / (2 * n), r = 1 + 0.1 * std::sin(3 * ph) * std::sin(2 * th);
      Vec3 p(float(r * std::sin(th) * std::cos(ph)), float(r * std::sin(th) * std::sin(ph)), float(r * std::cos(th)));
      s += fmt::format("v {} {} {}\nvn {} {} {}\nvt {} {}\n", p.x, p.y, p.z, p.x, p.y, p.z, double(j) / (2 * n), double(i) / n);
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      int a = i * (2 * n + 1) + j + 1, b = a + 1, c = a + 2 * n + 1, d = c + 1;
      if (i > 0) s += fmt::format("f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}\n", a, c, b);
      if (i < n - 1) s += fmt::format("f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}\n", b, c, d);
    }
  return s;
}

struct Instancing : ::testing::Test {
  fs::path dir = test::temp_dir("instance");
  Scene load(const std::string& json) {
    std::ofstream(dir / "scene.json") << json;
    Scene s = load_scene_json((dir / "scene.json").string());
    s.prepare();
    return s;
  }
  std::string error(const std::string& json) {
    return test::input_error_of([&] { load(json); });
  }
};

constexpr const char* kHead = R"("camera": {"look_at": {"eye": [0, 0, 10], "target": [0, 0, 0]}},
  "materials": [{"name": "a", "type": "lambertian", "albedo": 0.5}, {"name": "b", "type": "lambertian", "albedo": 0.2}],)";

// The transforms of the placements, as JSON.
const char* const kPlacements[] = {
    R"([{"translate": [-2, 0, 0]}])",
    R"([{"scale": [0.5, 1.2, 0.3]}, {"rotate": {"axis": [1, 2, 3], "angle": 40}}, {"translate": [2, -1, 1]}])",
    R"([{"scale": [-0.7, 0.7, 0.7]}, {"translate": [0, 2.5, -1]}])",
    R"([{"scale": [1, 1, 3]}, {"rotate": {"axis": [0, 1, 0], "angle": -75}}, {"translate": [0.5, -2.5, 0]}])",
};

TEST_F(Instancing, InstancesMatchTheirWorldCopies) {
  // The same mesh and triangle, once as an object placed four times, once as four copies
  // placed by the same transforms: every ray finds the same surface point, normals,
  // coordinates and material in both.
  std::ofstream(dir / "bumpy.obj") << bumpy_obj(16);
  std::string object_shapes, copies, instances;
  for (const char* t : kPlacements) {
    copies += fmt::format(R"({{"type": "mesh", "file": "bumpy.obj", "material": "a", "transform": {0}}},
      {{"type": "triangle", "vertices": [[1, 1, 0], [2, 1, 0.5], [1, 2, 1]], "material": "b", "transform": {0}}},)", t);
    instances += fmt::format(R"({{"type": "instance", "object": "thing", "transform": {}}},)", t);
  }
  const std::string floor = R"({"type": "quad", "corner": [-5, -5, -3], "edge_u": [10, 0, 0], "edge_v": [0, 10, 0], "material": "b"})";
  Scene inst = load(fmt::format(R"({{{} "objects": [{{"name": "thing", "shapes": [
      {{"type": "mesh", "file": "bumpy.obj", "material": "a"}},
      {{"type": "triangle", "vertices": [[1, 1, 0], [2, 1, 0.5], [1, 2, 1]], "material": "b"}}]}}],
    "shapes": [{} {}]}})", kHead, instances, floor));
  Scene flat = load(fmt::format(R"({{{} "shapes": [{} {}]}})", kHead, copies, floor));
  ASSERT_EQ(inst.objects.size(), 1u);
  ASSERT_EQ(inst.instances.size(), 4u);
  EXPECT_EQ(inst.meshes.size(), 0u);
  EXPECT_EQ(flat.meshes.size(), 4u);
  EXPECT_EQ(inst.geometry.count(), 1u + 4u);  // the floor and the four instances

  Pcg32 rng(7, 3);
  int hits = 0, instance_hits = 0, disagree = 0;
  for (int i = 0; i < 4000; ++i) {
    Vec3 o(8 * rng.next_float() - 4, 8 * rng.next_float() - 4, 8 * rng.next_float() - 4);
    Vec3 d = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    Ray r{o, d, kInfinity};
    Hit a, b;
    bool ha = inst.intersect(r, a), hb = flat.intersect(r, b);
    if (ha != hb) {
      ++disagree;  // only where a ray grazes a silhouette, which rounding decides
      continue;
    }
    if (!ha) continue;
    ++hits;
    instance_hits += inst.geometry.is_instance(a.prim);
    Scene::HitInfo x = inst.resolve(r, a), y = flat.resolve(r, b);
    EXPECT_NEAR(a.t, b.t, 1e-4f * (1 + b.t)) << i;
    EXPECT_LT(length(x.sp.p - y.sp.p), 1e-4f) << i;
    if (length(x.sp.p - y.sp.p) > 1e-3f) continue;  // neighbouring triangles, when rounding decides an edge
    EXPECT_GT(dot(x.sp.ng, y.sp.ng), 0.9999f) << i;
    // A copy's vertex normals are carried into the world and normalised before they are
    // interpolated, an instance's after: under uneven scales the two part by a degree or two.
    EXPECT_GT(dot(x.sp.ns, y.sp.ns), 0.999f) << i;
    EXPECT_LT(std::fabs(x.sp.uv.x - y.sp.uv.x) + std::fabs(x.sp.uv.y - y.sp.uv.y), 1e-3f) << i;
    EXPECT_EQ(x.material, y.material) << i;
    EXPECT_EQ(x.light, -1);
    EXPECT_LT(length(inst.tangent(a) - flat.tangent(b)), 1e-3f * (1 + length(flat.tangent(b)))) << i;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(instance_hits, 500);
  EXPECT_LE(disagree, 4);
}

TEST_F(Instancing, SpheresScaledUnevenlyAreEllipsoids) {
  // A unit sphere placed with scales (2, 1, 0.5): the points lie on the ellipsoid
  // (x/2)^2 + y^2 + (z/0.5)^2 = 1 around (1, 0, 0), the normals along its gradient.
  Scene s = load(fmt::format(R"({{{} "objects": [{{"name": "ball", "shapes": [{{"type": "sphere", "radius": 1, "material": "a"}}]}}],
    "shapes": [{{"type": "instance", "object": "ball", "transform": [{{"scale": [2, 1, 0.5]}}, {{"translate": [1, 0, 0]}}]}}]}})",
                             kHead));
  Pcg32 rng(5, 1);
  for (int i = 0; i < 500; ++i) {
    Vec3 o = Vec3(1, 0, 0) + square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float())) * 6.0f;
    Vec3 target = Vec3(1, 0, 0) + Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f) * 0.5f;
    Ray r{o, normalize(target - o), kInfinity};
    Hit h;
    ASSERT_TRUE(s.intersect(r, h)) << i;
    Vec3 p = r.at(h.t) - Vec3(1, 0, 0);
    EXPECT_NEAR(p.x * p.x / 4 + p.y * p.y + p.z * p.z * 4, 1.0f, 1e-4f) << i;
    Scene::HitInfo x = s.resolve(r, h);
    EXPECT_LT(length(x.sp.p - r.at(h.t)), 1e-4f) << i;
    Vec3 grad = normalize(Vec3(p.x / 4, p.y, p.z * 4));
    EXPECT_GT(dot(x.sp.ng, grad), 0.99999f) << i;
    EXPECT_GT(dot(x.sp.ns, grad), 0.99999f) << i;
    EXPECT_LT(dot(x.sp.ng, r.d), 0.0f) << "the ray enters from outside";
  }
}

TEST_F(Instancing, AForestBeyondTheFlatLimitHoldsItsTreeOnce) {
  // 160 x 160 instances of a 6,000-triangle object: 150 million triangles placed, more than
  // the 2^27 primitives a scene may hold, but the scene holds 6,000 triangles and 25,600
  // instances.
  std::ofstream(dir / "tree.obj") << bumpy_obj(40);
  std::string shapes;
  for (int i = 0; i < 160; ++i)
    for (int j = 0; j < 160; ++j)
      shapes += fmt::format(R"({}{{"type": "instance", "object": "tree", "transform": [{{"scale": 0.04}}, {{"translate": [{}, {}, 0]}}]}})",
                            shapes.empty() ? "" : ",", 0.1 * (i - 79.5), 0.1 * (j - 79.5));
  Scene s = load(fmt::format(R"({{"camera": {{"look_at": {{"eye": [0, 0, 20], "target": [0, 0, 0]}}, "fov": 60}},
    "render": {{"resolution": [64, 64], "spp": 2}},
    "materials": [{{"name": "a", "type": "lambertian", "albedo": 0.5}}],
    "objects": [{{"name": "tree", "shapes": [{{"type": "mesh", "file": "tree.obj", "material": "a"}}]}}],
    "shapes": [{}], "lights": [{{"type": "directional", "direction": [0, 0, -1], "irradiance": 1}}]}})",
                             shapes));
  const uint64_t object_triangles = s.objects.at(0).primitive_count();
  EXPECT_GT(object_triangles, 6000u);
  EXPECT_GT(object_triangles * s.instances.size(), uint64_t(1) << 27);
  EXPECT_EQ(s.geometry.count(), 25600u);
  // Every pixel looks at a tree or between trees; a ray down the middle of tree (3, 5) hits it
  // on its top, facing the light.
  Hit h;
  Ray down{Vec3(0.1f * (3 - 79.5f), 0.1f * (5 - 79.5f), 5), Vec3(0, 0, -1), kInfinity};
  ASSERT_TRUE(s.intersect(down, h));
  EXPECT_EQ(s.geometry.instance_of(h.prim), 3u * 160u + 5u);
  Scene::HitInfo x = s.resolve(down, h);
  EXPECT_NEAR(x.sp.p.z, 0.04f, 0.004f);
  EXPECT_GT(x.sp.ng.z, 0.9f);
  Film film(64, 64);
  RenderOptions opt;
  opt.sample_end = 2;
  render(s, film, opt);
  double lit = 0;
  for (int y = 0; y < 64; ++y)
    for (int x2 = 0; x2 < 64; ++x2) lit += test::pixel_mean(film, x2, y, 1);
  EXPECT_GT(lit / (64 * 64), 0.02) << "the trees' tops are lit";
}

TEST_F(Instancing, ObjectsAndInstancesAreCheckedAsTheyAreRead) {
  const std::string sphere = R"({"type": "sphere", "radius": 1, "material": "a"})";
  auto scene = [&](const std::string& objects, const std::string& shapes) {
    return fmt::format(R"({{{} "objects": [{}], "shapes": [{}]}})", kHead, objects, shapes);
  };
  const std::string ball = fmt::format(R"({{"name": "ball", "shapes": [{}]}})", sphere);
  EXPECT_NE(error(scene(ball, R"({"type": "instance", "object": "cube"})")).find("shapes[0].object: no object named \"cube\""), std::string::npos);
  EXPECT_NE(error(scene(ball + "," + ball, "")).find("objects[1].name: an object named \"ball\" exists already"), std::string::npos);
  EXPECT_NE(error(scene(R"({"name": "none", "shapes": []})", "")).find("objects[0].shapes: an object needs at least one shape"), std::string::npos);
  EXPECT_NE(error(scene(fmt::format(R"({{"name": "x", "shapes": [{}, {{"type": "instance", "object": "ball"}}]}})", sphere), ""))
                .find("objects[0].shapes[1].type: an object cannot hold instances"),
            std::string::npos);
  EXPECT_NE(error(scene(R"({"name": "lamp", "shapes": [{"type": "sphere", "emission": {"radiance": 1}}]})", ""))
                .find("objects[0].shapes[0].emission: the shapes of an object cannot emit"),
            std::string::npos);
  EXPECT_NE(error(scene(ball, R"({"type": "instance", "object": "ball", "material": "a"})")).find("shapes[0].material: unknown key"), std::string::npos);
  EXPECT_NE(error(scene(ball, R"({"type": "instance", "object": "ball", "transform": {"translate": [1e31, 0, 0]}})"))
                .find("shapes[0]: the instance reaches beyond the coordinate limit"),
            std::string::npos);
  EXPECT_NE(error(scene(ball, R"({"type": "instance", "object": "ball", "transform": [{"scale": 1e-20}, {"scale": 1e-20}]})"))
                .find("shapes[0].transform: the transform or its inverse is beyond the range of 32-bit floats"),
            std::string::npos);
  EXPECT_EQ(error(scene(ball, R"({"type": "instance", "object": "ball"})")), "");
}

}  // namespace
}  // namespace tray
