// Smooth dielectric: Fresnel at normal incidence, Snell's law, total internal reflection, the
// choice of lobe with probability F, the change of radiance on refraction, energy (R + T = 1)
// and the thin sheet.
#include "materials/brdf_test_util.h"

namespace tray {
namespace {

using brdf_test::direction;

// sin(theta_t) for a refracted direction.
float sin_theta(Vec3 w) { return std::sqrt(w.x * w.x + w.y * w.y); }

TEST(Dielectric, FresnelAtNormalIncidence) {
  for (float eta : {1.33f, 1.5f, 2.4f, 0.7f}) {
    float r0 = sqr((eta - 1) / (eta + 1));
    EXPECT_NEAR(fresnel_dielectric(1, eta), r0, 1e-6f) << eta;
    EXPECT_NEAR(fresnel_dielectric(-1, eta), r0, 1e-6f) << eta;  // the same from inside
  }
  EXPECT_NEAR(fresnel_dielectric(1, 1.5f), 0.04f, 1e-6f);
  EXPECT_FLOAT_EQ(fresnel_dielectric(0, 1.5f), 1.0f);  // grazing
  EXPECT_FLOAT_EQ(fresnel_dielectric(0.5f, 1.0f), 0.0f);
}

// Brewster's angle tan(theta_B) = eta: the p-polarised reflectance vanishes, leaving half of
// the s-polarised one.
TEST(Dielectric, FresnelAtBrewstersAngle) {
  float eta = 1.5f, tb = std::atan(eta), ci = std::cos(tb);
  float ct = std::sqrt(1 - sqr(std::sin(tb) / eta));
  float rs = (ci - eta * ct) / (ci + eta * ct);
  EXPECT_NEAR(fresnel_dielectric(ci, eta), 0.5f * rs * rs, 1e-6f);
}

TEST(Dielectric, RefractsBySnellsLaw) {
  const float eta = 1.5f;
  Dielectric d{eta};
  for (double theta : {0.0, 20.0, 60.0, 89.0}) {
    Vec3 wo = direction(theta, 75);
    auto s = d.sample(wo, 0.9999f, Vec2(0.5f, 0.5f));  // uc above F: refraction
    ASSERT_TRUE(s);
    EXPECT_EQ(s->flags, kLobeTransmission | kLobeDelta);
    EXPECT_LT(s->wi.z, 0);
    EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
    EXPECT_NEAR(sin_theta(s->wi) * eta, sin_theta(wo), 1e-5f) << theta;
    // In the plane of incidence, on the far side of the normal.
    EXPECT_NEAR(cross(wo, s->wi).z, 0.0f, 1e-5f);
    EXPECT_LE(s->wi.x * wo.x + s->wi.y * wo.y, 1e-6f);
    // And back out: the refraction of the refracted direction is the original one.
    auto back = refract(s->wi, Vec3(0, 0, 1), eta);
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->x, wo.x, 1e-5f);
    EXPECT_NEAR(back->z, wo.z, 1e-5f);
  }
}

TEST(Dielectric, ReflectsExactly) {
  Dielectric d{1.5f};
  Vec3 wo = direction(50, 10);
  auto s = d.sample(wo, 0.0f, Vec2(0.5f, 0.5f));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->flags, kLobeReflection | kLobeDelta);
  EXPECT_FLOAT_EQ(s->wi.x, -wo.x);
  EXPECT_FLOAT_EQ(s->wi.y, -wo.y);
  EXPECT_FLOAT_EQ(s->wi.z, wo.z);
}

TEST(Dielectric, TotalInternalReflectionBeyondTheCriticalAngle) {
  const float eta = 1.5f;
  Dielectric d{eta};
  double critical = std::asin(1 / eta) * 180 / M_PI;  // 41.8 degrees
  for (double theta : {critical + 0.5, 60.0, 89.0}) {
    Vec3 wo = direction(180 - theta, 30);  // inside
    EXPECT_FLOAT_EQ(fresnel_dielectric(wo.z, eta), 1.0f);
    for (float uc : {0.0f, 0.5f, 0.9999f}) {
      auto s = d.sample(wo, uc, Vec2(0.5f, 0.5f));
      ASSERT_TRUE(s);
      EXPECT_EQ(s->flags, kLobeReflection | kLobeDelta);
      EXPECT_FLOAT_EQ(s->pdf, 1.0f);
      EXPECT_NEAR(s->f.r * std::fabs(s->wi.z) / s->pdf, 1.0f, 1e-6f);
    }
  }
  // Just inside the critical angle light still gets out.
  Vec3 wo = direction(180 - (critical - 1), 30);
  EXPECT_LT(fresnel_dielectric(wo.z, eta), 1.0f);
  auto s = d.sample(wo, 0.9999f, Vec2(0.5f, 0.5f));
  ASSERT_TRUE(s);
  EXPECT_GT(s->wi.z, 0);
  EXPECT_NEAR(sin_theta(s->wi), sin_theta(wo) * eta, 1e-4f);
}

