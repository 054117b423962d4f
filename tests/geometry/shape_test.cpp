// dp/du and dp/dv of every shape: the directions in which the surface parameters grow, checked
// against finite differences of the shape's own parametrisation (dp/dv also in length, which
// bump maps need).
#include <gtest/gtest.h>

#include "geometry/shape.h"
#include "scene/mesh.h"

namespace tray {
namespace {

void expect_parallel(Vec3 a, Vec3 b, const char* what) {
  ASSERT_GT(length(a), 0) << what;
  ASSERT_GT(length(b), 0) << what;
  EXPECT_GT(dot(normalize(a), normalize(b)), 0.999f) << what;
}

TEST(Shape, DpduFollowsTheParametrisation) {
  // Quad: u runs along edge_u.
  Quad q(Vec3(1, 2, 3), Vec3(0, 2, 0), Vec3(0, 0, -1));
  expect_parallel(q.dpdu(Hit{1, 0, Vec2(0.3f, 0.6f)}), Vec3(0, 1, 0), "quad");
  // Triangle: texture coordinates turned by 90 degrees turn dp/du with them.
  Triangle t;
  t.p[0] = Vec3(0, 0, 0), t.p[1] = Vec3(1, 0, 0), t.p[2] = Vec3(0, 1, 0);
  t.t[0] = Vec2(0, 0), t.t[1] = Vec2(1, 0), t.t[2] = Vec2(0, 1);
  expect_parallel(t.dpdu(Hit{}), Vec3(1, 0, 0), "triangle");
  t.t[1] = Vec2(0, 1), t.t[2] = Vec2(-1, 0);  // u = -b2: it grows away from p2, along -y
  expect_parallel(t.dpdu(Hit{}), Vec3(0, -1, 0), "turned triangle");
  t.t[1] = t.t[2] = Vec2(0, 0);  // no parametrisation: the first edge
  expect_parallel(t.dpdu(Hit{}), Vec3(1, 0, 0), "unparametrised triangle");
  // Sphere: u = phi / 2 pi, so dp/du is the finite difference of the point along u.
  Sphere s{Vec3(1, 1, 1), 2};
  for (Vec3 d : {Vec3(1, 0, 0), normalize(Vec3(-1, 2, 0.5f)), normalize(Vec3(0.3f, -0.2f, -0.9f))}) {
    Vec3 p = s.c + d * s.r;
    Vec2 uv = s.param(p);
    float phi = 2 * kPi * (uv.x + 1e-3f), theta = kPi * uv.y;
    Vec3 p2 = s.c + Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)) * s.r;
    expect_parallel(s.dpdu(Hit{1, 0, uv}), p2 - p, "sphere");
  }
  // Disc: u = distance from the centre / r.
  Disc disc(Vec3(0, 0, 1), Vec3(0, 0, 1), 2);
  Ray r{Vec3(0.5f, 0.7f, 3), Vec3(0, 0, -1), kInfinity};
  float th;
  Vec2 uv;
  ASSERT_TRUE(disc.intersect(r, th, uv));
  expect_parallel(disc.dpdu(Hit{th, 0, uv}), Vec3(0.5f, 0.7f, 0), "disc");
  // Mesh: from its uvs, or its barycentrics (the first edge) without them.
  Mesh m;
  m.geom.positions = {Vec3(0, 0, 0), Vec3(0, 0, 2), Vec3(0, 3, 0)};
  m.geom.indices = {0, 1, 2};
  expect_parallel(m.dpdu(0), Vec3(0, 0, 1), "mesh without uvs");
  m.geom.uvs = {Vec2(0, 0), Vec2(0, 1), Vec2(1, 0)};
  expect_parallel(m.dpdu(0), Vec3(0, 1, 0), "mesh with uvs");
}

void expect_vec(Vec3 a, Vec3 b, float rel, const char* what) {
  EXPECT_LT(length(a - b), rel * length(b)) << what << ": (" << a.x << ", " << a.y << ", " << a.z << ") against (" << b.x
                                             << ", " << b.y << ", " << b.z << ")";
}

