// The light BVH: its bounds never rule out a light that can reach a point, its probabilities
// sum to one less its failed picks and are those of its picks (chi-square), and the directions it makes next-event
// estimation sample follow the density MIS assumes (chi-square over the sphere).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "core/rng.h"
#include "core/warp.h"
#include "lights/light.h"
#include "lights/light_bvh.h"
#include "lights/light_bounds.h"
#include "lights/light_sampler.h"
#include "stats/chi2.h"

namespace tray {
namespace {

Vec3 random_unit(Pcg32& rng) { return square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float())); }
Vec3 random_point(Pcg32& rng, float size) {
  return Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f) * size;
}

// A small planar emitter: a triangle with its bounds.
struct Emitter {
  Vec3 a, b, c, n;
  bool two_sided;
  LightBounds bounds;
};
Emitter random_emitter(Pcg32& rng) {
  Emitter e;
  Vec3 centre = random_point(rng, 4);
  e.a = centre + random_point(rng, 0.6f);
  e.b = centre + random_point(rng, 0.6f);
  e.c = centre + random_point(rng, 0.6f);
  e.n = normalize(cross(e.b - e.a, e.c - e.a));
  e.two_sided = rng.next_float() < 0.2f;
  e.bounds.box.expand(e.a), e.bounds.box.expand(e.b), e.bounds.box.expand(e.c);
  e.bounds.w = e.n;
  e.bounds.cos_o = 1;
  e.bounds.cos_e = 0;
  e.bounds.phi = 0.1 + rng.next_float();
  e.bounds.two_sided = e.two_sided;
  return e;
}

