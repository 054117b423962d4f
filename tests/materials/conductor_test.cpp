// Rough conductor: chi-square fit of visible-normal sampling, pdf normalisation, reciprocity,
// energy, the conductor Fresnel equations, the metal presets and the smooth limit.
#include <complex>

#include "materials/brdf_test_util.h"

namespace tray {
namespace {

using brdf_test::direction;

Conductor gold(float ax, float ay) {
  const MetalIor* au = find_metal("Au");
  return Conductor{au->eta, au->k, {ax, ay}};
}

const float kAlphas[][2] = {{0.1f, 0.1f}, {0.4f, 0.4f}, {0.9f, 0.9f}, {0.1f, 0.5f}};
const double kAngles[] = {10, 45, 80, 135};
constexpr int kRuns = 4 * 4;

TEST(ChiSquare, Conductor) {
  for (const auto& a : kAlphas)
    for (double theta : kAngles)
      brdf_test::expect_chi2(gold(a[0], a[1]), direction(theta, 30), stats::sidak(0.01, kRuns),
                             "alpha " + std::to_string(a[0]) + "/" + std::to_string(a[1]) + ", theta " +
                                 std::to_string(theta),
                             150000);
}

// pdf integrates to the fraction of reflections that stay above the surface.
TEST(Conductor, PdfIntegratesToTheSuccessFraction) {
  for (const auto& a : kAlphas)
    for (double theta : {0.0, 60.0, 85.0, 120.0}) {
      Conductor c = gold(a[0], a[1]);
      Vec3 wo = direction(theta, 50);
      double integral = brdf_test::integrate_sphere([&](Vec3 wi) { return c.pdf(wo, wi); }, 300);
      double success = brdf_test::success_fraction(c, wo, 60000);
      EXPECT_LE(integral, 1.0 + 1e-2);
      EXPECT_NEAR(integral, success, 1e-2) << a[0] << " " << a[1] << " " << theta;
    }
}

TEST(Conductor, Reciprocal) {
  brdf_test::expect_reciprocal(gold(0.3f, 0.3f));
  brdf_test::expect_reciprocal(gold(0.2f, 0.6f));
}

TEST(Conductor, SampleMatchesEval) {
  brdf_test::expect_sample_matches_eval(gold(0.3f, 0.3f), direction(40, 10));
  brdf_test::expect_sample_matches_eval(gold(0.1f, 0.5f), direction(160, 10));
}

// With F = 1 (a lossless metal of huge k) the albedo is the microfacet model's own, at most 1;
// gold reflects less. Quadrature and sampling agree.
TEST(Conductor, AlbedoAtMostOne) {
  for (const auto& a : kAlphas)
    for (double theta : {0.0, 45.0, 85.0, 150.0}) {
      Vec3 wo = direction(theta, 0);
      Conductor perfect{Rgb(1.0f), Rgb(1e4f), {a[0], a[1]}};
      double q = brdf_test::albedo_quadrature(perfect, wo, 0, 250);
      EXPECT_LE(q, 1.0 + 2e-3) << a[0] << " " << theta;
      auto mc = brdf_test::albedo_mc(gold(a[0], a[1]), wo, 2, 50000);
      EXPECT_LE(mc.mean, q + 5 * mc.std_error);
    }
  for (double theta : {30.0, 80.0}) {
    Conductor c = gold(0.3f, 0.3f);
    Vec3 wo = direction(theta, 0);
    auto mc = brdf_test::albedo_mc(c, wo, 2, 100000);
    EXPECT_NEAR(mc.mean, brdf_test::albedo_quadrature(c, wo, 2, 400), 5 * mc.std_error + 2e-3) << theta;
  }
  // A narrow lobe loses little: nearly all of F comes back.
  Conductor narrow{Rgb(1.0f), Rgb(1e4f), {0.05f, 0.05f}};
  EXPECT_GT(brdf_test::albedo_mc(narrow, direction(30, 0)).mean, 0.98);
}

TEST(Conductor, FresnelAtNormalIncidence) {
  for (auto [eta, k] : {std::pair{0.2f, 3.6f}, {1.5f, 0.0f}, {2.0f, 7.0f}, {0.05f, 1.0f}}) {
    float expected = (sqr(eta - 1) + k * k) / (sqr(eta + 1) + k * k);
    EXPECT_NEAR(fresnel_conductor(1, eta, k), expected, 1e-6f) << eta << " " << k;
  }
  for (const MetalIor& m : kMetals) {
    Rgb f = Conductor{m.eta, m.k}.albedo_estimate();
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(f[c], (sqr(m.eta[c] - 1) + sqr(m.k[c])) / (sqr(m.eta[c] + 1) + sqr(m.k[c])), 1e-6f);
  }
}

// Without absorption the conductor equations are the dielectric ones; with absorption the
// reflectance rises to 1 at grazing.
TEST(Conductor, FresnelLimits) {
  for (float c : {1.0f, 0.8f, 0.4f, 0.1f}) EXPECT_NEAR(fresnel_conductor(c, 1.5f, 0), fresnel_dielectric(c, 1.5f), 1e-5f);
  EXPECT_NEAR(fresnel_conductor(0, 0.2f, 3.6f), 1.0f, 1e-6f);
  EXPECT_GT(fresnel_conductor(0.1f, 0.2f, 3.6f), fresnel_conductor(1, 0.2f, 3.6f));
}

// The real-arithmetic form equals the Fresnel equations evaluated with complex numbers (in
// double precision here) over indices from a metal's to a dielectric's and every angle,
// including eta below 1 without absorption (total internal reflection past the critical angle).
TEST(Conductor, FresnelEqualsTheComplexEquations) {
  using C = std::complex<double>;
  auto reference = [](double cos_i, double eta, double k) {
    const C n(eta, k);
    const C sin2_t = (1.0 - cos_i * cos_i) / (n * n);
    const C cos_t = std::sqrt(1.0 - sin2_t);
    const C r_s = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    const C r_p = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    return 0.5 * (std::norm(r_s) + std::norm(r_p));
  };
  double worst = 0;
  for (float eta : {0.05f, 0.2f, 0.6f, 1.0f, 1.5f, 2.5f, 4.0f})
    for (float k : {0.0f, 0.01f, 0.5f, 2.0f, 3.6f, 8.0f})
      for (int i = 0; i <= 64; ++i) {
        const float c = float(i) / 64;
        const float f = fresnel_conductor(c, eta, k);
        ASSERT_TRUE(std::isfinite(f)) << c << " " << eta << " " << k;
        worst = std::max(worst, std::fabs(double(f) - reference(c, eta, k)));
      }
  // Float rounding: the complex form in float was 3.2e-7 from this reference on the same grid.
  EXPECT_LT(worst, 1e-6);
  // No index at all (eta = k = 0) still gives a finite reflectance, at every angle.
  for (float c : {0.0f, 0.5f, 1.0f}) EXPECT_TRUE(std::isfinite(fresnel_conductor(c, 0, 0))) << c;
}

// The normal-incidence reflectances quoted in metal_ior.h.
TEST(Conductor, MetalPresets) {
  auto r0 = [](const char* name) { return Conductor{find_metal(name)->eta, find_metal(name)->k}.albedo_estimate(); };
  Rgb au = r0("Au"), ag = r0("Ag"), cu = r0("Cu"), al = r0("Al");
  EXPECT_NEAR(au.r, 0.94f, 0.01f);
  EXPECT_NEAR(au.g, 0.85f, 0.01f);
  EXPECT_NEAR(au.b, 0.39f, 0.01f);
  EXPECT_NEAR(ag.b, 0.92f, 0.01f);
  EXPECT_NEAR(cu.g, 0.63f, 0.01f);
  EXPECT_NEAR(al.g, 0.92f, 0.01f);
  EXPECT_EQ(find_metal("Xx"), nullptr);
  EXPECT_EQ(metal_names(), "Ag, Al, Au, Cu");
  // The default is copper.
  EXPECT_EQ(Conductor{}.eta, find_metal("Cu")->eta);
}

TEST(Conductor, SmoothIsADiracMirror) {
  Conductor c = gold(0, 0);
  EXPECT_TRUE(is_delta(Brdf(c)));
  for (double theta : {0.0, 60.0, 89.0, 120.0}) {
    Vec3 wo = direction(theta, 40);
    auto s = c.sample(wo, 0.5f, Vec2(0.3f, 0.7f));
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->is_delta());
    EXPECT_FLOAT_EQ(s->wi.x, -wo.x);
    EXPECT_FLOAT_EQ(s->wi.z, wo.z);
    Rgb w = s->f * (std::fabs(s->wi.z) / s->pdf);
    Rgb f = fresnel_conductor(std::fabs(wo.z), c.eta, c.k);
    EXPECT_NEAR(w.r, f.r, 1e-5f);
    EXPECT_NEAR(w.b, f.b, 1e-5f);
    EXPECT_TRUE(c.eval(wo, s->wi).is_black());
  }
  EXPECT_FALSE(is_delta(Brdf(gold(0.01f, 0.01f))));
}

}  // namespace
}  // namespace tray