TEST(Shape, DpdvIsTheDerivativeAlongV) {
  Quad q(Vec3(1, 2, 3), Vec3(0, 2, 0), Vec3(0, 0, -1));
  expect_vec(q.dpdv(Hit{1, 0, Vec2(0.3f, 0.6f)}), Vec3(0, 0, -1), 1e-6f, "quad");
  // Triangle with u = x / 2, v = y / 3.
  Triangle t;
  t.p[0] = Vec3(0, 0, 0), t.p[1] = Vec3(2, 0, 0), t.p[2] = Vec3(0, 3, 0);
  t.t[0] = Vec2(0, 0), t.t[1] = Vec2(1, 0), t.t[2] = Vec2(0, 1);
  expect_vec(t.dpdu(Hit{}), Vec3(2, 0, 0), 1e-6f, "triangle dp/du");
  expect_vec(t.dpdv(Hit{}), Vec3(0, 3, 0), 1e-6f, "triangle dp/dv");
  t.t[1] = t.t[2] = Vec2(0, 0);  // no parametrisation: the second edge
  expect_vec(t.dpdv(Hit{}), Vec3(0, 3, 0), 1e-6f, "unparametrised triangle");
  // Sphere: v = theta / pi.
  Sphere s{Vec3(1, 1, 1), 2};
  const float eps = 1e-3f;
  for (Vec3 d : {normalize(Vec3(1, 0.2f, 0.3f)), normalize(Vec3(-1, 2, 0.5f)), normalize(Vec3(0.3f, -0.2f, -0.9f))}) {
    Vec2 uv = s.param(s.c + d * s.r);
    auto at = [&](float v) {
      float phi = 2 * kPi * uv.x, theta = kPi * v;
      return s.c + Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)) * s.r;
    };
    expect_vec(s.dpdv(Hit{1, 0, uv}), (at(uv.y + eps) - at(uv.y - eps)) / (2 * eps), 1e-3f, "sphere");
  }
  // Disc: v = phi / 2 pi, at the point's distance from the centre.
  Disc disc(Vec3(0, 0, 1), Vec3(0, 0, 1), 2);
  Ray r{Vec3(0.5f, 0.7f, 3), Vec3(0, 0, -1), kInfinity};
  float th;
  Vec2 uv;
  ASSERT_TRUE(disc.intersect(r, th, uv));
  auto at = [&](float v) {
    float phi = 2 * kPi * v, rad = uv.x * disc.r;
    return disc.c + (disc.frame.s * std::cos(phi) + disc.frame.t * std::sin(phi)) * rad;
  };
  expect_vec(disc.dpdv(Hit{th, 0, uv}), (at(uv.y + eps) - at(uv.y - eps)) / (2 * eps), 1e-3f, "disc");
  // Mesh: from its uvs, or its barycentrics (the second edge) without them.
  Mesh m;
  m.geom.positions = {Vec3(0, 0, 0), Vec3(0, 0, 2), Vec3(0, 3, 0)};
  m.geom.indices = {0, 1, 2};
  expect_vec(m.dpdv(0), Vec3(0, 3, 0), 1e-6f, "mesh without uvs");
  m.geom.uvs = {Vec2(0, 0), Vec2(0, 1), Vec2(1, 0)};
  expect_vec(m.dpdv(0), Vec3(0, 0, 2), 1e-6f, "mesh with uvs");
}

