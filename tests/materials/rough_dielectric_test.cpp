// Rough dielectric: chi-square fit of sampling from both sides (reflection, refraction, total
// internal reflection), pdf normalisation, generalised reciprocity, energy with the change of
// radiance undone, and the smooth limit.
#include "materials/brdf_test_util.h"

namespace tray {
namespace {

using brdf_test::direction;

const float kAlphas[] = {0.1f, 0.3f, 0.7f};
const double kAngles[] = {10, 45, 80, 135, 170};  // the last two inside (135 is beyond the critical angle)
constexpr int kRuns = 3 * 5 + 1;

// The index on the far side of the surface over that on wo's side.
float etap(Vec3 wo, float eta) { return wo.z > 0 ? eta : 1 / eta; }

TEST(ChiSquare, RoughDielectric) {
  for (float a : kAlphas)
    for (double theta : kAngles)
      brdf_test::expect_chi2(RoughDielectric{1.5f, {a, a}}, direction(theta, 30), stats::sidak(0.01, kRuns),
                             "alpha " + std::to_string(a) + ", theta " + std::to_string(theta), 150000);
  brdf_test::expect_chi2(RoughDielectric{1.33f, {0.1f, 0.4f}}, direction(60, 30), stats::sidak(0.01, kRuns),
                         "anisotropic");
}

// One lobe alone (as a layered model samples its coating): samples of that lobe only, with the
// density pdf(wo, wi, only) and the values of eval.
struct OneLobe {
  RoughDielectric b;
  Lobes only;
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const { return b.sample(wo, uc, u, only); }
  float pdf(Vec3 wo, Vec3 wi) const { return b.pdf(wo, wi, only); }
  Rgb eval(Vec3 wo, Vec3 wi) const { return b.eval(wo, wi); }
};

TEST(ChiSquare, RoughDielectricOneLobe) {
  for (Lobes only : {Lobes::kReflection, Lobes::kTransmission})
    for (double theta : {20.0, 70.0, 160.0}) {
      const OneLobe one{RoughDielectric{1.5f, {0.3f, 0.3f}}, only};
      const std::string what = std::string(only == Lobes::kReflection ? "reflection" : "transmission") + ", theta " + std::to_string(theta);
      brdf_test::expect_chi2(one, direction(theta, 30), stats::sidak(0.01, 6), what, 150000);
      brdf_test::expect_sample_matches_eval(one, direction(theta, 30));
      Pcg32 rng(3, 5);
      for (int i = 0; i < 2000; ++i) {
        const Vec3 wo = direction(theta, 30);
        auto s = one.sample(wo, rng.next_float(), Vec2(rng.next_float(), rng.next_float()));
        if (s) {
          EXPECT_EQ(bool(s->flags & kLobeReflection), only == Lobes::kReflection) << what;
        }
      }
    }
}

TEST(RoughDielectric, PdfIntegratesToTheSuccessFraction) {
  for (float a : kAlphas)
    for (double theta : kAngles) {
      RoughDielectric b{1.5f, {a, a}};
      Vec3 wo = direction(theta, 50);
      double integral = brdf_test::integrate_sphere([&](Vec3 wi) { return b.pdf(wo, wi); }, 400);
      double success = brdf_test::success_fraction(b, wo, 100000);
      EXPECT_LE(integral, 1.0 + 1e-2);
      EXPECT_NEAR(integral, success, 1e-2) << a << " " << theta;
    }
}

// f(wo, wi) / eta_o^2 = f(wi, wo) / eta_i^2.
TEST(RoughDielectric, GeneralisedReciprocity) {
  const float eta = 1.5f;
  RoughDielectric b{eta, {0.3f, 0.3f}};
  Pcg32 rng(31, 37);
  int transmitted = 0;
  for (int i = 0; i < 2000; ++i) {
    Vec3 wo = direction(179 * rng.next_float(), 360 * rng.next_float());
    Vec3 wi = direction(179 * rng.next_float(), 360 * rng.next_float());
    float eo = wo.z > 0 ? 1 : eta, ei = wi.z > 0 ? 1 : eta;
    float a = b.eval(wo, wi).r / (eo * eo), c = b.eval(wi, wo).r / (ei * ei);
    EXPECT_NEAR(a, c, 2e-4f * std::max(1.0f, a)) << i;
    transmitted += wo.z * wi.z < 0 && a > 0;
  }
  EXPECT_GT(transmitted, 100);
}

TEST(RoughDielectric, SampleMatchesEval) {
  for (double theta : {30.0, 150.0}) brdf_test::expect_sample_matches_eval(RoughDielectric{1.5f, {0.3f, 0.3f}}, direction(theta, 5));
}

// The flux that arrives along wo is reflected or transmitted, less what the single-scattering
// microfacet model loses: the albedo with the radiance change undone is at most 1, and close to
// 1 for a narrow lobe. Quadrature and sampling agree.
TEST(RoughDielectric, EnergyAtMostOne) {
  const float eta = 1.5f;
  for (float a : {0.05f, 0.3f, 0.7f})
    for (double theta : {0.0, 45.0, 80.0, 135.0, 170.0}) {
      RoughDielectric b{eta, {a, a}};
      Vec3 wo = direction(theta, 0);
      float s = sqr(etap(wo, eta));
      double q = brdf_test::integrate_sphere(
          [&](Vec3 wi) { return b.eval(wo, wi).r * std::fabs(wi.z) * (wi.z * wo.z < 0 ? s : 1.0f); }, 500);
      auto mc = brdf_test::albedo_mc(b, wo, [&] { return double(s); }, 0, 100000);
      EXPECT_LE(mc.mean, 1.0 + 5 * mc.std_error) << a << " " << theta;
      if (a >= 0.3f) {
        EXPECT_LE(q, 1.0 + 3e-3) << a << " " << theta;
        EXPECT_NEAR(mc.mean, q, 5 * mc.std_error + 5e-3) << a << " " << theta;
      }
      if (a == 0.05f && theta != 80.0) {
        EXPECT_GT(mc.mean, 0.97) << theta;
      }
    }
}

TEST(RoughDielectric, SmoothLimitIsTheDielectric) {
  RoughDielectric b{1.5f, {0, 0}};
  Dielectric d{1.5f};
  EXPECT_TRUE(is_delta(Brdf(b)));
  for (double theta : {20.0, 150.0})
    for (float uc : {0.01f, 0.5f, 0.99f}) {
      Vec3 wo = direction(theta, 10);
      auto s = b.sample(wo, uc, Vec2(0.5f, 0.5f)), t = d.sample(wo, uc, Vec2(0.5f, 0.5f));
      ASSERT_TRUE(s && t);
      EXPECT_EQ(s->wi, t->wi);
      EXPECT_EQ(s->f, t->f);
      EXPECT_EQ(s->pdf, t->pdf);
      EXPECT_EQ(s->flags, t->flags);
    }
  EXPECT_TRUE(b.eval(direction(20, 0), direction(160, 0)).is_black());
}

}  // namespace
}  // namespace tray
