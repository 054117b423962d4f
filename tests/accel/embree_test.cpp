// The Embree accelerator: hits next to the ray origin (where Embree's own t is least precise)
// agree with brute force, t_max is an open bound for triangles and analytic shapes alike, and
// empty or shape-only scenes work. Skipped when tray is built without Embree.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/accelerator.h"
#include "core/rng.h"
#include "core/warp.h"

namespace tray {
namespace {

// A coarse sphere of 2 * n * n triangles plus one large two-triangle floor, so that triangle
// sizes differ by two orders of magnitude. The poles' vertices coincide, so that the
// triangles there are degenerate and removed: sin(pi) in float is 8.7e-8, not 0, and would
// leave slivers 1e-7 wide, whose t no triangle test computes reliably (docs/rendering.md).
Mesh sphere_and_floor(int n) {
  Mesh m;
  auto& g = m.geom;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      float th = kPi * float(i) / float(n), ph = 2 * kPi * float(j) / float(2 * n);
      const float sin_th = i == 0 || i == n ? 0.0f : std::sin(th);
      g.positions.push_back(Vec3(sin_th * std::cos(ph), sin_th * std::sin(ph), std::cos(th)) * 1.5f + Vec3(0.3f, 2.1f, -0.7f));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      uint32_t a = uint32_t(i * 2 * n + j), b = uint32_t(i * 2 * n + (j + 1) % (2 * n));
      uint32_t c = a + uint32_t(2 * n), d = b + uint32_t(2 * n);
      for (uint32_t k : {a, c, b, b, c, d}) g.indices.push_back(k);
    }
  uint32_t f = uint32_t(g.positions.size());
  for (Vec3 p : {Vec3(-40, -0.5f, -40), Vec3(40, -0.5f, -40), Vec3(40, -0.5f, 40), Vec3(-40, -0.5f, 40)})
    g.positions.push_back(p);
  for (uint32_t k : {0u, 2u, 1u, 0u, 3u, 2u}) g.indices.push_back(f + k);
  remove_degenerate_triangles(g);
  return m;
}

TEST(Embree, HitsNextToTheOriginAgreeWithBruteForce) {
  if (!EmbreeAccel::available()) GTEST_SKIP() << "built without Embree";
  std::vector<Mesh> meshes{sphere_and_floor(10)};
  std::vector<Shape> shapes{{Sphere{Vec3(2.5f, 0.5f, 1), 0.8f}}};
  SceneGeometry g(shapes, meshes);
  Accelerator embree, brute;
  embree.build(g, AccelKind::kEmbree);
  brute.build(g, AccelKind::kBruteForce);
  Pcg32 rng(17, 4);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    // An origin at distance 10^-k from a random point of a random triangle, k in 1..6, on
    // either side; a uniform direction, some of them grazing.
    uint32_t prim = 1 + rng.next_below(g.count() - 1);
    Vec3 a, b, c;
    g.triangle(prim, a, b, c);
    float u = rng.next_float(), v = rng.next_float();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    Vec3 n = normalize(cross(b - a, c - a));
    float dist = std::pow(10.0f, -float(1 + i % 6)) * (rng.next_float() < 0.5f ? -1.0f : 1.0f);
    Vec3 o = a + (b - a) * u + (c - a) * v + n * dist;
    Vec3 d = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    if (i % 5 == 0) d = normalize(d - n * (dot(d, n) * 0.999f));
    Ray r{o, d * (i % 7 == 0 ? 3.0f : 1.0f), i % 4 == 0 ? 0.5f : kInfinity};
    Hit he, hb;
    bool found = brute.intersect(r, hb);
    ASSERT_EQ(embree.intersect(r, he), found) << "ray " << i;
    EXPECT_EQ(embree.occluded(r), found) << "ray " << i;
    if (!found) continue;
    ++hits;
    EXPECT_EQ(he.prim, hb.prim) << "ray " << i;
    EXPECT_NEAR(he.t, hb.t, 1e-5f * hb.t) << "ray " << i;
    EXPECT_NEAR(he.uv.x, hb.uv.x, 1e-4f) << "ray " << i;
    EXPECT_NEAR(he.uv.y, hb.uv.y, 1e-4f) << "ray " << i;
  }
  EXPECT_GT(hits, 5000);
}