// A point sampled on a shape knows its surface coordinates: the (u, v) that a ray hitting the
// shape there gets (so that emission textures are read at the same place either way).
TEST(Shape, AreaSamplesCarryTheirSurfaceCoordinates) {
  Triangle t;
  t.p[0] = Vec3(0, 0, 0), t.p[1] = Vec3(2, 0, 0), t.p[2] = Vec3(0, 1, 1);
  t.t[0] = Vec2(0.1f, 0.2f), t.t[1] = Vec2(0.9f, 0.3f), t.t[2] = Vec2(0.4f, 1.0f);
  const ShapeGeometry shapes[] = {Sphere{Vec3(1, 2, 3), 1.5f}, Disc(Vec3(0, 1, 0), normalize(Vec3(1, 2, 0.5f)), 2),
                                  Quad(Vec3(-1, 0, 2), Vec3(2, 0, 0), Vec3(0, 1, 1)), t};
  const char* names[] = {"sphere", "disc", "quad", "triangle"};
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(names[k]);
    for (int i = 0; i < 64; ++i) {
      const Vec2 u((float(i % 8) + 0.37f) / 8, (float(i / 8) + 0.61f) / 8);
      const AreaSample s = std::visit([&](const auto& g) { return g.sample_area(u); }, shapes[k]);
      // A ray toward the point along its normal, from outside (the sphere's sampled normals
      // point out, the others' sides are both hit).
      const Ray r{s.p + s.n * 0.5f, -s.n, kInfinity};
      float th;
      Vec2 huv;
      ASSERT_TRUE(std::visit([&](const auto& g) { return g.intersect(r, th, huv); }, shapes[k])) << i;
      const Vec2 uv = std::visit([&](const auto& g) { return g.surface(r, Hit{th, 0, huv}).uv; }, shapes[k]);
      // Around a circle, u = 0 and u = 1 are the same place.
      float du = std::fabs(uv.x - s.uv.x);
      if (k == 0) du = std::min(du, 1 - du);
      EXPECT_LT(du, 2e-4f) << i;
      const float dv = k == 1 ? std::min(std::fabs(uv.y - s.uv.y), 1 - std::fabs(uv.y - s.uv.y)) : std::fabs(uv.y - s.uv.y);
      EXPECT_LT(dv, 2e-4f) << i;
      // Spheres and discs may leave the (u, v) out; the point, normal and density are the same.
      if (k < 2) {
        const AreaSample p = std::visit(
            [&](const auto& g) {
              if constexpr (requires { g.sample_area(u, false); }) return g.sample_area(u, false);
              else return g.sample_area(u);
            },
            shapes[k]);
        EXPECT_EQ(p.p, s.p);
        EXPECT_EQ(p.n, s.n);
        EXPECT_EQ(p.pdf_area, s.pdf_area);
        EXPECT_EQ(p.uv.x, 0.0f);
      }
    }
  }
}

// A triangle's stored unit normal is the one it computes at each hit: hits and area samples
// are the same bits with it or without it.
TEST(Shape, TriangleStoredNormalIsTheComputedOne) {
  Triangle plain;
  plain.p[0] = Vec3(0.3f, -1.2f, 7.1f), plain.p[1] = Vec3(5.9f, 0.4f, 6.2f), plain.p[2] = Vec3(-2.2f, 3.3f, 9.8f);
  Triangle stored = plain;
  stored.cache_normal();
  ASSERT_TRUE(stored.has_unit_normal);
  EXPECT_FALSE(plain.has_unit_normal);
  // The normal of the counter-clockwise side, of unit length.
  EXPECT_GT(dot(stored.stored_unit_normal, plain.face_normal()), 0.0f);
  EXPECT_NEAR(length(stored.stored_unit_normal), 1.0f, 1e-6f);
  for (int i = 0; i < 16; ++i) {
    const Vec2 u((float(i % 4) + 0.5f) / 4, (float(i / 4) + 0.25f) / 4);
    const Hit h{1.0f, 0, Vec2(u.x * 0.5f, u.y * 0.5f)};
    const Ray r{Vec3(0, 0, 0), Vec3(0, 0, 1), kInfinity};
    const SurfacePoint a = plain.surface(r, h), b = stored.surface(r, h);
    EXPECT_EQ(a.ng, b.ng);
    EXPECT_EQ(a.ns, b.ns);
    EXPECT_EQ(a.p, b.p);
    const AreaSample sa = plain.sample_area(u), sb = stored.sample_area(u);
    EXPECT_EQ(sa.n, sb.n);
    EXPECT_EQ(sa.p, sb.p);
  }
}

}  // namespace
}  // namespace tray
