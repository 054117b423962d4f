// Every accelerator returns the same closest primitive, distance and occlusion as brute force.
#include <gtest/gtest.h>

#include <bit>
#include <span>

#include "accel/accelerator.h"
#include "accel/bvh_build.h"
#include "core/rng.h"
#include "core/warp.h"
#include "scene/instance.h"
#include "scene/mesh.h"

namespace tray {
namespace {

std::vector<Shape> random_shapes(int n, uint64_t seed) {
  Pcg32 rng(seed, 1);
  auto u = [&] { return rng.next_float(); };
  auto point = [&] { return Vec3(8 * u() - 4, 8 * u() - 4, 8 * u() - 4); };
  std::vector<Shape> shapes;
  for (int i = 0; i < n; ++i) {
    Vec3 c = point();
    switch (i % 4) {
      case 0: shapes.push_back({Sphere{c, 0.05f + 0.4f * u()}}); break;
      case 1: shapes.push_back({Disc(c, square_to_uniform_sphere(Vec2(u(), u())), 0.1f + 0.5f * u())}); break;
      case 2: shapes.push_back({Quad(c, Vec3(u() - 0.5f, u() - 0.5f, u()), Vec3(u(), u() - 0.5f, u() - 0.5f))}); break;
      default: {
        Triangle t;
        t.p[0] = c;
        t.p[1] = c + Vec3(u() - 0.5f, u() - 0.5f, u() - 0.5f);
        t.p[2] = c + Vec3(u() - 0.5f, u() - 0.5f, u() - 0.5f);
        shapes.push_back({t});
      }
    }
  }
  return shapes;
}

// A sphere-ish closed mesh of about 2 * n * n triangles, with some noise on the radius.
Mesh noisy_sphere(int n, Vec3 c, float r, uint64_t seed) {
  Pcg32 rng(seed, 5);
  Mesh m;
  auto& g = m.geom;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      float th = kPi * float(i) / float(n), ph = 2 * kPi * float(j) / float(2 * n);
      float rr = (i == 0 || i == n) ? r : r * (1 + 0.05f * (rng.next_float() - 0.5f));
      g.positions.push_back(c + Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)) * rr);
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      uint32_t a = uint32_t(i * 2 * n + j), b = uint32_t(i * 2 * n + (j + 1) % (2 * n));
      uint32_t c2 = a + uint32_t(2 * n), d = b + uint32_t(2 * n);
      for (uint32_t k : {a, c2, b, b, c2, d}) g.indices.push_back(k);
    }
  remove_degenerate_triangles(g);
  return m;
}

struct Checked {
  int hits = 0;
};

// With `reference`, brute force runs over that geometry instead of g (for instances, the same
// scene whose objects are searched by brute force too).
void compare(const SceneGeometry& g, AccelKind kind, bool simd, Checked& out, const SceneGeometry* reference = nullptr) {
  Accelerator acc, brute;
  acc.build(g, kind);
  brute.build(reference ? *reference : g, AccelKind::kBruteForce);
  Bvh scalar;
  if (kind == AccelKind::kBvh && !simd) {
    scalar.build(g);
    scalar.use_simd(false);
  }
  auto closest = [&](const Ray& r, Hit& h) { return kind == AccelKind::kBvh && !simd ? scalar.intersect(r, h) : acc.intersect(r, h); };
  auto any = [&](const Ray& r) { return kind == AccelKind::kBvh && !simd ? scalar.occluded(r) : acc.occluded(r); };
  Pcg32 rng(99, 2);
  for (int i = 0; i < 4000; ++i) {
    // Origins inside and outside the cloud of shapes; some rays with a finite t_max; some with
    // zero direction components; some grazing along a box face.
    Vec3 o(12 * rng.next_float() - 6, 12 * rng.next_float() - 6, 12 * rng.next_float() - 6);
    Vec3 d = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    if (i % 7 == 0) d = Vec3(d.x, 0, d.z);
    if (i % 11 == 0) d = Vec3(0, 0, d.z > 0 ? 1.0f : -1.0f);
    if (length_squared(d) == 0) continue;
    d = normalize(d);
    Ray r{o, d, i % 3 == 0 ? 4.0f : kInfinity};
    Hit a, b;
    bool ha = closest(r, a), hb = brute.intersect(r, b);
    ASSERT_EQ(ha, hb) << accel_name(kind) << " ray " << i;
    if (ha) {
      ++out.hits;
      EXPECT_EQ(a.prim, b.prim) << accel_name(kind) << " ray " << i;
      EXPECT_EQ(a.inner, b.inner) << accel_name(kind) << " ray " << i;
      EXPECT_NEAR(a.t, b.t, 1e-5f * b.t);
    }
    EXPECT_EQ(any(r), hb) << accel_name(kind) << " ray " << i;
  }
}