// Wherever some point of an emitter sends light to p (in front of it, not along p's tangent
// plane), the emitter's bounds and those of every cluster holding it give p some importance:
// a zero there would make the light BVH miss that light, a bias.
TEST(LightBounds, ImportanceIsPositiveWhereverALightReaches) {
  Pcg32 rng(3, 5);
  int reaching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Emitter> group;
    for (int k = 0; k < 6; ++k) group.push_back(random_emitter(rng));
    LightBounds cluster;
    for (const Emitter& e : group) cluster = merge(cluster, e.bounds);
    for (int q = 0; q < 40; ++q) {
      Vec3 p = random_point(rng, 10), n = random_unit(rng);
      for (const Emitter& e : group) {
        bool reaches = false;
        for (int s = 0; s < 16 && !reaches; ++s) {
          Vec2 bc = square_to_triangle(Vec2(rng.next_float(), rng.next_float()));
          Vec3 x = e.a * (1 - bc.x - bc.y) + e.b * bc.x + e.c * bc.y;
          Vec3 d = p - x;
          float side = dot(e.n, d);
          reaches = (side > 1e-4f * length(d) || (e.two_sided && side < -1e-4f * length(d))) &&
                    std::fabs(dot(n, d)) > 1e-4f * length(d);
        }
        if (!reaches) continue;
        ++reaching;
        ASSERT_GT(e.bounds.importance(p, n), 0.0) << "trial " << trial;
        ASSERT_GT(cluster.importance(p, n), 0.0) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(reaching, 10000);
}

// A merged cone holds every normal of both cones it merges.
TEST(LightBounds, MergedConesHoldBothCones) {
  Pcg32 rng(8, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    LightBounds a, b;
    a.phi = b.phi = 1;
    a.box = b.box = Bounds3{Vec3(0.0f), Vec3(1.0f)};
    a.w = random_unit(rng), b.w = random_unit(rng);
    a.cos_o = 2 * rng.next_float() - 1, b.cos_o = trial % 3 == 0 ? 1.0f : 2 * rng.next_float() - 1;
    LightBounds m = merge(a, b);
    for (const LightBounds* c : {&a, &b}) {
      Frame f = Frame::from_normal(c->w);
      for (int s = 0; s < 20; ++s) {
        Vec3 d = f.to_world(square_to_uniform_cone(Vec2(rng.next_float(), rng.next_float()), c->cos_o));
        ASSERT_GE(dot(d, m.w), m.cos_o - 1e-5f) << "trial " << trial;
      }
      ASSERT_GE(dot(c->w, m.w), m.cos_o - 1e-6f);
    }
  }
}

// The orientation measure is the integral over the sphere of the cosine-weighted cone
// (Conty Estevez and Kulla 2018, eq. 1): 2 pi (int_0^to sin t dt + int_to^tw cos(t - to) sin t dt).
TEST(LightBounds, OrientationMeasureIsTheConeIntegral) {
  for (float cos_o : {1.0f, 0.9f, 0.3f, 0.0f, -0.4f, -1.0f})
    for (float cos_e : {0.0f, 0.5f, 0.95f}) {
      const double to = std::acos(double(cos_o)), te = std::acos(double(cos_e)), tw = std::min(to + te, M_PI);
      double sum = 0;
      const int n = 200000;
      for (int i = 0; i < n; ++i) {
        const double t = (i + 0.5) * M_PI / n;
        const double weight = t <= to ? 1.0 : t <= tw ? std::cos(t - to) : 0.0;
        sum += weight * std::sin(t) * M_PI / n;
      }
      EXPECT_NEAR(orientation_measure(cos_o, cos_e), 2 * M_PI * sum, 1e-4) << cos_o << " " << cos_e;
    }
}

// Four bounds evaluated together, in AVX2 lanes and lane by lane, give each lane
// ImportanceBounds::eval's bits: at points far away, near, inside the bounding sphere and on
// its boundary, with and without a normal, for one- and two-sided cones, narrow and wide, and
// empty lanes.
TEST(ImportanceBounds4, LanesGiveTheScalarBits) {
  Pcg32 rng(41, 2);
  int positive = 0, inside = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    ImportanceBounds4 four;
    ImportanceBounds one[4];
    for (int k = 0; k < 4; ++k) {
      if (trial % 7 == 0 && k == 3) continue;  // an empty lane
      LightBounds b;
      const Vec3 c = random_point(rng, 6);
      b.box = Bounds3{c, c + Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * (trial % 5 == 0 ? 0.0f : 2.0f)};
      b.w = random_unit(rng);
      b.cos_o = trial % 3 == 0 ? 1.0f : 2 * rng.next_float() - 1;
      b.cos_e = trial % 4 == 0 ? 0.0f : rng.next_float();
      b.phi = 0.01 + 10 * double(rng.next_float());
      b.two_sided = rng.next_float() < 0.3f;
      one[k] = ImportanceBounds(b);
      four.set(k, one[k]);
    }
    Vec3 p = random_point(rng, trial % 2 ? 4.0f : 16.0f);
    if (trial % 11 == 0) p = Vec3(four.cx[0], four.cy[0], four.cz[0]) + Vec3(four.r[0], 0, 0);  // on the sphere
    const Vec3 n = trial % 6 == 0 ? Vec3(0.0f) : random_unit(rng);
    alignas(32) double simd[4], lanes[4];
    four.eval(p, n, simd, true);
    four.eval(p, n, lanes, false);
    for (int k = 0; k < 4; ++k) {
      const double expected = one[k].eval(p, n);
      ASSERT_EQ(std::bit_cast<uint64_t>(simd[k]), std::bit_cast<uint64_t>(expected)) << "trial " << trial << " lane " << k;
      ASSERT_EQ(std::bit_cast<uint64_t>(lanes[k]), std::bit_cast<uint64_t>(expected)) << "trial " << trial << " lane " << k;
      positive += expected > 0;
      const double dx = double(p.x) - double(one[k].cx), dy = double(p.y) - double(one[k].cy), dz = double(p.z) - double(one[k].cz);
      inside += expected > 0 && !(dx * dx + dy * dy + dz * dz > double(one[k].r) * double(one[k].r));
    }
  }
  // Every branch of the scalar test was taken often.
  EXPECT_GT(positive, 20000);
  EXPECT_GT(inside, 1000);
  EXPECT_LT(positive, 70000);
}

// The tree's picks and probabilities are the same bits with its nodes evaluated in AVX2 lanes
// and lane by lane, over 2,000 emitters (a tree of several levels of four).
TEST(LightBvh, SimdAndScalarPicksAgree) {
  Pcg32 rng(5, 77);
  std::vector<LightEntry> entries;
  for (uint32_t i = 0; i < 2000; ++i) {
    Emitter e = random_emitter(rng);
    e.bounds.box = Bounds3{e.bounds.box.lo * 3.0f, e.bounds.box.hi * 3.0f};
    entries.push_back({i, -1, e.bounds});
  }
  LightBvh simd, scalar;
  simd.build(entries);
  scalar.build(entries);
  scalar.use_simd(false);
  EXPECT_LT(simd.node_count(), 1200u);  // where a binary tree has 1,999 inner nodes
  int picked = 0;
  for (int q = 0; q < 3000; ++q) {
    const Vec3 p = random_point(rng, 20), n = q % 5 == 0 ? Vec3(0.0f) : random_unit(rng);
    const float u = rng.next_float();
    uint32_t ea = 0, eb = 0;
    double pa = 0, pb = 0;
    const bool a = simd.pick(p, n, u, ea, pa), b = scalar.pick(p, n, u, eb, pb);
    ASSERT_EQ(a, b) << "point " << q;
    if (!a) continue;
    ++picked;
    ASSERT_EQ(ea, eb) << "point " << q;
    ASSERT_EQ(pa, pb) << "point " << q;
    const uint32_t other = uint32_t(rng.next_float() * 2000) % 2000;
    ASSERT_EQ(simd.pmf(p, n, other), scalar.pmf(p, n, other)) << "point " << q;
    ASSERT_NEAR(simd.pmf(p, n, ea), pa, 1e-12 * pa) << "point " << q;
  }
  EXPECT_GT(picked, 2000);
}

// Point, spot, quad, disc, sphere and triangle lights, a mesh light of several triangles and
// an environment: the bvh selection's probabilities at a point sum to one but for the picks
// that fail (no light in the cluster reached can light the point), each pick's
// probability is the one probability() reports, and the picks follow them (chi-square).
struct ManyLights {
  Mesh mesh;
  std::vector<Light> lights;
  LightSampler sampler;
  ManyLights() {
    Pcg32 rng(17, 3);
    for (int k = 0; k < 24; ++k) {
      Vec3 p = random_point(rng, 8);
      switch (k % 6) {
        case 0: lights.push_back(PointLight{p, Rgb(0.5f + rng.next_float())}); break;
        case 1: {
          SpotLight s{p, random_unit(rng), Rgb(2.0f), 0.9f, 0.7f};
          lights.push_back(s);
          break;
        }
        case 2: lights.push_back(AreaLight{Quad(p, random_point(rng, 1), random_point(rng, 1)), Rgb(1.0f, 2.0f, 3.0f), k % 4 == 0}); break;
        case 3: lights.push_back(AreaLight{Disc(p, random_unit(rng), 0.3f), Rgb(4.0f), false}); break;
        case 4: lights.push_back(AreaLight{Sphere{p, 0.2f}, Rgb(3.0f), false}); break;
        default: {
          Triangle t;
          t.p[0] = p, t.p[1] = p + random_point(rng, 1), t.p[2] = p + random_point(rng, 1);
          lights.push_back(AreaLight{t, Rgb(2.0f), false});
        }
      }
    }
    for (int k = 0; k < 30; ++k) mesh.geom.positions.push_back(Vec3(1.5f, 0, 0) + random_point(rng, 3));
    MeshLight ml;
    for (uint32_t t = 0; t < 10; ++t) {
      for (uint32_t v = 0; v < 3; ++v) mesh.geom.indices.push_back(3 * t + v);
      ml.triangles.push_back(t);
      ml.radiance.push_back(Rgb(0.5f + 0.2f * float(t)));
    }
    ml.finish(mesh);
    lights.push_back(ml);
    ConstantInfiniteLight sky;
    sky.L = Rgb(0.2f);
    sky.scene_radius = 20;
    lights.push_back(sky);
    sampler.build(lights, LightSelection::kBvh);
  }
  // Every (light, slot) the sampler can name.
  std::vector<std::pair<uint32_t, int32_t>> choices() const {
    std::vector<std::pair<uint32_t, int32_t>> c;
    for (uint32_t i = 0; i < lights.size(); ++i) {
      if (auto* m = std::get_if<MeshLight>(&lights[i]))
        for (int32_t s = 0; s < int32_t(m->triangles.size()); ++s) c.push_back({i, s});
      else
        c.push_back({i, -1});
    }
    return c;
  }
};

TEST(LightBvh, ProbabilitiesSumToOneAndMatchThePicks) {
  ManyLights scene;
  const auto choices = scene.choices();
  Pcg32 rng(23, 9);
  for (int q = 0; q < 200; ++q) {
    Vec3 p = random_point(rng, 12), n = random_unit(rng);
    double sum = 0;
    for (auto [i, s] : choices) sum += scene.sampler.probability(i, s, p, n);
    // A pick fails where a cluster could light p but none of its children can: the
    // probabilities then sum to less than one, by the share of failed picks.
    ASSERT_LE(sum, 1.0 + 1e-5) << "point " << q;
    ASSERT_GT(sum, 0.5) << "point " << q;
    int failed = 0;
    const int draws = 2000;
    for (int k = 0; k < draws; ++k) {
      LightPick pick;
      if (!scene.sampler.pick(p, n, rng.next_float(), pick)) {
        ++failed;
        continue;
      }
      ASSERT_NEAR(pick.prob, scene.sampler.probability(pick.light, pick.slot, p, n), 1e-6f * pick.prob);
    }
    const double lost = 1 - sum;
    EXPECT_NEAR(double(failed) / draws, lost, 5 * std::sqrt(std::max(lost * (1 - lost), 1e-4) / draws)) << "point " << q;
  }
  // The picks' frequencies at a few points against their probabilities.
  for (int q = 0; q < 4; ++q) {
    Vec3 p = random_point(rng, 12), n = random_unit(rng);
    // One cell per choice, and a last one for failed picks.
    std::vector<double> observed(choices.size() + 1, 0.0), expected(choices.size() + 1, 0.0);
    const int draws = 200000;
    for (int k = 0; k < draws; ++k) {
      LightPick pick;
      size_t cell = choices.size();
      if (scene.sampler.pick(p, n, rng.next_float(), pick))
        cell = size_t(std::find(choices.begin(), choices.end(), std::make_pair(pick.light, pick.slot)) - choices.begin());
      ASSERT_LT(cell, observed.size());
      observed[cell] += 1;
    }
    double sum = 0;
    for (size_t c = 0; c < choices.size(); ++c) {
      expected[c] = draws * double(scene.sampler.probability(choices[c].first, choices[c].second, p, n));
      sum += expected[c];
    }
    expected.back() = std::max(0.0, draws - sum);
    auto r = stats::chi2_test(observed, expected, stats::sidak(0.01, 4));
    EXPECT_TRUE(r.passed) << "point " << q << ": " << r.message;
  }
}

// Picking and then sampling the light, as next-event estimation does, gives directions whose
// density is the sum over the lights of probability times the light's own density: the density
// MIS weighs BRDF samples against (LightSampler::surface_pdf). With a mesh light's triangles as
// entries of the tree and, past the size limit, with the mesh as one entry.
void check_mis_density(size_t max_triangle_entries) {
  std::vector<Light> lights;
  Mesh mesh;
  mesh.geom.positions = {{-0.6f, -0.5f, 0.8f}, {0.7f, -0.4f, 1.0f}, {0.5f, 0.6f, 0.9f}, {-0.4f, 0.7f, 0.6f}, {0.0f, -1.0f, 0.7f}};
  mesh.geom.indices = {0, 1, 2, 0, 2, 3, 0, 4, 1};
  MeshLight ml;
  for (uint32_t t = 0; t < 3; ++t) {
    ml.triangles.push_back(t);
    ml.radiance.push_back(Rgb(1.0f + float(t)));
  }
  ml.two_sided = true;
  ml.finish(mesh);
  lights.push_back(ml);
  lights.push_back(AreaLight{Quad(Vec3(-1, -1, -1.2f), Vec3(1.5f, 0, 0), Vec3(0, 1.2f, 0.2f)), Rgb(2.0f), true});
  lights.push_back(AreaLight{Sphere{Vec3(1.2f, 0.3f, -0.2f), 0.4f}, Rgb(1.0f), false});
  lights.push_back(AreaLight{Disc(Vec3(-1.3f, 0.2f, 0.1f), Vec3(1, 0, 0), 0.5f), Rgb(3.0f), false});
  LightSampler sampler;
  sampler.build(lights, LightSelection::kBvh, max_triangle_entries);
  EXPECT_EQ(sampler.per_triangle(0), max_triangle_entries >= 3);
  const Vec3 ref(0.0f), ref_n = normalize(Vec3(0.2f, 0.1f, 1.0f));
  stats::SphereGridOptions o;
  o.samples = 400000;
  o.theta_bins = 41;
  o.phi_bins = 82;
  o.integration_steps = 10;
  auto r = stats::chi2_sphere(
      [&](Vec2 u, float u_pick) -> std::optional<Vec3> {
        LightPick pick;
        if (!sampler.pick(ref, ref_n, u_pick, pick)) return std::nullopt;
        auto s = sample_li(lights[pick.light], pick.slot, ref, u);
        if (!s) return std::nullopt;
        return s->wi;
      },
      [&](Vec3 w) {
        // Every emitter along w adds its density, hidden or not: sampling ignores occlusion.
        double pdf = 0;
        Ray ray{ref, w, kInfinity};
        for (uint32_t i = 0; i < lights.size(); ++i) {
          if (auto* m = std::get_if<MeshLight>(&lights[i])) {
            for (uint32_t t = 0; t < 3; ++t) {
              Vec3 a, b, c;
              mesh.vertices(t, a, b, c);
              float th;
              Vec2 uv;
              if (!intersect_triangle(ray.o, RayShear(w), kInfinity, a, b, c, th, uv)) continue;
              pdf += double(sampler.surface_pdf(lights, i, t, ref, ref_n, ray.at(th), mesh.surface(t, uv).ng));
            }
            (void)m;
          } else {
            auto& al = std::get<AreaLight>(lights[i]);
            pdf += double(sampler.probability(i, -1, ref, ref_n)) * double(al.pdf_li(ref, w));
          }
        }
        return pdf;
      },
      o);
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(LightBvh, SampledDirectionsFollowTheMisDensity) { check_mis_density(LightSampler::kMaxTriangleEntries); }
TEST(LightBvh, LargeMeshLightsAreOneEntry) { check_mis_density(2); }

// A small flat panel of one radiance (a quad lamp as two triangles) is one entry, sampled by
// area; a bent one, or one of two radiances, is picked triangle by triangle.
TEST(LightBvh, FlatPanelsAreOneEntry) {
  auto sampler_for = [](float bend, Rgb second) {
    Mesh mesh;
    mesh.geom.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, bend}, {0, 1, 0}};
    mesh.geom.indices = {0, 1, 2, 0, 2, 3};
    MeshLight ml;
    ml.triangles = {0, 1};
    ml.radiance = {Rgb(1.0f), second};
    ml.finish(mesh);
    std::vector<Light> lights{ml};
    LightSampler s;
    s.build(lights, LightSelection::kBvh);
    return s.per_triangle(0);
  };
  EXPECT_FALSE(sampler_for(0.0f, Rgb(1.0f)));
  EXPECT_TRUE(sampler_for(0.3f, Rgb(1.0f)));
  EXPECT_TRUE(sampler_for(0.0f, Rgb(2.0f)));
}

