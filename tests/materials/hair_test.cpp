// Hair (Chiang et al. 2016): a lossless fibre reflects all the light it receives, whatever its
// roughness and wherever the light enters it; sampling is exact for such a fibre (every
// weight is 1) and follows pdf() for any; sampled and evaluated albedos agree with absorption;
// the reflection lobe lies at the mirror image of wo about the shading normal.
#include "materials/hair.h"

#include "materials/brdf_test_util.h"

namespace tray {
namespace {

using brdf_test::direction;

// Directions wo of various longitudinal angles (x along the fibre) and offsets h.
const Vec3 kViews[] = {direction(90, 90), direction(60, 70), direction(80, 150), direction(30, 20), direction(120, 100)};

TEST(Hair, LosslessFibreReflectsEverything) {
  for (float beta_m : {0.2f, 0.5f, 0.9f})
    for (float beta_n : {0.2f, 0.5f, 0.9f}) {
      const Hair hair(Rgb(0.0f), 1.55f, beta_m, beta_n, 2.0f);
      for (Vec3 wo : kViews) {
        const double a = brdf_test::integrate_sphere([&](Vec3 wi) { return hair.eval(wo, wi).g * std::fabs(wi.z); }, 300);
        EXPECT_NEAR(a, 1.0, 5e-4) << "beta_m " << beta_m << ", beta_n " << beta_n << ", wo " << wo.x << " " << wo.y << " " << wo.z;
      }
    }
}

TEST(Hair, PdfIntegratesToOne) {
  const Hair hair(Rgb(0.3f, 0.8f, 2.0f), 1.55f, 0.3f, 0.4f, 2.0f);
  for (Vec3 wo : kViews) {
    const double integral = brdf_test::integrate_sphere([&](Vec3 wi) { return hair.pdf(wo, wi); }, 500);
    EXPECT_NEAR(integral, 1.0, 2e-3);
  }
}

TEST(Hair, LosslessSamplesWeighOne) {
  Pcg32 rng(7, 3);
  for (float beta : {0.1f, 0.3f, 0.8f}) {
    const Hair hair(Rgb(0.0f), 1.55f, beta, beta, 2.0f);
    for (int i = 0; i < 20000; ++i) {
      const Vec3 wo = direction(180 * rng.next_float(), 360 * rng.next_float());
      auto s = hair.sample(wo, rng.next_float(), Vec2(rng.next_float(), rng.next_float()));
      ASSERT_TRUE(s) << "beta " << beta;
      const double w = s->f.g * std::fabs(s->wi.z) / s->pdf;
      EXPECT_NEAR(w, 1.0, 1e-3) << "beta " << beta << ", wo " << wo.x << " " << wo.y << " " << wo.z;
      EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
    }
  }
}

TEST(ChiSquare, Hair) {
  constexpr int runs = 2 * 2 * 2;
  for (float beta_m : {0.3f, 0.7f})
    for (float beta_n : {0.3f, 0.7f})
      for (Vec3 wo : {kViews[1], kViews[3]})
        brdf_test::expect_chi2(Hair(Rgb(0.2f, 0.6f, 1.5f), 1.55f, beta_m, beta_n, 2.0f), wo, stats::sidak(0.01, runs),
                               "beta_m " + std::to_string(beta_m) + ", beta_n " + std::to_string(beta_n), 150000);
}

TEST(Hair, SampleReturnsEvalAndPdf) {
  const Hair hair(Rgb(0.2f, 0.6f, 1.5f), 1.55f, 0.25f, 0.3f, 2.0f);
  for (Vec3 wo : kViews) brdf_test::expect_sample_matches_eval(hair, wo);
}

// With absorption, sample()'s estimate of the albedo agrees with eval()'s by quadrature, in
// each channel (absorption differs by channel, and so do the lobes' weights).
TEST(Hair, SampledAlbedoMatchesEval) {
  const Hair hair(Rgb(0.1f, 0.5f, 2.0f), 1.55f, 0.4f, 0.4f, 3.0f);
  for (Vec3 wo : {kViews[0], kViews[2], kViews[4]})
    for (int c = 0; c < 3; ++c) {
      const auto mc = brdf_test::albedo_mc(hair, wo, c, 100000);
      const double q = brdf_test::albedo_quadrature(hair, wo, c, 500);
      EXPECT_NEAR(mc.mean, q, 5 * mc.std_error + 2e-3) << "channel " << c;
      EXPECT_LT(q, 1.0);
    }
}

// A glossy fibre without scales' tilt, dark enough that only R is left: its value peaks at wo's
// mirror image about the shading normal, (-x, -y, z), which fixes the side of h.
TEST(Hair, ReflectionPeaksAtTheMirrorDirection) {
  const Hair hair(Rgb(20.0f), 1.55f, 0.1f, 0.1f, 0.0f);
  for (Vec3 wo : {direction(70, 60), direction(50, 120), direction(85, 30)}) {
    const Vec3 mirror(-wo.x, -wo.y, wo.z);
    const float peak = hair.eval(wo, mirror).g * std::fabs(mirror.z);
    // The mirror about the normal turned 20 degrees either way around the fibre.
    for (float turn : {-20.0f, 20.0f}) {
      const float c = std::cos(radians(turn)), s = std::sin(radians(turn));
      const Vec3 other(mirror.x, c * mirror.y - s * mirror.z, s * mirror.y + c * mirror.z);
      EXPECT_GT(peak, 3 * hair.eval(wo, other).g * std::fabs(other.z)) << "turn " << turn;
    }
    // The other side of h would put the lobe at (-x, y, z).
    const Vec3 wrong(-wo.x, wo.y, wo.z);
    EXPECT_GT(peak, 3 * hair.eval(wo, wrong).g * std::fabs(wrong.z));
  }
}

TEST(Hair, OffsetAcrossTheFibreFollowsTheNormal) {
  const Hair hair;
  EXPECT_NEAR(hair.geometry(Vec3(0, 0, 1)).h, 0.0f, 1e-6f);
  EXPECT_NEAR(hair.geometry(normalize(Vec3(0.3f, -1, 1))).h, std::sqrt(0.5f), 1e-5f);
  EXPECT_NEAR(hair.geometry(normalize(Vec3(0, 1, 1e-3f))).h, -1.0f, 1e-5f);
}

// Chiang et al.'s colour mapping: a fibre of the colour c has the absorption of eq. 9, which a
// darker colour raises; melanin's absorption is largest in blue.
TEST(Hair, ColourAndMelaninGiveAbsorption) {
  const float beta_n = 0.3f, d = 5.969f - 0.215f * beta_n + 2.532f * beta_n * beta_n - 10.73f * std::pow(beta_n, 3.0f) +
                                 5.574f * std::pow(beta_n, 4.0f) + 0.245f * std::pow(beta_n, 5.0f);
  const Rgb s = Hair::sigma_a_from_colour(Rgb(0.8f, 0.4f, 0.1f), beta_n);
  EXPECT_NEAR(std::exp(-std::sqrt(s.r) * d), 0.8f, 1e-5f);
  EXPECT_NEAR(std::exp(-std::sqrt(s.b) * d), 0.1f, 1e-5f);
  EXPECT_LT(s.r, s.g);
  EXPECT_EQ(Hair::sigma_a_from_colour(Rgb(1.0f), beta_n), Rgb(0.0f));
  const Rgb m = Hair::sigma_a_from_melanin(1.3f, 0.0f);
  EXPECT_LT(m.r, m.g);
  EXPECT_LT(m.g, m.b);
  // Absorption darkens the fibre; the lossless one keeps everything.
  EXPECT_NEAR(Hair(Rgb(0.0f)).albedo_estimate().g, 1.0f, 1e-5f);
  EXPECT_LT(Hair(m).albedo_estimate().b, Hair(m).albedo_estimate().r);
}

// Directions along the fibre and grazing its surface, and the parameters' extremes (what a
// scene file may give), keep every value finite.
TEST(Hair, DegenerateDirectionsAndExtremesStayFinite) {
  const Vec3 along(1, 0, 0), grazing = normalize(Vec3(0, 1, 1e-7f));
  Pcg32 rng(1, 1);
  for (const Hair& hair : {Hair(Rgb(0.5f), 1.55f, 0.05f, 0.05f, 2.0f), Hair(Rgb(1e30f), 10.0f, 1e-30f, 1e-30f, 90.0f),
                           Hair(Rgb(0.0f), 1e-3f, 1.0f, 1.0f, -90.0f), Hair(Rgb(0.0f), 1.0f, 1e-3f, 1.0f, 0.0f)})
    for (Vec3 wo : {along, -along, grazing, Vec3(0, 0, -1), direction(40, 75)})
      for (int i = 0; i < 1000; ++i) {
        const Vec3 wi = direction(180 * rng.next_float(), 360 * rng.next_float());
        EXPECT_TRUE(hair.eval(wo, wi).is_finite());
        EXPECT_TRUE(std::isfinite(hair.pdf(wo, wi)));
        auto s = hair.sample(wo, rng.next_float(), Vec2(rng.next_float(), rng.next_float()));
        if (!s) continue;
        EXPECT_TRUE(s->f.is_finite());
        EXPECT_TRUE(std::isfinite(s->pdf) && s->pdf > 0);
        EXPECT_TRUE(is_finite(s->wi));
      }
}

}  // namespace
}  // namespace tray
