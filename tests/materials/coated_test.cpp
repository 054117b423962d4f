// Coated: the layered model against closed forms where the layers have one (a smooth coating
// over a smooth conductor: a geometric series of internal reflections; over a Lambertian base:
// Williams and Clapper's sum, which Plastic evaluates), and against itself where they have none
// (the albedo of its random-walk samples against the albedo of its evaluations). Its sample's
// pdf is not the density of its directions (pbrt-v4's estimator), so there is no chi-square
// test; its pdf is checked to be positive wherever eval is.
#include "materials/brdf_test_util.h"
#include "materials/material.h"

namespace tray {
namespace {

using brdf_test::direction;

Coated coated(Rgb base_albedo, float alpha = 0, float thickness = 1e-6f, int max_depth = 200) {
  Coated c;
  c.distribution = {alpha, alpha};
  c.base = Lambertian{base_albedo};
  c.thickness = thickness;
  c.max_depth = uint8_t(max_depth);
  return c;
}

Coated coated_metal(float metal_alpha, float coat_alpha = 0, float thickness = 1e-6f, int max_depth = 200) {
  Coated c;
  c.distribution = {coat_alpha, coat_alpha};
  Conductor metal;  // copper, its indices relative to the coating's
  metal.eta = metal.eta * (1 / 1.5f);
  metal.k = metal.k * (1 / 1.5f);
  metal.distribution = {metal_alpha, metal_alpha};
  c.base = metal;
  c.thickness = thickness;
  c.max_depth = uint8_t(max_depth);
  return c;
}

// Directional albedo of every channel, by sampling (the mean of f |cos| / pdf over sample()'s
// directions, failed ones as zero) or by evaluation (the mean of pi f(wo, wi) over
// cosine-weighted wi).
struct Albedo {
  brdf_test::Estimate c[3];
};
template <typename Value>
Albedo mean_of(int n, Value&& value) {
  double sum[3] = {}, sum2[3] = {};
  for (int i = 0; i < n; ++i) {
    const Rgb v = value();
    for (int k = 0; k < 3; ++k) sum[k] += v[k], sum2[k] += double(v[k]) * v[k];
  }
  Albedo a;
  for (int k = 0; k < 3; ++k) {
    const double mean = sum[k] / n;
    a.c[k] = {mean, std::sqrt(std::max(0.0, sum2[k] / n - mean * mean) / n)};
  }
  return a;
}
Albedo albedo_by_sample(const Coated& c, Vec3 wo, int n, uint64_t seed) {
  Pcg32 rng(seed, 37);
  return mean_of(n, [&] {
    const float uc = rng.next_float();
    const Vec2 u(rng.next_float(), rng.next_float());
    auto s = c.sample(wo, uc, u);
    return s && s->pdf > 0 ? s->f * (std::fabs(s->wi.z) / s->pdf) : Rgb(0.0f);
  });
}
Albedo albedo_by_eval(const Coated& c, Vec3 wo, int n, uint64_t seed) {
  Pcg32 rng(seed, 31);
  return mean_of(n, [&] {
    Vec3 wi = square_to_cosine_hemisphere(Vec2(rng.next_float(), rng.next_float()));
    if (wo.z < 0) wi.z = -wi.z;
    return c.eval(wo, wi) * kPi;
  });
}

// Smooth coating, smooth copper: every sample is a mirror reflection, and its mean weight is
// F + (1 - F)^2 R a / (1 - F R a), F the coating's reflectance at wo, R the copper's at the
// refracted angle, a = exp(-2 d / cos) the layer's absorption on the way down and back up.
TEST(Coated, SmoothOverSmoothMetalSumsTheInternalReflections) {
  for (float d : {1e-6f, 0.01f, 0.2f})
    for (double theta : {0.0, 45.0, 75.0, 85.0, 130.0}) {
      Coated c = coated_metal(0, 0, d);
      EXPECT_TRUE(c.flags() & kLobeDelta);
      const Vec3 wo = direction(theta, 20);
      const float cos_o = std::fabs(wo.z), f = fresnel_dielectric(cos_o, 1.5f);
      const float cos_t = std::sqrt(1 - (1 - cos_o * cos_o) / (1.5f * 1.5f));
      const Conductor& metal = std::get<Conductor>(c.base);
      const Rgb r = fresnel_conductor(cos_t, metal.eta, metal.k);
      const float a = std::exp(-2 * d / cos_t);
      const Albedo mc = albedo_by_sample(c, wo, 40000, 3);
      for (int ch = 0; ch < 3; ++ch) {
        const double expected = f + sqr(1 - f) * r[ch] * a / (1 - f * r[ch] * a);
        EXPECT_NEAR(mc.c[ch].mean, expected, 5 * mc.c[ch].std_error + 1e-4) << d << " " << theta << " " << ch;
      }
      // Every sample leaves along the mirror direction (some walks end by roulette).
      int found = 0;
      for (float uc = 0.5f; uc < 1; uc += 0.01f) {
        auto s = c.sample(wo, uc, Vec2(0.3f, 0.7f));
        if (!s) continue;
        ++found;
        EXPECT_TRUE(s->is_delta());
        EXPECT_NEAR(s->wi.x, -wo.x, 1e-5f);
        EXPECT_NEAR(s->wi.z, wo.z, 1e-5f);
      }
      EXPECT_GT(found, 10);
    }
}

// Smooth coating over a Lambertian base, no absorption: the diffuse part is Williams and
// Clapper's (1 - F_i)(1 - F_o) rho / (pi eta^2 (1 - rho F_dr)), Plastic's, and a white base
// reflects everything.
TEST(Coated, SmoothOverLambertianIsWilliamsAndClapper) {
  for (float rho : {0.3f, 0.8f}) {
    Coated c = coated(Rgb(rho, rho * 0.5f, 0.1f));
    Plastic p(Rgb(rho, rho * 0.5f, 0.1f), 1.5f);
    Pcg32 rng(41, 43);
    double sum = 0, sum2 = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      Vec3 wo = direction(88 * rng.next_float(), 360 * rng.next_float());
      Vec3 wi = direction(88 * rng.next_float(), 360 * rng.next_float());
      double ratio = c.eval(wo, wi).r / p.eval(wo, wi).r;
      sum += ratio;
      sum2 += ratio * ratio;
    }
    const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, 1.0, 5 * se) << rho;
  }
  Coated white = coated(Rgb(1.0f));
  for (double theta : {0.0, 50.0, 80.0, 120.0}) {
    const Albedo mc = albedo_by_sample(white, direction(theta, 0), 40000, 3);
    EXPECT_NEAR(mc.c[0].mean, 1.0, 5 * mc.c[0].std_error + 1e-3) << theta;
  }
}

