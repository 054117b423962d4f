// Chi-square tests of light sampling from a reference point: the directions sample_li returns
// against the solid-angle density pdf_li reports.
#include <gtest/gtest.h>

#include "lights/light.h"
#include "lights/light_sampler.h"
#include "stats/chi2.h"

namespace tray {
namespace {

constexpr int kRuns = 5;

void check_area_light(const AreaLight& light, Vec3 ref, const char* name) {
  stats::SphereGridOptions o;
  o.significance = stats::sidak(0.01, kRuns);
  o.samples = 300000;
  o.theta_bins = 41;
  o.phi_bins = 82;
  o.integration_steps = 10;
  auto r = stats::chi2_sphere(
      [&](Vec2 u, float) -> std::optional<Vec3> {
        auto s = light.sample_li(ref, u);
        if (!s) return std::nullopt;
        EXPECT_NEAR(s->pdf, light.pdf_li(ref, s->wi), 2e-3f * s->pdf) << name;
        return s->wi;
      },
      [&](Vec3 w) { return double(light.pdf_li(ref, w)); }, o);
  EXPECT_TRUE(r.passed) << name << ": " << r.message;
}

TEST(ChiSquare, SphereLight) {
  check_area_light(AreaLight{Sphere{Vec3(0.3f, 0.2f, 1.5f), 0.8f}, Rgb(1.0f)}, Vec3(0.0f), "sphere outside");
}

TEST(ChiSquare, SphereLightFromInside) {
  check_area_light(AreaLight{Sphere{Vec3(0.1f, 0.0f, 0.2f), 1.0f}, Rgb(1.0f), true}, Vec3(0.0f), "sphere inside");
}

TEST(ChiSquare, DiscLight) {
  check_area_light(AreaLight{Disc(Vec3(0.2f, 0.1f, 1.0f), Vec3(0.3f, 0.2f, -1.0f), 0.9f), Rgb(1.0f)}, Vec3(0.0f), "disc");
}

TEST(ChiSquare, QuadLight) {
  check_area_light(AreaLight{Quad(Vec3(-0.5f, -0.6f, 0.7f), Vec3(1.2f, 0, 0.2f), Vec3(0, 0.9f, 0.1f)), Rgb(1.0f), true},
                   Vec3(0.0f), "quad");
}

TEST(ChiSquare, TriangleLight) {
  Triangle t;
  t.p[0] = Vec3(-0.5f, -0.5f, 0.6f);
  t.p[1] = Vec3(0.9f, -0.2f, 0.8f);
  t.p[2] = Vec3(0.0f, 0.8f, 0.5f);
  check_area_light(AreaLight{t, Rgb(1.0f), true}, Vec3(0.0f), "triangle");
}

TEST(PointLight, IntensityFallsWithTheSquareOfDistance) {
  PointLight l{Vec3(0, 2, 0), Rgb(8.0f)};
  auto s = l.sample_li(Vec3(0, 0, 0), Vec2(0.5f, 0.5f));
  ASSERT_TRUE(s);
  EXPECT_FLOAT_EQ(s->L.r, 2.0f);
  EXPECT_TRUE(s->delta);
  EXPECT_FLOAT_EQ(s->wi.y, 1.0f);
}

}  // namespace
}  // namespace tray