// Reflection is chosen with probability F; the weights are 1 for reflection and 1/eta'^2 for
// refraction, so R + T, with the radiance change undone, is 1.
TEST(Dielectric, EnergyIsConserved) {
  const float eta = 1.5f;
  Dielectric d{eta};
  for (double theta : {0.0, 30.0, 70.0, 89.0, 100.0, 135.0, 170.0, 180.0}) {
    Vec3 wo = direction(theta, 45);
    float f = fresnel_dielectric(wo.z, eta);
    float etap = wo.z > 0 ? eta : 1 / eta;
    auto r = d.sample(wo, 0.0f, Vec2(0.5f, 0.5f));
    ASSERT_TRUE(r);
    EXPECT_FLOAT_EQ(r->pdf, f);
    float wr = r->f.r * std::fabs(r->wi.z) / r->pdf;
    EXPECT_NEAR(wr, 1.0f, 1e-5f);
    if (f == 1.0f) continue;
    auto t = d.sample(wo, 0.9999f, Vec2(0.5f, 0.5f));
    ASSERT_TRUE(t);
    EXPECT_FLOAT_EQ(t->pdf, 1 - f);
    float wt = t->f.r * std::fabs(t->wi.z) / t->pdf;
    EXPECT_NEAR(wt, 1 / (etap * etap), 1e-5f) << theta;  // radiance scaling
    EXPECT_NEAR(r->pdf * wr + t->pdf * wt * etap * etap, 1.0f, 1e-5f) << theta;
    // Monte Carlo over uc: the mean weight with the radiance change undone is 1, with no variance.
    auto mc = brdf_test::albedo_mc(d, wo, [&] { return double(etap * etap); }, 0, 20000);
    EXPECT_NEAR(mc.mean, 1.0, 1e-4) << theta;
  }
}

// Entering glass from outside, radiance is divided by eta^2; leaving it, multiplied.
TEST(Dielectric, RadianceScalingOnRefraction) {
  Dielectric d{1.5f};
  auto in = d.sample(direction(0, 0), 0.9999f, Vec2(0.5f, 0.5f));
  auto out = d.sample(direction(180, 0), 0.9999f, Vec2(0.5f, 0.5f));
  ASSERT_TRUE(in && out);
  EXPECT_NEAR(in->f.r * std::fabs(in->wi.z) / in->pdf, 1 / 2.25f, 1e-6f);
  EXPECT_NEAR(out->f.r * std::fabs(out->wi.z) / out->pdf, 2.25f, 1e-5f);
}

TEST(Dielectric, ThinSheet) {
  const float eta = 1.5f;
  Dielectric d{eta, true};
  for (double theta : {0.0, 45.0, 80.0, 120.0}) {
    Vec3 wo = direction(theta, 15);
    float r = fresnel_dielectric(std::fabs(wo.z), eta), t = 1 - r;
    float expected = r + t * t * r / (1 - r * r);
    auto s = d.sample(wo, 0.0f, Vec2(0.5f, 0.5f));
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->pdf, expected, 1e-6f) << theta;
    EXPECT_NEAR(s->f.r * std::fabs(s->wi.z) / s->pdf, 1.0f, 1e-5f);
    auto tr = d.sample(wo, 0.9999f, Vec2(0.5f, 0.5f));
    ASSERT_TRUE(tr);
    EXPECT_EQ(tr->flags, kLobeTransmission | kLobeDelta);
    EXPECT_EQ(tr->wi, -wo);  // straight through
    EXPECT_NEAR(tr->pdf, 1 - expected, 1e-6f);
    EXPECT_NEAR(tr->f.r * std::fabs(tr->wi.z) / tr->pdf, 1.0f, 1e-5f);  // no radiance change
  }
  // At normal incidence R' = 2R / (1 + R) = 0.0769 for eta = 1.5.
  EXPECT_NEAR(d.reflectance(1), 0.08f / 1.04f, 1e-6f);
}