std::vector<AccelKind> kinds() {
  std::vector<AccelKind> k{AccelKind::kBvh, AccelKind::kLbvh};
  if (EmbreeAccel::available()) k.push_back(AccelKind::kEmbree);
  return k;
}

TEST(Accel, EveryAcceleratorAgreesWithBruteForce) {
  for (int n : {1, 7, 300}) {
    auto shapes = random_shapes(n, uint64_t(n));
    std::vector<Mesh> meshes;
    if (n > 1) meshes.push_back(noisy_sphere(12, Vec3(1, 0.5f, -1), 2.0f, 3));
    if (n > 7) meshes.push_back(noisy_sphere(30, Vec3(-2, 1, 1), 1.5f, 4));
    SceneGeometry g(shapes, meshes);
    for (AccelKind kind : kinds()) {
      Checked c;
      compare(g, kind, true, c);
      EXPECT_GT(c.hits, 0);
    }
    Checked c;
    compare(g, AccelKind::kBvh, false, c);  // the scalar kernel
    EXPECT_GT(c.hits, 0);
  }
}

// Cut-outs (materials with alpha) are tested through SceneGeometry::intersect by every
// accelerator, and the alpha test of a ray decides the same everywhere.
TEST(Accel, CutOutsAgreeWithBruteForce) {
  auto shapes = random_shapes(300, 11);
  std::vector<Mesh> meshes{noisy_sphere(12, Vec3(1, 0.5f, -1), 2.0f, 3), noisy_sphere(30, Vec3(-2, 1, 1), 1.5f, 4)};
  std::vector<Material> materials(4, Material(Lambertian{}));
  materials[1].set_alpha(0.5f);
  materials[2].set_alpha(1.0f, 0);
  materials[3].set_alpha(0.8f, 0);
  std::vector<Texture> textures{CheckerboardTexture{Rgb(0.0f), Rgb(1.0f), UvTransform{Vec2(4, 4), Vec2(0, 0)}}};
  for (size_t i = 0; i < shapes.size(); ++i) shapes[i].material = uint32_t(i % 4);
  meshes[0].material = 1;
  meshes[1].face_material.resize(meshes[1].geom.triangle_count());
  for (size_t f = 0; f < meshes[1].face_material.size(); ++f) meshes[1].face_material[f] = uint32_t(f % 4);
  SceneGeometry g(shapes, meshes, materials, textures);
  EXPECT_TRUE(g.has_alpha(1));
  EXPECT_FALSE(g.has_alpha(0));
  EXPECT_FALSE(g.is_triangle(g.shape_count()));  // the first mesh is a cut-out
  for (AccelKind kind : kinds()) {
    Checked c;
    compare(g, kind, true, c);
    EXPECT_GT(c.hits, 0);
  }
  Checked c;
  compare(g, AccelKind::kBvh, false, c);
  EXPECT_GT(c.hits, 0);
}

// Objects in their own space, each placed several times by transforms that rotate, scale
// unevenly and mirror, next to shapes and a mesh of the scene's own.
struct InstancedScene {
  std::vector<Shape> shapes;
  std::vector<Mesh> meshes;
  std::vector<Object> objects;
  std::vector<Instance> instances;
  SceneGeometry geometry;

