// The Henyey-Greenstein phase function against its density, and a medium's transmittance.
#include <gtest/gtest.h>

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
  Medium m{Rgb(0.1f, 0.0f, 1.0f), Rgb(0.2f, 0.0f, 0.0f), {}};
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
  Medium m{Rgb(0.5f, 0.0f, 2.0f), Rgb(0.25f, 1.0f, 0.0f), {}, Rgb(2.0f, 5.0f, 0.5f)};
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