// Where no closed form exists, the two estimators must agree: the albedo of sample()'s walks and
// the albedo of eval()'s estimates, channel by channel; and no layer reflects more than it
// receives.
TEST(Coated, SamplesAndEvaluationsAgree) {
  struct Case {
    const char* what;
    Coated c;
  };
  Coated medium = coated(Rgb(0.7f, 0.4f, 0.2f), 0.3f, 0.5f, 32);
  medium.layer_albedo = Rgb(0.8f, 0.5f, 0.9f);
  medium.g = 0.4f;
  Coated metal_medium = coated_metal(0.2f, 0.0f, 0.3f, 32);
  metal_medium.layer_albedo = Rgb(0.6f);
  metal_medium.g = -0.3f;
  const Case cases[] = {
      {"rough coating, white base", coated(Rgb(1.0f), 0.4f)},
      {"smooth coating, rough copper", coated_metal(0.3f)},
      {"rough coating, rough copper", coated_metal(0.2f, 0.5f, 0.05f, 10)},
      {"rough coating, smooth copper", coated_metal(0.0f, 0.3f)},
      {"smooth coating, lambertian base, absorbing layer", coated(Rgb(0.9f, 0.6f, 0.3f), 0, 0.1f, 10)},
      {"scattering layer over a lambertian base", medium},
      {"scattering layer over copper", metal_medium},
  };
  for (const Case& k : cases)
    for (double theta : {10.0, 60.0, 82.0}) {
      const Vec3 wo = direction(theta, 30);
      const Albedo by_sample = albedo_by_sample(k.c, wo, 30000, 5), by_eval = albedo_by_eval(k.c, wo, 30000, 7);
      // The smooth coating's mirror lobe is a Dirac sample, which eval leaves out.
      const double mirror = k.c.distribution.is_smooth() ? fresnel_dielectric(wo.z, k.c.eta) : 0.0;
      for (int ch = 0; ch < 3; ++ch) {
        const double se = std::hypot(by_sample.c[ch].std_error, by_eval.c[ch].std_error);
        EXPECT_NEAR(by_sample.c[ch].mean, by_eval.c[ch].mean + mirror, 5 * se + 1e-3)
            << k.what << ", theta " << theta << ", channel " << ch;
        EXPECT_LE(by_sample.c[ch].mean, 1.0 + 5 * by_sample.c[ch].std_error) << k.what;
      }
    }
}