  explicit InstancedScene(AccelKind object_kind) {
    shapes = random_shapes(20, 21);
    meshes.push_back(noisy_sphere(8, Vec3(3, 3, 3), 0.8f, 22));
    objects.resize(2);
    objects[0].shapes = random_shapes(40, 23);
    objects[0].meshes.push_back(noisy_sphere(10, Vec3(0.5f, 0, 0), 1.0f, 24));
    objects[1].meshes.push_back(noisy_sphere(16, Vec3(0, 0, 0), 1.5f, 25));
    const Transform placements[] = {
        Transform::translate(Vec3(-3, 0, 0)),
        Transform::translate(Vec3(2, -2, 1)) * Transform::rotate(40, Vec3(1, 2, 3)) * Transform::scale(Vec3(0.5f, 1.2f, 0.3f)),
        Transform::translate(Vec3(0, 3, -2)) * Transform::scale(Vec3(-0.7f, 0.7f, 0.7f)),  // a mirror
        Transform::rotate(-75, Vec3(0, 1, 0)) * Transform::scale(Vec3(0.25f)),
    };
    for (uint32_t i = 0; i < 4; ++i) instances.emplace_back(i % 2, placements[i]);
    instances.emplace_back(1u, Transform::translate(Vec3(-1, -3, 2)) * Transform::scale(Vec3(0.6f, 0.6f, 2.0f)));
    for (Object& o : objects) {
      o.geometry = SceneGeometry(o.shapes, o.meshes);
      o.accel.build(o.geometry, object_kind);
    }
    geometry = SceneGeometry(shapes, meshes, {}, {}, instances, objects);
  }
};

// Each accelerator over instances, whose objects have the same kind of accelerator, against
// brute force over instances whose objects are searched by brute force.
TEST(Accel, InstancesAgreeWithBruteForce) {
  InstancedScene reference(AccelKind::kBruteForce);
  const uint32_t first_instance = uint32_t(reference.shapes.size() + reference.meshes[0].geom.triangle_count());
  ASSERT_TRUE(reference.geometry.is_instance(first_instance));
  EXPECT_FALSE(reference.geometry.is_instance(first_instance - 1));
  EXPECT_FALSE(reference.geometry.is_triangle(first_instance));
  EXPECT_EQ(reference.geometry.count(), first_instance + 5);
  for (AccelKind kind : kinds()) {
    InstancedScene scene(kind);
    Checked c;
    compare(scene.geometry, kind, true, c, &reference.geometry);
    EXPECT_GT(c.hits, 400);
  }
  InstancedScene scene(AccelKind::kBvh);
  Checked c;
  compare(scene.geometry, AccelKind::kBvh, false, c, &reference.geometry);
  EXPECT_GT(c.hits, 400);
}

// A quad of constant alpha a stops a fraction a of the rays through it (a binomial count, within
// five standard deviations); with an alpha texture of 0 and 1 checks, exactly the rays through
// the checks of 1, whose hits keep their distance.
TEST(Accel, CutOutsStopTheirFractionOfRays) {
  std::vector<Shape> shapes{{Quad(Vec3(-1, -1, 0), Vec3(2, 0, 0), Vec3(0, 2, 0))}};
  std::vector<Material> materials(1, Material(Lambertian{}));
  std::vector<Texture> textures{CheckerboardTexture{Rgb(0.0f), Rgb(1.0f), UvTransform{Vec2(4, 4), Vec2(0, 0)}}};
  Pcg32 rng(5, 7);
  for (float a : {0.3f, 0.9f}) {
    materials[0].set_alpha(a);
    SceneGeometry g(shapes, {}, materials, textures);
    Accelerator bvh;
    bvh.build(g, AccelKind::kBvh);
    const int n = 20000;
    int stopped = 0;
    for (int i = 0; i < n; ++i) {
      Ray r{Vec3(1.8f * rng.next_float() - 0.9f, 1.8f * rng.next_float() - 0.9f, 1), Vec3(0.1f * rng.next_float(), 0, -1), kInfinity};
      Hit h;
      const bool hit = bvh.intersect(r, h);
      stopped += hit;
      EXPECT_EQ(bvh.occluded(r), hit);  // the same ray, the same decision
    }
    const double sd = std::sqrt(n * double(a) * (1 - a));
    EXPECT_NEAR(stopped, n * double(a), 5 * sd) << "alpha " << a;
  }
  materials[0].set_alpha(1.0f, 0);
  SceneGeometry g(shapes, {}, materials, textures);
  Accelerator bvh;
  bvh.build(g, AccelKind::kBvh);
  for (int i = 0; i < 2000; ++i) {
    float u = rng.next_float(), v = rng.next_float();
    // Away from the checks' edges, where rounding could put the hit in either check.
    if (std::fabs(u * 4 - std::round(u * 4)) < 0.1f || std::fabs(v * 4 - std::round(v * 4)) < 0.1f) continue;
    bool solid = ((int(u * 4) + int(v * 4)) & 1) == 1;
    Ray r{Vec3(2 * u - 1, 2 * v - 1, 1), Vec3(0, 0, -1), kInfinity};
    Hit h;
    ASSERT_EQ(bvh.intersect(r, h), solid) << u << ", " << v;
    EXPECT_EQ(bvh.occluded(r), solid);
    if (solid) {
      EXPECT_FLOAT_EQ(h.t, 1.0f);
    }
  }
}