TEST(Embree, TMaxIsAnOpenBound) {
  if (!EmbreeAccel::available()) GTEST_SKIP() << "built without Embree";
  // A triangle (Embree's own test) and a sphere (a user primitive), each about t = 2 away: with
  // t_max the brute-force t there is no hit, with the next float above it there is.
  Triangle tri;
  tri.p[0] = Vec3(-1, -1, 2), tri.p[1] = Vec3(1, -1, 2), tri.p[2] = Vec3(0, 1, 2);
  std::vector<Shape> shapes{{tri}, {Sphere{Vec3(3, 0, 0), 1}}};
  SceneGeometry g(shapes, {});
  Accelerator acc, brute;
  acc.build(g, AccelKind::kEmbree);
  brute.build(g, AccelKind::kBruteForce);
  for (Vec3 d : {Vec3(0, 0, 1), Vec3(1, 0, 0)}) {
    Hit ref, h;
    ASSERT_TRUE(brute.intersect(Ray{Vec3(0.0f), d, kInfinity}, ref));
    EXPECT_FALSE(acc.intersect(Ray{Vec3(0.0f), d, ref.t}, h));
    EXPECT_FALSE(acc.occluded(Ray{Vec3(0.0f), d, ref.t}));
    float just_past = std::nextafter(ref.t, kInfinity);
    ASSERT_TRUE(acc.intersect(Ray{Vec3(0.0f), d, just_past}, h));
    EXPECT_EQ(h.prim, ref.prim);
    EXPECT_EQ(h.t, ref.t);
    EXPECT_TRUE(acc.occluded(Ray{Vec3(0.0f), d, just_past}));
  }
}

TEST(Embree, TriangleHitsGiveBarycentricsOfVertices1And2) {
  if (!EmbreeAccel::available()) GTEST_SKIP() << "built without Embree";
  std::vector<Mesh> meshes(1);
  meshes[0].geom.positions = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  meshes[0].geom.indices = {0, 1, 2};
  SceneGeometry g({}, meshes);
  Accelerator acc;
  acc.build(g, AccelKind::kEmbree);
  Hit h;
  ASSERT_TRUE(acc.intersect(Ray{Vec3(0.25f, 0.5f, 0), Vec3(0, 0, 1), kInfinity}, h));
  EXPECT_EQ(h.prim, 0u);
  EXPECT_NEAR(h.uv.x, 0.25f, 1e-6f);
  EXPECT_NEAR(h.uv.y, 0.5f, 1e-6f);
  EXPECT_GT(acc.memory_bytes(), 0u);
}

TEST(Embree, EmptySceneHasNoHits) {
  if (!EmbreeAccel::available()) GTEST_SKIP() << "built without Embree";
  Accelerator acc;
  acc.build(SceneGeometry({}, {}), AccelKind::kEmbree);
  Hit h;
  EXPECT_FALSE(acc.intersect(Ray{Vec3(0.0f), Vec3(0, 0, 1), kInfinity}, h));
  EXPECT_FALSE(acc.occluded(Ray{Vec3(0.0f), Vec3(0, 0, 1), kInfinity}));
}

TEST(Embree, BuildThrowsWhenNotBuiltIn) {
  if (EmbreeAccel::available()) GTEST_SKIP() << "built with Embree";
  Accelerator acc;
  EXPECT_THROW(acc.build(SceneGeometry({}, {}), AccelKind::kEmbree), std::runtime_error);
}

}  // namespace
}  // namespace tray