// A transmittance tints refraction and nothing else, smooth, thin or rough.
TEST(Dielectric, TransmittanceTintsRefractionsOnly) {
  const Rgb tint(0.25f, 0.5f, 1.0f);
  for (bool thin : {false, true}) {
    Dielectric clear{1.5f, thin}, tinted{1.5f, thin, tint};
    for (double theta : {20.0, 160.0}) {
      const Vec3 wo = direction(theta, 10);
      for (float uc : {0.0f, 0.9999f}) {  // reflection, then refraction
        auto a = clear.sample(wo, uc, Vec2(0.5f, 0.5f)), b = tinted.sample(wo, uc, Vec2(0.5f, 0.5f));
        ASSERT_TRUE(a && b);
        EXPECT_EQ(a->wi, b->wi);
        EXPECT_EQ(a->pdf, b->pdf);
        const Rgb expected = (a->flags & kLobeTransmission) ? a->f * tint : a->f;
        EXPECT_EQ(b->f, expected) << theta << " " << uc << (thin ? " thin" : "");
      }
    }
  }
  const RoughDielectric clear{1.5f, {0.3f, 0.3f}}, tinted{1.5f, {0.3f, 0.3f}, tint};
  int refracted = 0;
  Pcg32 rng(5, 5);
  for (int i = 0; i < 200; ++i) {
    const Vec3 wo = direction(i % 2 ? 30 : 150, 5);
    const float uc = rng.next_float();
    const Vec2 u(rng.next_float(), rng.next_float());
    auto a = clear.sample(wo, uc, u), b = tinted.sample(wo, uc, u);
    ASSERT_EQ(bool(a), bool(b));
    if (!a) continue;
    const bool through = a->wi.z * wo.z < 0;
    refracted += through;
    EXPECT_EQ(b->f, through ? a->f * tint : a->f);
    EXPECT_EQ(tinted.eval(wo, a->wi), through ? clear.eval(wo, a->wi) * tint : clear.eval(wo, a->wi));
    EXPECT_EQ(tinted.pdf(wo, a->wi), clear.pdf(wo, a->wi));
  }
  EXPECT_GT(refracted, 50);
  brdf_test::expect_sample_matches_eval(tinted, direction(30, 5));
}

TEST(Dielectric, IsDiracOnly) {
  Dielectric d{1.5f};
  EXPECT_TRUE(is_delta(Brdf(d)));
  EXPECT_TRUE(d.eval(direction(10, 0), direction(170, 0)).is_black());
  EXPECT_EQ(d.pdf(direction(10, 0), direction(10, 180)), 0.0f);
  EXPECT_FALSE(d.sample(Vec3(1, 0, 0), 0.5f, Vec2(0.5f, 0.5f)));
}

// The smooth interface's one lobe has probability 1, and carries its Fresnel weight.
TEST(Dielectric, OneLobeTakesItsWeight) {
  const Dielectric d{1.5f};
  const Vec3 wo = direction(50, 10);
  const float r = fresnel_dielectric(wo.z, 1.5f);
  auto refl = d.sample(wo, 0.99f, Vec2(0.5f, 0.5f), Lobes::kReflection);
  ASSERT_TRUE(refl);
  EXPECT_TRUE(refl->flags & kLobeReflection);
  EXPECT_FLOAT_EQ(refl->pdf, 1.0f);
  EXPECT_NEAR(refl->f.r * std::fabs(refl->wi.z), r, 1e-6f);
  auto refr = d.sample(wo, 0.0f, Vec2(0.5f, 0.5f), Lobes::kTransmission);
  ASSERT_TRUE(refr);
  EXPECT_TRUE(refr->flags & kLobeTransmission);
  EXPECT_FLOAT_EQ(refr->pdf, 1.0f);
  EXPECT_NEAR(refr->f.r * std::fabs(refr->wi.z), (1 - r) / (1.5f * 1.5f), 1e-6f);
  // Beyond the critical angle inside, nothing is transmitted.
  EXPECT_FALSE(d.sample(direction(135, 0), 0.5f, Vec2(0.5f, 0.5f), Lobes::kTransmission));
}

}  // namespace
}  // namespace tray