// The builder's settings as the 8-wide BVH uses them: leaves of up to four, counted in blocks of
// four lanes, a node's test a quarter of a leaf's.
BuildOptions bvh_options() {
  BuildOptions opt;
  opt.max_leaf_size = 4;
  opt.block_size = 4;
  opt.traversal_cost = 0.25f;
  return opt;
}

// The leaves of a binary tree, each given as its primitives (a span of the tree's order).
template <typename Visit>
void for_each_leaf(const BinaryBvh& bvh, Visit&& visit) {
  std::vector<const BuildNode*> stack{bvh.root};
  while (!stack.empty()) {
    const BuildNode* n = stack.back();
    stack.pop_back();
    if (n->is_leaf()) {
      visit(std::span<const uint32_t>(bvh.order.data() + n->begin, n->count));
    } else {
      stack.push_back(n->child[0]);
      stack.push_back(n->child[1]);
    }
  }
}

// Primitives marked alone (instances) get leaves of their own, also where their boxes
// coincide; the others still share leaves, and the tree covers every primitive once.
TEST(BvhBuild, PrimitivesMarkedAloneGetLeavesOfTheirOwn) {
  Pcg32 rng(3, 3);
  std::vector<Bounds3> boxes;
  std::vector<uint8_t> alone;
  for (int i = 0; i < 3000; ++i) {
    Vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
    if (i % 10 == 0) c = Vec3(0.5f);  // coincident
    Bounds3 b;
    b.expand(c - Vec3(0.01f));
    b.expand(c + Vec3(0.01f));
    boxes.push_back(b);
    alone.push_back(i % 3 == 0);
  }
  for (bool mark : {false, true}) {
    BuildOptions opt = bvh_options();
    if (mark) opt.alone = alone;
    BinaryBvh bvh = build_binary_bvh(boxes, opt);
    std::vector<int> seen(boxes.size(), 0);
    int shared_alone = 0, shared_leaves = 0;
    for_each_leaf(bvh, [&](std::span<const uint32_t> prims) {
      shared_leaves += prims.size() > 1;
      for (uint32_t p : prims) {
        ++seen[p];
        shared_alone += prims.size() > 1 && alone[p];
      }
    });
    for (int s : seen) ASSERT_EQ(s, 1);
    EXPECT_GT(shared_leaves, 100) << mark;
    if (mark)
      EXPECT_EQ(shared_alone, 0);
    else
      EXPECT_GT(shared_alone, 100) << "unmarked, they share leaves";
  }
}