namespace tray {
namespace {

// An emissive mesh seen from a point it does not occlude: a tilted fan of triangles of
// different sizes, sampled by area across triangles.
TEST(ChiSquare, MeshLight) {
  Mesh m;
  auto& g = m.geom;
  g.positions = {{-0.6f, -0.5f, 0.8f}, {0.7f, -0.4f, 1.0f}, {0.5f, 0.6f, 0.9f}, {-0.4f, 0.7f, 0.6f}, {0.0f, -1.0f, 0.7f}};
  g.indices = {0, 1, 2, 0, 2, 3, 0, 4, 1};
  MeshLight light;
  for (uint32_t t = 0; t < 3; ++t) {
    light.triangles.push_back(t);
    light.radiance.push_back(Rgb(1.0f));
  }
  light.two_sided = true;
  light.finish(m);
  stats::SphereGridOptions o;
  o.significance = stats::sidak(0.01, kRuns + 1);
  o.samples = 300000;
  o.theta_bins = 41;
  o.phi_bins = 82;
  o.integration_steps = 10;
  auto pdf = [&](Vec3 w) -> double {
    // The first triangle along w, and the density of its point.
    Ray r{Vec3(0.0f), w, kInfinity};
    float best = kInfinity;
    Vec3 n;
    for (uint32_t t = 0; t < 3; ++t) {
      Vec3 a, b, c;
      m.vertices(t, a, b, c);
      float th;
      Vec2 uv;
      if (intersect_triangle(r.o, RayShear(w), best, a, b, c, th, uv)) {
        best = th;
        n = normalize(cross(b - a, c - a));
      }
    }
    if (best == kInfinity) return 0.0;
    return double(best) * best / (std::fabs(dot(n, w)) * light.total_area);
  };
  auto r = stats::chi2_sphere(
      [&](Vec2 u, float) -> std::optional<Vec3> {
        auto s = light.sample_li(Vec3(0.0f), u);
        if (!s) return std::nullopt;
        EXPECT_NEAR(s->pdf, pdf(s->wi), 2e-3 * s->pdf);
        return s->wi;
      },
      pdf, o);
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(LightSampler, PowersOfHugeScenesGiveFiniteProbabilities) {
  // The power of an infinite or directional light grows with the scene's radius squared: at a
  // radius of 1e25 it overflows a float. The probabilities stay those of the powers, in
  // proportion, and every draw returns one of them.
  ConstantInfiniteLight sky;
  sky.L = Rgb(1.0f);
  sky.scene_radius = 1e25f;
  DirectionalLight sun{Vec3(0, 0, -1), Rgb(2.0f), 1e25f};
  PointLight lamp;
  lamp.intensity = Rgb(1.0f);
  std::vector<Light> lights{sky, sun, lamp};
  LightSampler ls;
  ls.build(lights, LightSelection::kPower);
  // 4 pi^2 r^2 against pi r^2 * 2: the sky has 2 pi times the sun's power; the lamp next to none.
  const double sky_p = 4 * kPiD * kPiD, sun_p = 2 * kPiD;
  const Vec3 p(0.0f), n(0, 0, 1);
  EXPECT_NEAR(ls.probability(0, -1, p, n), sky_p / (sky_p + sun_p), 1e-6);
  EXPECT_NEAR(ls.probability(1, -1, p, n), sun_p / (sky_p + sun_p), 1e-6);
  EXPECT_GE(ls.probability(2, -1, p, n), 0.0f);
  EXPECT_LT(ls.probability(2, -1, p, n), 1e-30f);
  for (float u : {0.0f, 0.3f, 0.7f, 0.8f, 0.99f}) {
    LightPick pick;
    ASSERT_TRUE(ls.pick(p, n, u, pick)) << u;
    ASSERT_LT(pick.light, 2u) << u;
    EXPECT_TRUE(std::isfinite(pick.prob) && pick.prob > 0) << u;
    EXPECT_EQ(pick.prob, ls.probability(pick.light, -1, p, n)) << u;
  }
}

}  // namespace
}  // namespace tray

namespace tray {
namespace {

// A mesh light's sample is the mesh's own surface point: the position, and the geometric
// normal turned to the side of the vertex normals, bit for bit as Mesh::surface gives them at
// the same barycentrics; a one-sided emitter then sends light only to that side.
TEST(MeshLight, SamplesAreTheMeshSurfacePoints) {
  Mesh m;
  auto& g = m.geom;
  g.positions = {{-1, -1, 2}, {1, -1, 2.5f}, {1, 1, 2}, {-1, 1, 1.5f}};
  g.indices = {0, 1, 2, 0, 2, 3};
  // Both windings face about +z. The first triangle's vertex normals agree; the second's turn
  // from +z to -z across it, so its geometric normal faces one way or the other by the point.
  g.normals = {{0.1f, 0, 1}, {0, 0.2f, 1}, {0.1f, 0.1f, 0.2f}, {0, 0, -1}};
  g.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  MeshLight light;
  for (uint32_t t = 0; t < 2; ++t) {
    light.triangles.push_back(t);
    light.radiance.push_back(Rgb(1, 2, 3));
  }
  light.finish(m);
  int front = 0, back = 0;
  for (uint32_t t = 0; t < 2; ++t)
    for (int i = 0; i < 400; ++i) {
      const Vec2 u((float(i % 20) + 0.37f) / 20, (float(i / 20) + 0.61f) / 20);
      const SurfacePoint sp = m.surface(t, square_to_triangle(u));
      for (float z : {0.0f, 4.0f}) {
        const Vec3 ref(0.1f, -0.2f, z);
        auto s = light.sample_triangle_li(t, ref, u);
        if (dot(sp.ng, ref - sp.p) <= 0) {
          EXPECT_FALSE(s) << "triangle " << t << " sample " << i << " seen from behind";
          continue;
        }
        ASSERT_TRUE(s) << t << " " << i;
        ++(z == 0 ? front : back);  // z = 0 is below the mesh
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(std::bit_cast<uint32_t>(s->p[k]), std::bit_cast<uint32_t>(sp.p[k])) << t << " " << i;
          EXPECT_EQ(std::bit_cast<uint32_t>(s->n[k]), std::bit_cast<uint32_t>(sp.ng[k])) << t << " " << i;
        }
        EXPECT_EQ(s->L.b, 3.0f);
      }
    }
  // The point above (z = 4) is lit by the first triangle and part of the second, the point
  // below (z = 0) by the rest of the second.
  EXPECT_GT(back, 400);
  EXPECT_GT(front, 50);
}

// Emission textures: a light sample's radiance is the light's radiance times the texture at
// the sampled point, for analytic shapes and for meshes (whose uvs place the texture).
TEST(TexturedEmission, SamplesCarryTheTextureAtTheirPoint) {
  std::vector<Texture> textures = {CheckerboardTexture{Rgb(1.0f), Rgb(0.25f), UvTransform{Vec2(4, 4), Vec2(0, 0)}}};
  auto checker = [&](Vec2 uv) { return eval_texture(textures[0], uv); };
  AreaLight quad{Quad(Vec3(-1, -1, 2), Vec3(2, 0, 0), Vec3(0, 2, 0)), Rgb(2, 3, 4), true, 0, texture_mean(textures[0])};
  quad.emission = &textures[0];
  Mesh m;
  m.geom.positions = {{-1, -1, 2}, {1, -1, 2}, {1, 1, 2}, {-1, 1, 2}};
  m.geom.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.geom.indices = {0, 1, 2, 0, 2, 3};
  MeshLight mesh;
  for (uint32_t t = 0; t < 2; ++t) {
    mesh.triangles.push_back(t);
    mesh.radiance.push_back(Rgb(2, 3, 4));
    mesh.texture.push_back(0);
    mesh.texture_mean.push_back(texture_mean(textures[0]));
  }
  mesh.two_sided = true;
  mesh.finish(m);
  mesh.textures = &textures;
  int dim = 0;
  for (int i = 0; i < 256; ++i) {
    const Vec2 u((float(i % 16) + 0.5f) / 16, (float(i / 16) + 0.5f) / 16);
    for (const Light& l : {Light(quad), Light(mesh)}) {
      auto s = std::visit([&](const auto& x) { return x.sample_li(Vec3(0.1f, 0.2f, 0), u); }, l);
      ASSERT_TRUE(s);
      // The point's (u, v) on this square: its position mapped from [-1, 1]^2.
      const Vec2 uv(0.5f * (s->p.x + 1), 0.5f * (s->p.y + 1));
      const Rgb want = Rgb(2, 3, 4) * checker(uv);
      EXPECT_FLOAT_EQ(s->L.r, want.r) << i;
      EXPECT_FLOAT_EQ(s->L.b, want.b) << i;
      dim += want.r < 1;
    }
  }
  EXPECT_GT(dim, 100) << "both kinds of check were sampled";
  // The choice among lights weighs the mean radiance: (1 + 0.25) / 2 of the untextured.
  AreaLight plain = quad;
  plain.texture = -1, plain.texture_mean = Rgb(1.0f), plain.emission = nullptr;
  EXPECT_NEAR(quad.power() / plain.power(), 0.625, 1e-6);
  EXPECT_NEAR(mesh.power() / plain.power(), 0.625, 1e-5);
}

}  // namespace
}  // namespace tray
