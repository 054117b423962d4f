// SceneGeometry numbers the primitives: the shapes first, then every mesh's triangles in order.
#include "accel/scene_geometry.h"

#include <gtest/gtest.h>

#include "accel/accelerator.h"
#include "geometry/curve.h"
#include "scene/mesh.h"

namespace tray {
namespace {

// A mesh of n triangles side by side along x (none when n is 0).
Mesh strip(uint32_t n, float y) {
  Mesh m;
  for (uint32_t i = 0; i < n; ++i) {
    float x = float(i);
    for (Vec3 p : {Vec3(x, y, 0), Vec3(x + 1, y, 0), Vec3(x, y + 1, 0)}) m.geom.positions.push_back(p);
    for (uint32_t k = 0; k < 3; ++k) m.geom.indices.push_back(3 * i + k);
  }
  return m;
}

// Few meshes are found by a linear scan, many by a binary search: both give every triangle's
// mesh and index, empty meshes included.
TEST(SceneGeometry, EveryPrimitiveIsFoundInItsMesh) {
  for (uint32_t count : {1u, 3u, 8u, 9u, 200u}) {
    SCOPED_TRACE(testing::Message() << count << " meshes");
    std::vector<Mesh> meshes;
    for (uint32_t i = 0; i < count; ++i) meshes.push_back(strip(i % 5 == 2 ? 0 : 1 + (i * 7) % 4, float(i)));
    std::vector<Shape> shapes = {{Sphere{Vec3(0, 0, -5), 1}}, {Sphere{Vec3(0, 0, -8), 1}}};
    SceneGeometry g(shapes, meshes);
    uint32_t prim = 2;
    for (uint32_t m = 0; m < count; ++m)
      for (uint32_t t = 0; t < meshes[m].geom.triangle_count(); ++t, ++prim) {
        auto [mesh, tri] = g.mesh_triangle(prim);
        ASSERT_EQ(mesh, m) << "primitive " << prim;
        ASSERT_EQ(tri, t) << "primitive " << prim;
      }
    EXPECT_EQ(prim, g.count());
  }
}

// A straight curve along x of width 0.2 through the origin's (y, z) plane, as a tube or as a
// ribbon facing +z, with material 0.
Mesh curve_mesh(bool ribbon) {
  CurveDesc c;
  c.bezier = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  c.width0 = c.width1 = 0.2f;
  c.ribbon = ribbon;
  if (ribbon) c.normals = {Vec3(0, 0, 1), Vec3(0, 0, 1)};
  Mesh m;
  m.geom = tessellate_curve(c, curve_rings(c));
  return m;
}

// The BVH (both kernels) and every other accelerator that this build has, over g.
struct Accels {
  Bvh simd, scalar;
  std::vector<Accelerator> others;
  explicit Accels(const SceneGeometry& g) {
    simd.build(g);
    scalar.build(g);
    scalar.use_simd(false);
    for (AccelKind k : {AccelKind::kLbvh, AccelKind::kEmbree, AccelKind::kBruteForce}) {
      Accelerator a;
      try {
        a.build(g, k);
      } catch (const std::runtime_error&) {
        continue;  // Embree not built in
      }
      others.push_back(std::move(a));
    }
  }
};

// Whether any primitive is hit by (o, d), by every primitive's own test; every accelerator,
// and the BVH's pair query, must agree.
bool hit_any(const SceneGeometry& g, const Accels& accels, Vec3 o, Vec3 d, float* t = nullptr) {
  const Ray ray{o, d, kInfinity};
  Hit h, best{kInfinity, 0, {}};
  bool any = false;
  for (uint32_t p = 0; p < g.count(); ++p)
    if (g.intersect(p, Ray{o, d, best.t}, h)) any = true, best = h;
  auto check = [&](const auto& a, const char* name) {
    Hit hb;
    EXPECT_EQ(a.intersect(ray, hb), any) << name;
    EXPECT_EQ(a.occluded(ray), any) << name;
    if (any) {
      EXPECT_NEAR(hb.t, best.t, 1e-5f) << name;
    }
  };
  check(accels.simd, "bvh");
  check(accels.scalar, "bvh, scalar");
  for (const Accelerator& a : accels.others) check(a, "another accelerator");
  Hit hp;
  const auto pair = accels.simd.intersect_and_occluded(ray, hp, ray);
  EXPECT_EQ(pair.hit, any);
  EXPECT_EQ(pair.occluded, any);
  if (t) *t = best.t;
  return any;
}

// Light that a fibre's model sends into its tube leaves it: rays pass the tube's back faces
// when its material is a fibre's, and only then; a ribbon has no inside and is hit from both
// sides.
TEST(SceneGeometry, FibreTubesPassRaysFromInside) {
  const std::vector<Material> materials = {Material(Hair(Rgb(0.5f))), Material(Lambertian{Rgb(0.5f)})};
  for (uint32_t material : {0u, 1u}) {
    std::vector<Mesh> meshes = {curve_mesh(false)};
    meshes[0].material = material;
    ASSERT_TRUE(meshes[0].geom.fibres);
    SceneGeometry g({}, meshes, materials);
    const Accels bvh(g);
    EXPECT_GE(bvh.others.size(), 2u);
    float t = 0;
    ASSERT_TRUE(hit_any(g, bvh, Vec3(1.5f, 0.01f, 5), Vec3(0, 0, -1), &t)) << "the tube's outside is hit";
    EXPECT_NEAR(t, 5 - 0.1f, 0.02f);
    // From just inside the top of the tube, down through it.
    const bool back = hit_any(g, bvh, Vec3(1.5f, 0.01f, 0.05f), Vec3(0, 0, -1));
    EXPECT_EQ(back, material == 1) << "material " << material;
    // Along a chord from inside, toward the light above: the same.
    EXPECT_EQ(hit_any(g, bvh, Vec3(1.5f, 0, 0), normalize(Vec3(0, 1, 1))), material == 1);
  }
  std::vector<Mesh> meshes = {curve_mesh(true)};
  EXPECT_FALSE(meshes[0].geom.fibres);
  SceneGeometry g({}, meshes, materials);
  const Accels bvh(g);
  EXPECT_TRUE(hit_any(g, bvh, Vec3(1.5f, 0, 5), Vec3(0, 0, -1)));
  EXPECT_TRUE(hit_any(g, bvh, Vec3(1.5f, 0, -5), Vec3(0, 0, 1)));
}

}  // namespace
}  // namespace tray