// A layer whose medium scatters without absorbing (albedo 1), over a white base under a smooth
// coating, loses nothing: every walk's light leaves again, by sampling and by evaluation.
TEST(Coated, LosslessScatteringLayerReflectsEverything) {
  for (float g : {-0.5f, 0.0f, 0.7f}) {
    Coated c = coated(Rgb(1.0f), 0, 0.4f, 255);
    c.layer_albedo = Rgb(1.0f);
    c.g = g;
    for (double theta : {0.0, 60.0, 85.0}) {
      const Vec3 wo = direction(theta, 0);
      const Albedo by_sample = albedo_by_sample(c, wo, 20000, 11), by_eval = albedo_by_eval(c, wo, 20000, 13);
      const double mirror = fresnel_dielectric(wo.z, c.eta);
      EXPECT_NEAR(by_sample.c[0].mean, 1.0, 5 * by_sample.c[0].std_error + 2e-3) << g << " " << theta;
      EXPECT_NEAR(by_eval.c[0].mean + mirror, 1.0, 5 * by_eval.c[0].std_error + 2e-3) << g << " " << theta;
    }
  }
}

TEST(Coated, PdfCoversEvalAndIsAFunctionOfItsArguments) {
  const Coated cs[] = {coated(Rgb(0.5f), 0.3f, 0.01f, 10), coated_metal(0.2f, 0.0f, 0.01f, 10), coated_metal(0.1f, 0.2f, 0.01f, 10)};
  Pcg32 rng(5, 7);
  for (const Coated& c : cs)
    for (int i = 0; i < 2000; ++i) {
      Vec3 wo = direction(89 * rng.next_float(), 360 * rng.next_float());
      Vec3 wi = direction(89 * rng.next_float(), 360 * rng.next_float());
      if (i % 2) wo = -wo, wi = -wi;  // two-sided
      const Rgb f = c.eval(wo, wi);
      EXPECT_TRUE(f.is_finite());
      EXPECT_GE(std::min(f.r, std::min(f.g, f.b)), 0.0f);
      EXPECT_GT(c.pdf(wo, wi), 0.0f);
      EXPECT_EQ(c.eval(wo, wi), f);
      EXPECT_EQ(c.eval(-wo, -wi), f);
      EXPECT_EQ(c.pdf(wo, wi), c.pdf(-wo, -wi));
      // Nothing passes through.
      const Vec3 below{wi.x, wi.y, -wi.z};
      EXPECT_TRUE(c.eval(wo, below).is_black());
      EXPECT_EQ(c.pdf(wo, below), 0.0f);
    }
}

// In a material, a walk's sample carries the density that MIS needs, and keeps its weight.
TEST(Coated, MaterialGivesTheSampleTheModelsDensity) {
  const Coated c = coated_metal(0.3f, 0.2f, 0.01f, 10);
  const Material m(c);
  const Vec3 wo = direction(40, 10);
  Pcg32 rng(9, 3);
  int walks = 0;
  for (int i = 0; i < 500; ++i) {
    const float uc = rng.next_float();
    const Vec2 u(rng.next_float(), rng.next_float());
    auto raw = c.sample(wo, uc, u);
    auto s = m.sample(wo, uc, u);
    ASSERT_EQ(bool(raw), bool(s));
    if (!s) continue;
    EXPECT_TRUE(raw->pdf_is_proportional);
    EXPECT_FALSE(s->pdf_is_proportional);
    EXPECT_EQ(s->pdf, c.pdf(wo, s->wi));
    const float w_raw = raw->f.g / raw->pdf, w = s->f.g / s->pdf;
    EXPECT_NEAR(w, w_raw, 1e-5f * w_raw);
    walks += (raw->pdf != s->pdf);
  }
  EXPECT_GT(walks, 100);
}

TEST(Coated, TexturedBaseColours) {
  Coated c = coated(Rgb(0.2f));
  c.set_albedo(Rgb(0.7f));
  EXPECT_EQ(std::get<Lambertian>(c.base).albedo, Rgb(0.7f));
  c.set_reflectance(Rgb(0.5f));  // not a conductor: no change
  EXPECT_EQ(std::get<Lambertian>(c.base).albedo, Rgb(0.7f));
  // A conductor's reflectance in air, its indices relative to the coating's.
  Coated m = coated_metal(0.1f);
  m.set_reflectance(Rgb(0.5f));
  EXPECT_NEAR(std::get<Conductor>(m.base).eta.r, 1 / 1.5f, 1e-6f);
  EXPECT_NEAR(std::get<Conductor>(m.base).k.b, conductor_k_of_reflectance(Rgb(0.5f)).b / 1.5f, 1e-6f);
}

}  // namespace
}  // namespace tray