// A primitive tested one by one (BuildOptions::scalar: a shape, a cut-out) costs the SAH a block
// of its own, so it leaves the leaf of the triangles whose box holds it: the Cornell box's
// light under its ceiling. Unmarked, the three share one leaf, which every ray toward the
// ceiling would test whole.
TEST(BvhBuild, PrimitivesTestedOneByOneLeaveTheTrianglesLeaves) {
  std::vector<Bounds3> boxes(3);
  for (int k = 0; k < 2; ++k) {  // the two triangles of a ceiling: each one's box is the square
    boxes[size_t(k)].expand(Vec3(0, 1, 0));
    boxes[size_t(k)].expand(Vec3(1, 1, 1));
  }
  boxes[2].expand(Vec3(0.4f, 0.99f, 0.4f));  // the light just below it
  boxes[2].expand(Vec3(0.6f, 0.99f, 0.6f));
  const std::vector<uint8_t> scalar = {0, 0, 1};
  for (bool mark : {false, true}) {
    BuildOptions opt = bvh_options();
    if (mark) opt.scalar = scalar;
    BinaryBvh bvh = build_binary_bvh(boxes, opt);
    std::vector<int> seen(boxes.size(), 0);
    int light_with_triangles = 0;
    for_each_leaf(bvh, [&](std::span<const uint32_t> prims) {
      bool light = false;
      for (uint32_t p : prims) {
        ++seen[p];
        light |= p == 2;
      }
      light_with_triangles += light && prims.size() > 1;
    });
    for (int s : seen) ASSERT_EQ(s, 1);
    EXPECT_EQ(light_with_triangles, mark ? 0 : 1) << mark;
  }
}

// The bvh's closest hits (primitive and t) and occlusion against brute force for `rays`
// random rays from the box [-3, 3]^3; counts the rays that hit.
void expect_bvh_agrees_with_brute_force(const SceneGeometry& g, int rays, uint64_t seed, int& hits) {
  Accelerator bvh, brute;
  bvh.build(g, AccelKind::kBvh);
  brute.build(g, AccelKind::kBruteForce);
  Pcg32 rng(seed, 5);
  hits = 0;
  for (int i = 0; i < rays; ++i) {
    Vec3 o(6 * rng.next_float() - 3, 6 * rng.next_float() - 3, 6 * rng.next_float() - 3);
    Vec3 d = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    Ray r{o, d, kInfinity};
    Hit a, b;
    bool ha = bvh.intersect(r, a), hb = brute.intersect(r, b);
    ASSERT_EQ(ha, hb) << i;
    ASSERT_EQ(bvh.occluded(r), hb) << i;
    if (ha) {
      ++hits;
      EXPECT_EQ(a.prim, b.prim);
      EXPECT_EQ(a.t, b.t);
    }
  }
}

// Large enough that the builder bins and recurses in parallel.
TEST(Bvh, ParallelBuildOfALargeMeshAgreesWithBruteForce) {
  std::vector<Mesh> meshes{noisy_sphere(90, Vec3(0.0f), 2.0f, 8), noisy_sphere(40, Vec3(1, 1, 1), 1.0f, 9)};
  SceneGeometry g({}, meshes);
  ASSERT_GT(g.count(), 3u * 8192u);
  int hits = 0;
  expect_bvh_agrees_with_brute_force(g, 600, 5, hits);
  EXPECT_GT(hits, 100);
}

// Large enough that the builder's arrays and the tree's nodes and leaves ask for huge pages
// (core/huge_pages.h), which the nodes and leaves keep when the builder trims them.
TEST(Bvh, AMeshOnHugePagesAgreesWithBruteForce) {
  std::vector<Mesh> meshes{noisy_sphere(200, Vec3(0.0f), 2.0f, 12)};
  SceneGeometry g({}, meshes);
  ASSERT_GT(g.count(), 150000u);
  int hits = 0;
  expect_bvh_agrees_with_brute_force(g, 300, 6, hits);
  EXPECT_GT(hits, 50);
}

TEST(Bvh, ManyCoincidentPrimitivesStayShallow) {
  // Identical boxes force median splits; traversal must still find the closest.
  std::vector<Shape> shapes;
  for (int i = 0; i < 5000; ++i) shapes.push_back({Sphere{Vec3(0.0f), 1.0f + 1e-4f * float(i % 3)}});
  Accelerator bvh;
  bvh.build(SceneGeometry(shapes, {}), AccelKind::kBvh);
  Hit h;
  ASSERT_TRUE(bvh.intersect(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1), kInfinity}, h));
  EXPECT_NEAR(h.t, 5.0f - (1.0f + 2e-4f), 1e-5f);
}

