// The Henyey-Greenstein phase function against its density, and a medium's transmittance.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "media/measured_media.h"
#include "media/medium.h"
#include "stats/chi2.h"

namespace tray {
namespace {

// Sampled directions follow eval's density (which also integrates to one), for backward,
// isotropic and forward scattering, from two directions.
TEST(HenyeyGreenstein, SamplesFollowTheirDensity) {
  const float gs[] = {-0.7f, 0.0f, 0.3f, 0.8f};
  const Vec3 wos[] = {Vec3(0, 0, 1), normalize(Vec3(0.3f, -0.8f, 0.2f))};
  stats::SphereGridOptions o;
  o.significance = stats::sidak(0.01, 8);
  o.samples = 400000;
  for (float g : gs)
    for (Vec3 wo : wos) {
      HenyeyGreenstein hg{g};
      auto r = stats::chi2_sphere([&](Vec2 u, float) { return std::optional<Vec3>(hg.sample(wo, u)); },
                                  [&](Vec3 wi) { return double(hg.eval(wo, wi)); }, o);
      EXPECT_TRUE(r.passed) << "g = " << g << ": " << r.message;
    }
}

// g > 0 scatters forward: along the path's direction, which is -wo.
TEST(HenyeyGreenstein, PositiveAsymmetryScattersForward) {
  const Vec3 wo(0, 0, 1);
  HenyeyGreenstein hg{0.6f};
  EXPECT_GT(hg.eval(wo, Vec3(0, 0, -1)), 10 * hg.eval(wo, Vec3(0, 0, 1)));
  double mean_cos = 0;
  Pcg32 rng(3, 5);
  const int n = 200000;
  for (int i = 0; i < n; ++i) mean_cos += dot(-wo, hg.sample(wo, {rng.next_float(), rng.next_float()}));
  // The mean cosine of the scattering angle is g; its standard deviation is below 1.
  EXPECT_NEAR(mean_cos / n, 0.6, 5 / std::sqrt(double(n)));
  // Isotropic: 1 / (4 pi) everywhere.
  EXPECT_NEAR(HenyeyGreenstein{0}.eval(wo, normalize(Vec3(1, 2, 3))), 1 / (4 * kPi), 1e-7);
}

TEST(Medium, TransmittanceIsBeerLambertPerChannel) {
  Medium m;
  m.sigma_a = Rgb(0.1f, 0.0f, 1.0f);
  m.sigma_s = Rgb(0.2f, 0.0f, 0.0f);
  Rgb t = m.transmittance(2);
  EXPECT_FLOAT_EQ(t.r, std::exp(-0.6f));
  EXPECT_FLOAT_EQ(t.g, 1.0f);
  EXPECT_FLOAT_EQ(t.b, std::exp(-2.0f));
  // A channel that does not attenuate transmits everything even to infinity, without NaN.
  Rgb inf = m.transmittance(kInfinity);
  EXPECT_EQ(inf.r, 0.0f);
  EXPECT_EQ(inf.g, 1.0f);
  EXPECT_EQ(inf.b, 0.0f);
}

// The closed form of the emission along a ray against a midpoint sum of e^(-sigma_t t) sigma_a Le.
TEST(Medium, EmittedIsTheIntegralOfTheEmission) {
  Medium m;
  m.sigma_a = Rgb(0.5f, 0.0f, 2.0f);
  m.sigma_s = Rgb(0.25f, 1.0f, 0.0f);
  m.emission = Rgb(2.0f, 5.0f, 0.5f);
  for (float d : {0.1f, 1.0f, 4.0f}) {
    const Rgb e = m.emitted(d);
    const Rgb st = m.sigma_t();
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      const int n = 100000;
      for (int i = 0; i < n; ++i) sum += std::exp(-st[c] * (i + 0.5) * d / n) * m.sigma_a[c] * m.emission[c] * d / n;
      EXPECT_NEAR(e[c], sum, 1e-5 * (1 + sum)) << "d = " << d << ", channel " << c;
    }
  }
  EXPECT_FLOAT_EQ(m.emitted(kInfinity).r, 0.5f * 2.0f / 0.75f);
  EXPECT_EQ(m.emitted(kInfinity).g, 0.0f);  // no absorption: no emission
}

// A grid's samples sit at voxel centres; between them values are trilinear, and beyond the
// outermost centres they fall toward zero at the faces (samples outside the grid are 0).
TEST(VoxelGrid, InterpolatesTrilinearlyBetweenVoxelCentres) {
  VoxelGrid g;
  g.nx = 2, g.ny = 1, g.nz = 2;
  g.data = {1.0f, 3.0f, 5.0f, 7.0f};  // (x, z): (0,0) (1,0) (0,1) (1,1)
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.25f, 0.5f, 0.25f)).r, 1.0f);
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.75f, 0.5f, 0.75f)).r, 7.0f);
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.5f, 0.5f, 0.25f)).r, 2.0f);
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.5f, 0.5f, 0.5f)).r, 4.0f);
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.4f, 0.5f, 0.6f)).r, 0.3f * (0.7f * 1 + 0.3f * 3) + 0.7f * (0.7f * 5 + 0.3f * 7));
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.0f, 0.5f, 0.25f)).r, 0.5f);   // half way to the zero beyond x = 0
  EXPECT_FLOAT_EQ(g.lookup(Vec3(0.75f, 0.25f, 0.75f)).r, 5.25f);  // y: one voxel, zero beyond both faces
  EXPECT_EQ(g.lookup(Vec3(-1.0f, 0.5f, 0.5f)).r, 0.0f);
  EXPECT_EQ(g.lookup(Vec3(0.5f, 0.5f, 2.0f)).r, 0.0f);
  EXPECT_EQ(g.max().r, 7.0f);
  // Three channels: colours, interpolated channel by channel.
  VoxelGrid c = VoxelGrid::zeros(2, 1, 1, 3);
  c.set(0, Rgb(1, 2, 3));
  c.set(1, Rgb(3, 2, 0));
  const Rgb mid = c.lookup(Vec3(0.5f, 0.5f, 0.5f));
  EXPECT_FLOAT_EQ(mid.r, 2.0f);
  EXPECT_FLOAT_EQ(mid.b, 1.5f);
  EXPECT_EQ(c.max(), Rgb(3, 2, 3));
  EXPECT_EQ(c.sample(1, 0, 0).g, 2.0f);
}