// With one light and nothing infinite, the tree is a single leaf: every pick is that light with
// probability 1, as with the power selection, so such scenes render the same either way.
TEST(LightBvh, ASingleLightIsPickedWithProbabilityOne) {
  std::vector<Light> lights{AreaLight{Quad(Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0)), Rgb(1.0f), false}};
  LightSampler sampler;
  sampler.build(lights, LightSelection::kBvh);
  for (Vec3 p : {Vec3(0.5f, 0.5f, 1.0f), Vec3(0.5f, 0.5f, -1.0f)}) {
    LightPick pick;
    ASSERT_TRUE(sampler.pick(p, Vec3(0, 0, 1), 0.3f, pick));
    EXPECT_EQ(pick.light, 0u);
    EXPECT_EQ(pick.prob, 1.0f);
    EXPECT_EQ(sampler.probability(0, -1, p, Vec3(0, 0, 1)), 1.0f);
  }
}

// Behind every one-sided emitter no light can arrive: the tree picks nothing there.
TEST(LightBvh, PointsNoLightReachesGetNoPick) {
  std::vector<Light> lights;
  for (int k = 0; k < 5; ++k)
    lights.push_back(AreaLight{Quad(Vec3(float(k), 0, 1), Vec3(0.5f, 0, 0), Vec3(0, 0.5f, 0)), Rgb(1.0f), false});
  LightSampler sampler;
  sampler.build(lights, LightSelection::kBvh);
  LightPick pick;
  EXPECT_FALSE(sampler.pick(Vec3(2, 0, 0), Vec3(0, 0, 1), 0.5f, pick));   // behind all of them
  EXPECT_TRUE(sampler.pick(Vec3(2, 0, 3), Vec3(0, 0, -1), 0.5f, pick));   // in front
  EXPECT_EQ(sampler.probability(0, -1, Vec3(2, 0, 0), Vec3(0, 0, 1)), 0.0f);
}

}  // namespace
}  // namespace tray