TEST(Bvh, PrimitivesBeyondTheFloatRangeDoNotBreakTheBuild) {
  // Loaders refuse such shapes; the builder must still survive boxes whose centres or extents
  // overflow (infinite radius, centres near FLT_MAX) and keep finding the ordinary ones.
  std::vector<Shape> shapes;
  for (int i = 0; i < 64; ++i) shapes.push_back({Sphere{Vec3(3.0f * float(i), 0, 0), 1.0f}});
  shapes.push_back({Sphere{Vec3(3e38f, 0, 0), 1.0f}});
  shapes.push_back({Sphere{Vec3(-3e38f, 3e38f, 0), 3e38f}});
  shapes.push_back({Sphere{Vec3(0, 5, 0), kInfinity}});
  Accelerator bvh;
  bvh.build(SceneGeometry(shapes, {}), AccelKind::kBvh);
  for (int i = 0; i < 64; i += 7) {
    Hit h;
    ASSERT_TRUE(bvh.intersect(Ray{Vec3(3.0f * float(i), 0, -5), Vec3(0, 0, 1), 10.0f}, h)) << i;
    EXPECT_EQ(h.prim, uint32_t(i));
    EXPECT_NEAR(h.t, 4.0f, 1e-5f);
  }
}

TEST(Bvh, EmptySceneHasNoHits) {
  Accelerator bvh;
  bvh.build(SceneGeometry({}, {}), AccelKind::kBvh);
  Hit h;
  EXPECT_FALSE(bvh.intersect(Ray{Vec3(0.0f), Vec3(0, 0, 1), kInfinity}, h));
  EXPECT_FALSE(bvh.occluded(Ray{Vec3(0.0f), Vec3(0, 0, 1), kInfinity}));
}

// The same primitive, distance and barycentrics, bit for bit.
void expect_same_bits(const Hit& a, const Hit& b, int ray) {
  EXPECT_EQ(a.prim, b.prim) << "ray " << ray;
  EXPECT_EQ(std::bit_cast<uint32_t>(a.t), std::bit_cast<uint32_t>(b.t)) << "ray " << ray;
  EXPECT_EQ(std::bit_cast<uint32_t>(a.uv.x), std::bit_cast<uint32_t>(b.uv.x)) << "ray " << ray;
  EXPECT_EQ(std::bit_cast<uint32_t>(a.uv.y), std::bit_cast<uint32_t>(b.uv.y)) << "ray " << ray;
}

TEST(Bvh, SimdAndScalarKernelsGiveTheSameBits) {
  // Both kernels test a leaf's four triangles against the same t_max and keep the lowest lane
  // of the nearest hit; the SSE one does the scalar arithmetic in the same order. Rays aimed at
  // vertices and edges of a closed mesh, whose shared edges give ties and exact zeros.
  if (!Bvh::simd_available()) GTEST_SKIP() << "built without SIMD";
  std::vector<Mesh> meshes{noisy_sphere(12, Vec3(0.0f), 1.0f, 7)};
  std::vector<Shape> shapes{{Sphere{Vec3(0.3f, 0.2f, 0.1f), 0.2f}}};
  SceneGeometry g(shapes, meshes);
  Bvh simd, scalar;
  simd.build(g);
  scalar.build(g);
  scalar.use_simd(false);
  Pcg32 rng(12, 1);
  const auto& pos = meshes[0].geom.positions;
  const auto& idx = meshes[0].geom.indices;
  int hits = 0;
  for (int i = 0; i < 6000; ++i) {
    size_t f = rng.next_below(uint32_t(idx.size() / 3));
    Vec3 a = pos[idx[3 * f]], b = pos[idx[3 * f + 1]];
    Vec3 target = i % 3 == 0 ? a : i % 3 == 1 ? (a + b) * 0.5f : a * 0.3f + b * 0.7f;
    Vec3 o = i % 2 ? Vec3(0.0f) : square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float())) * 3.0f;
    Ray r{o, target - o, i % 5 == 0 ? 0.999f : kInfinity};
    Hit hs, hc;
    bool fs = simd.intersect(r, hs), fc = scalar.intersect(r, hc);
    ASSERT_EQ(fs, fc) << "ray " << i;
    EXPECT_EQ(simd.occluded(r), scalar.occluded(r)) << "ray " << i;
    if (!fs) continue;
    ++hits;
    expect_same_bits(hs, hc, i);
  }
  EXPECT_GT(hits, 4000);
}