// A grid medium's coefficients are its constants times the grids at the point's place in the
// box, its majorant the constants times the grids' maxima, and a ray's part in the box is
// found in any direction, also along the box's faces' planes.
TEST(Medium, GridScalesTheCoefficientsInsideItsBox) {
  auto density = std::make_shared<VoxelGrid>();
  density->nx = density->ny = density->nz = 1;
  density->data = {2.0f};
  auto grid = std::make_shared<MediumGrid>();
  grid->a = grid->s = density;
  grid->to_unit = Transform::scale(Vec3(0.5f)) * Transform::translate(Vec3(1, 1, 1));  // the box [-1, 1]^3
  Medium m;
  m.sigma_a = Rgb(0.1f, 0.2f, 0.3f);
  m.sigma_s = Rgb(1.0f, 0.0f, 0.5f);
  m.grid = grid;
  m.prepare();
  EXPECT_FALSE(m.homogeneous());
  EXPECT_FLOAT_EQ(m.majorant.r, 2.2f);
  EXPECT_FLOAT_EQ(m.majorant.g, 0.4f);
  EXPECT_FLOAT_EQ(m.majorant.b, 1.6f);
  const MediumPoint centre = m.at(Vec3(0.0f));
  EXPECT_FLOAT_EQ(centre.sigma_a.b, 0.6f);
  EXPECT_FLOAT_EQ(centre.sigma_s.r, 2.0f);
  EXPECT_EQ(m.at(Vec3(0, 3, 0)).sigma_s.r, 0.0f);
  float t0, t1;
  ASSERT_TRUE(m.clip(Vec3(0, 0, -5), Vec3(0, 0, 1), kInfinity, t0, t1));
  EXPECT_FLOAT_EQ(t0, 4.0f);
  EXPECT_FLOAT_EQ(t1, 6.0f);
  ASSERT_TRUE(m.clip(Vec3(0, 0, 0), Vec3(0, -1, 0), 0.5f, t0, t1));  // from inside, ending inside
  EXPECT_EQ(t0, 0.0f);
  EXPECT_EQ(t1, 0.5f);
  EXPECT_FALSE(m.clip(Vec3(0, 2, -5), Vec3(0, 0, 1), kInfinity, t0, t1));  // parallel, above the box
  EXPECT_FALSE(m.clip(Vec3(0, 0, -5), Vec3(0, 0, 1), 3.0f, t0, t1));     // ends before it
  EXPECT_FALSE(m.clip(Vec3(0, 0, 5), Vec3(0, 0, 1), kInfinity, t0, t1));  // moving away
}