TEST(Bvh, PairTraversalAnswersAsTheSingleQueries) {
  // intersect_and_occluded gives bit for bit the closest hit of intersect and the answer of
  // occluded, with both kernels: rays from points of a closed mesh and a cloud of shapes, each
  // with a shadow ray toward another point, as a path vertex traces them.
  std::vector<Mesh> meshes{noisy_sphere(16, Vec3(0.0f), 2.0f, 3)};
  std::vector<Shape> shapes = random_shapes(200, 5);
  SceneGeometry g(shapes, meshes);
  Pcg32 rng(31, 4);
  int hits = 0, blocked = 0, open = 0;
  for (bool simd : {true, false}) {
    Bvh bvh;
    bvh.build(g);
    bvh.use_simd(simd);
    for (int i = 0; i < 6000; ++i) {
      Vec3 o(8 * rng.next_float() - 4, 8 * rng.next_float() - 4, 8 * rng.next_float() - 4);
      Vec3 q(8 * rng.next_float() - 4, 8 * rng.next_float() - 4, 8 * rng.next_float() - 4);
      Vec3 d = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
      Ray ray{o, d, i % 4 == 0 ? 3.0f : kInfinity};
      Ray shadow{o, q - o, 1.0f - 1e-4f};
      Hit single, paired;
      bool h = bvh.intersect(ray, single);
      bool occ = bvh.occluded(shadow);
      auto r = bvh.intersect_and_occluded(ray, paired, shadow);
      ASSERT_EQ(r.hit, h) << "ray " << i;
      ASSERT_EQ(r.occluded, occ) << "ray " << i;
      (occ ? blocked : open) += 1;
      if (!h) continue;
      ++hits;
      expect_same_bits(paired, single, i);
    }
  }
  // Both answers of both queries occur often.
  EXPECT_GT(hits, 3000);
  EXPECT_GT(blocked, 1000);
  EXPECT_GT(open, 1000);
}

TEST(Watertight, RaysThroughSharedEdgesAndVerticesHit) {
  // A closed octahedron; rays from points inside it aimed exactly at its edges and vertices
  // must hit it: a leak between two triangles would let them escape.
  Vec3 v[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  std::vector<Shape> shapes;
  for (auto& t : f) {
    Triangle tri;
    for (int k = 0; k < 3; ++k) tri.p[k] = v[t[k]];
    shapes.push_back({tri});
  }
  std::vector<Mesh> meshes(1);
  for (auto& p : v) meshes[0].geom.positions.push_back(p);
  for (auto& t : f)
    for (int k = 0; k < 3; ++k) meshes[0].geom.indices.push_back(uint32_t(t[k]));
  SceneGeometry g(shapes, meshes);
  int tested = 0;
  std::vector<AccelKind> all = kinds();
  all.push_back(AccelKind::kBruteForce);
  for (AccelKind kind : all) {
  Accelerator acc;
  acc.build(g, kind);
  Pcg32 rng(3, 3);
  for (auto& t : f)
    for (int k = 0; k < 3; ++k) {
      Vec3 a = v[t[k]], b = v[t[(k + 1) % 3]];
      for (Vec3 target : {(a + b) * 0.5f, a, a * 0.25f + b * 0.75f}) {
        for (int j = 0; j < 20; ++j) {
          Vec3 o = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float())) * (0.55f * rng.next_float());
          Ray r{o, normalize(target - o), kInfinity};
          Hit h;
          EXPECT_TRUE(acc.intersect(r, h)) << accel_name(kind) << " missed " << target.x << ","
                                           << target.y << "," << target.z;
          ++tested;
        }
      }
    }
  }
  EXPECT_EQ(tested, int(all.size()) * 8 * 3 * 3 * 20);
}

}  // namespace
}  // namespace tray