// The majorant grid bounds sigma_t everywhere in each cell, is zero in cells whose samples are
// all zero, and the walk along a ray visits the cells it crosses in order, end to end, each
// with that cell's majorant: at points of every segment sigma_t stays below it.
TEST(Medium, MajorantWalkBoundsSigmaTAlongAnyRay) {
  Pcg32 rng(7, 1);
  auto density = std::make_shared<VoxelGrid>();
  density->nx = 40, density->ny = 24, density->nz = 3;
  for (int i = 0; i < density->nx * density->ny * density->nz; ++i) {
    const int x = i % density->nx;
    density->data.push_back(x < 20 ? 0.0f : 5 * rng.next_float());  // empty in the lower half of x
  }
  auto grid = std::make_shared<MediumGrid>();
  grid->a = grid->s = density;
  grid->to_unit = Transform::scale(Vec3(0.25f, 0.5f, 1.0f)) * Transform::translate(Vec3(2, 1, 0));  // [-2, 2] x [-1, 1] x [0, 1]
  Medium m;
  m.sigma_a = Rgb(0.5f, 1.0f, 0.1f);
  m.sigma_s = Rgb(1.0f, 0.2f, 3.0f);
  m.grid = grid;
  m.prepare();
  ASSERT_EQ(m.majorants->n[0], 16);  // 16 cells an axis, two a voxel for smaller grids
  ASSERT_EQ(m.majorants->n[1], 16);
  ASSERT_EQ(m.majorants->n[2], 6);
  EXPECT_TRUE(m.majorants->cell(3, 5, 1).is_black());  // only zeros in reach
  EXPECT_GT(m.majorants->cell(12, 5, 1).max(), 0.0f);
  int segments = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 o(6 * rng.next_float() - 3, 3 * rng.next_float() - 1.5f, 2 * rng.next_float() - 0.5f);
    Vec3 d = normalize(Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f));
    if (k % 10 == 0) d = Vec3(k % 20 ? 1.0f : -1.0f, 0, 0);  // along an axis
    float t0, t1;
    const bool hit = m.clip(o, d, kInfinity, t0, t1);
    MajorantWalk walk = m.walk(o, d, kInfinity);
    MajorantSegment seg;
    float t = t0;
    while (walk.next(seg)) {
      ASSERT_TRUE(hit);
      EXPECT_NEAR(seg.t0, t, 1e-5f);
      EXPECT_GE(seg.t1, seg.t0);
      for (int j = 0; j < 4; ++j) {
        const float u = (j + 0.5f) / 4;
        const MediumPoint mp = m.at(o + d * (seg.t0 + u * (seg.t1 - seg.t0)));
        const Rgb st = mp.sigma_a + mp.sigma_s;
        for (int c = 0; c < 3; ++c) EXPECT_LE(st[c], seg.majorant[c] * (1 + 1e-5f)) << "ray " << k;
      }
      t = seg.t1;
      ++segments;
    }
    if (hit) {
      EXPECT_NEAR(t, t1, 1e-4f) << "ray " << k;
    }
  }
  EXPECT_GT(segments, 400);
}

// The albedo found for a diffuse reflectance gives that reflectance in the dipole's closed
// form (Jensen et al. 2001), and rises with it.
TEST(MeasuredMedia, AlbedoForDiffuseReflectanceInvertsTheDipole) {
  for (float eta : {1.0f, 1.33f, 1.5f}) {
    const double fdr = -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta, A = (1 + fdr) / (1 - fdr);
    float previous = -1;
    for (float rd : {0.0f, 0.05f, 0.2f, 0.5f, 0.8f}) {
      const double a = albedo_for_diffuse_reflectance(rd, eta), s = std::sqrt(3 * (1 - a));
      EXPECT_NEAR(0.5 * a * (1 + std::exp(-4.0 / 3.0 * A * s)) * std::exp(-s), rd, 1e-5) << "eta " << eta;
      EXPECT_GT(a, previous);
      previous = float(a);
    }
  }
  ASSERT_TRUE(measured_medium("Skin1").has_value());
  EXPECT_FLOAT_EQ(measured_medium("Skin1")->sigma_a.b, 0.48f);
  EXPECT_FALSE(measured_medium("skin1").has_value());
}

// Half-voxel cells keep the majorant tight next to a dense voxel: beyond the centre of an empty
// voxel, where the interpolation reads only it and the zeros outside, the majorant is zero.
TEST(Medium, MajorantIsZeroBeyondAnEmptyVoxelNextToADenseOne) {
  auto density = std::make_shared<VoxelGrid>();
  density->nx = 2, density->ny = density->nz = 1;
  density->data = {1e20f, 0.0f};
  auto grid = std::make_shared<MediumGrid>();
  grid->a = grid->s = density;
  Medium m;
  m.sigma_s = Rgb(1.0f);
  m.grid = grid;
  m.prepare();
  ASSERT_EQ(m.majorants->n[0], 4);
  EXPECT_EQ(m.majorants->cell(2, 0, 0).r, 1e20f);
  EXPECT_EQ(m.majorants->cell(3, 0, 0).r, 0.0f);
}

TEST(MediumInterface, OnlyTransitionsChangeTheMedium) {
  const Vec3 n(0, 0, 1);
  MediumInterface none;
  EXPECT_FALSE(none.transition());
  EXPECT_EQ(none.medium_toward(Vec3(0, 0, 1), n, 3), 3);
  MediumInterface glass{2, -1};
  EXPECT_TRUE(glass.transition());
  EXPECT_EQ(glass.medium_toward(Vec3(0, 0, -1), n, -1), 2);  // into the inside, against the normal
  EXPECT_EQ(glass.medium_toward(Vec3(0.5f, 0, 1), n, 2), -1);
}

}  // namespace
}  // namespace tray
