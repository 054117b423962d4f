// The measured BRDF (materials/measured.h) on tables made from a known microfacet model: its
// value follows Dupuy and Jakob's formula at the tables' nodes, its sampling follows its pdf,
// and its spectra become colours.
#include <gtest/gtest.h>

#include "brdf_test_util.h"
#include "core/error.h"
#include "io/measured_file.h"
#include "materials/material.h"
#include "materials/measured_test_util.h"

namespace tray {
namespace {

using brdf_test::direction;

MeasuredBsdf ggx_bsdf(const measured_test::Ggx& g) { return measured_bsdf_from_tensor(parse_tensor_file(g.file(), "ggx.bsdf")); }

TEST(Measured, ValueIsDupuyJakobsFormulaAtTheNodes) {
  // wo at a tabulated theta_o and wm at a node of the ndf: f = R D(wm) / (4 sigma(wo) cos(wi))
  // with the generator's D and sigma, whatever the interpolation does between nodes.
  measured_test::Ggx g;
  const MeasuredBsdf b = ggx_bsdf(g);
  ASSERT_TRUE(b.isotropic);
  const Measured m{&b};
  int checked = 0;
  for (int k = 1; k + 1 < g.n_theta_o; ++k)
    for (int x = 1; x + 1 < g.n_x; x += 3)
      for (double phi_o : {0.0, 1.0, -2.5})
        for (double dphi : {0.3, 2.0, 3.0}) {
          const double to = g.theta_o(k), tm = g.u_to_theta(double(x) / (g.n_x - 1));
          const Vec3 wo(float(std::sin(to) * std::cos(phi_o)), float(std::sin(to) * std::sin(phi_o)), float(std::cos(to)));
          const Vec3 wm(float(std::sin(tm) * std::cos(phi_o + dphi)), float(std::sin(tm) * std::sin(phi_o + dphi)), float(std::cos(tm)));
          const Vec3 wi = reflect(wo, wm);
          if (wi.z < 0.05f) continue;
          const double expected = 0.8 * g.d(std::cos(tm)) / (4 * g.sigma(to) * wi.z);
          const Rgb f = m.eval(wo, wi);
          for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], expected, 2e-3 * expected) << "k " << k << " x " << x << " channel " << c;
          // Mirrored below the surface, the same value.
          const Rgb below = m.eval(-wo, -wi);
          EXPECT_NEAR(below.g, f.g, 1e-6f * f.g);
          ++checked;
        }
  EXPECT_GT(checked, 100);
}

TEST(Measured, PdfIsTheTabulatedVisibleNormalsAtTheNodes) {
  // With a uniform luminance table the pdf is the VNDF's: D_wo(m) / (4 (wo . m)) = D(m) / (4
  // sigma(wo)), divided by the tabulated VNDF's integral T over the square (the bilinear
  // interpolant the warp normalises), which is 1 up to the tables' resolution.
  measured_test::Ggx g;
  const MeasuredBsdf b = ggx_bsdf(g);
  const Measured m{&b};
  int checked = 0;
  for (int k = 1; k + 1 < g.n_theta_o; k += 2) {
    const double to = g.theta_o(k);
    const double wo_d[3] = {std::sin(to), 0, std::cos(to)};
    auto table = [&](int x, int y) {
      const double u = double(x) / (g.n_x - 1), t = g.u_to_theta(u), p = g.u_to_phi(double(y) / (g.n_y - 1));
      const double dot = std::max(0.0, wo_d[0] * std::sin(t) * std::cos(p) + wo_d[2] * std::cos(t));
      return g.d(std::cos(t)) * dot / g.sigma(to) * 2 * M_PI * M_PI * u * std::sin(t);
    };
    double integral = 0;
    for (int y = 0; y + 1 < g.n_y; ++y)
      for (int x = 0; x + 1 < g.n_x; ++x) integral += (table(x, y) + table(x + 1, y) + table(x, y + 1) + table(x + 1, y + 1)) / 4;
    integral /= double(g.n_x - 1) * double(g.n_y - 1);
    EXPECT_NEAR(integral, 1.0, 0.02) << "theta_o " << to;
    for (int x = 2; x + 1 < g.n_x; x += 4)
      for (int y = 1; y + 1 < g.n_y; y += 3) {
        const double tm = g.u_to_theta(double(x) / (g.n_x - 1)), pm = g.u_to_phi(double(y) / (g.n_y - 1));
        const Vec3 wo(static_cast<float>(wo_d[0]), 0.0f, static_cast<float>(wo_d[2]));
        const Vec3 wm(float(std::sin(tm) * std::cos(pm)), float(std::sin(tm) * std::sin(pm)), float(std::cos(tm)));
        const Vec3 wi = reflect(wo, wm);
        if (wi.z < 0.05f || dot(wo, wm) < 0.05f) continue;
        const double expected = g.d(std::cos(tm)) / (4 * g.sigma(to)) / integral;
        EXPECT_NEAR(m.pdf(wo, wi), expected, 2e-3 * expected) << "theta_o " << to << " node " << x << ", " << y;
        ++checked;
      }
  }
  EXPECT_GT(checked, 20);
}

TEST(Measured, NothingCrossesTheSurface) {
  const MeasuredBsdf b = ggx_bsdf({});
  const Measured m{&b};
  const Vec3 wo = direction(40, 10), wi = direction(130, 200);
  EXPECT_TRUE(m.eval(wo, wi).is_black());
  EXPECT_EQ(m.pdf(wo, wi), 0.0f);
  EXPECT_FALSE(m.sample(Vec3(1, 0, 0), 0.5f, Vec2(0.5f, 0.5f)).has_value());
}

TEST(Measured, SamplesFollowThePdf) {
  const MeasuredBsdf b = ggx_bsdf({});
  const Measured m{&b};
  const double significance = stats::sidak(0.01, 4);
  for (double theta : {0.0, 30.0, 60.0, 80.0}) {
    const Vec3 wo = direction(theta, 35);
    brdf_test::expect_chi2(m, wo, significance, "theta_o " + std::to_string(theta));
    brdf_test::expect_sample_matches_eval(m, wo, 1000);
  }
}

TEST(Measured, SampledAlbedoMatchesQuadrature) {
  // f |cos| / pdf averaged over samples against the integral of f |cos|: the two agree within
  // the Monte Carlo estimate's standard error, wherever the pdf's tables depart from f's.
  const MeasuredBsdf b = ggx_bsdf({});
  const Measured m{&b};
  for (double theta : {20.0, 65.0}) {
    const Vec3 wo = direction(theta, 100);
    const auto mc = brdf_test::albedo_mc(m, wo);
    const double q = brdf_test::albedo_quadrature(m, wo, 0, 400);
    EXPECT_NEAR(mc.mean, q, 4 * mc.std_error + 2e-3 * q) << theta;
    EXPECT_LT(q, 0.8 + 1e-3);  // R = 0.8 times at most all of the light
    EXPECT_GT(q, 0.6);
  }
  EXPECT_NEAR(b.albedo.g, brdf_test::albedo_quadrature(m, direction(30, 0), 1, 400), 0.02);
}

TEST(Measured, SpectraBecomeReflectanceColours) {
  // A constant spectrum is grey; one that reflects only long wavelengths is red.
  measured_test::Ggx g;
  g.reflectance = {0.5f, 0.5f, 0.5f, 0.5f};
  const MeasuredBsdf grey = ggx_bsdf(g);
  g.lambda = {400, 550, 600, 700};
  g.reflectance = {0.0f, 0.0f, 0.9f, 0.9f};
  const MeasuredBsdf red = ggx_bsdf(g);
  const Vec3 wo = direction(30, 0), wi = direction(30, 180);
  const Rgb a = Measured{&grey}.eval(wo, wi), c = Measured{&red}.eval(wo, wi);
  EXPECT_NEAR(a.r / a.g, 1.0f, 1e-3f);
  EXPECT_NEAR(a.b / a.g, 1.0f, 1e-3f);
  EXPECT_GT(c.r, 3 * c.g);
  EXPECT_GT(c.g, c.b);
  EXPECT_GE(c.b, 0.0f);
}

TEST(Measured, AnisotropicTablesTakeWmsAzimuthAsItIs) {
  // The same distribution tabulated at five azimuths of wo: the values at the nodes follow the
  // formula, sampling follows the pdf between the azimuths, and the material follows dp/du.
  measured_test::Ggx g;
  g.anisotropic = true;
  const MeasuredBsdf b = ggx_bsdf(g);
  ASSERT_FALSE(b.isotropic);
  EXPECT_TRUE(Material(Measured{&b}).is_anisotropic());
  EXPECT_FALSE(Material(Measured{nullptr}).is_anisotropic());
  const Measured m{&b};
  int checked = 0;
  for (int j = 1; j + 1 < g.n_phi_o; ++j)
    for (int k = 1; k + 1 < g.n_theta_o; k += 2)
      for (int x = 2; x + 1 < g.n_x; x += 5)
        for (int y = 1; y + 1 < g.n_y; y += 4) {
          const double to = g.theta_o(k), po = g.phi_o(j), tm = g.u_to_theta(double(x) / (g.n_x - 1)), pm = g.u_to_phi(double(y) / (g.n_y - 1));
          const Vec3 wo(float(std::sin(to) * std::cos(po)), float(std::sin(to) * std::sin(po)), float(std::cos(to)));
          const Vec3 wm(float(std::sin(tm) * std::cos(pm)), float(std::sin(tm) * std::sin(pm)), float(std::cos(tm)));
          const Vec3 wi = reflect(wo, wm);
          if (wi.z < 0.05f) continue;
          const double expected = 0.8 * g.d(std::cos(tm)) / (4 * g.sigma(to) * wi.z);
          EXPECT_NEAR(m.eval(wo, wi).g, expected, 2e-3 * expected) << j << " " << k << " " << x << " " << y;
          ++checked;
        }
  EXPECT_GT(checked, 20);
  brdf_test::expect_chi2(m, direction(50, 70), 0.01, "between azimuths");
  brdf_test::expect_sample_matches_eval(m, direction(50, 70), 1000);
}

TEST(Measured, RgbFilesHoldTheirColoursAsTheyAre) {
  // The database's RGB files: "rgb" of three channels instead of spectra and wavelengths.
  measured_test::Ggx g;
  g.rgb_file = true;
  const MeasuredBsdf b = ggx_bsdf(g);
  const Measured m{&b};
  const double to = g.theta_o(3), tm = g.u_to_theta(10.0 / (g.n_x - 1));
  const Vec3 wo(float(std::sin(to)), 0.0f, float(std::cos(to)));
  const Vec3 wm(float(-std::sin(tm)), 0.0f, float(std::cos(tm)));
  const Vec3 wi = reflect(wo, wm);
  ASSERT_GT(wi.z, 0.1f);
  const double d = g.d(std::cos(tm)) / (4 * g.sigma(to) * wi.z);
  const Rgb f = m.eval(wo, wi);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], g.rgb[c] * d, 2e-3 * g.rgb[c] * d) << c;
  // A file with neither is an error about the spectra.
  TensorFile none = parse_tensor_file(g.file(), "m.bsdf");
  none.fields.erase("rgb");
  try {
    measured_bsdf_from_tensor(none);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no field \"wavelengths\""), std::string::npos) << e.what();
  }
}

TEST(Measured, AnisotropicTablesNeedTheWholeCircle) {
  // More than two phi_o make a material anisotropic; they must span 2 pi, as pbrt-v4 requires.
  using namespace tensor_test;
  measured_test::Ggx g;
  std::vector<uint8_t> bytes = g.file();
  TensorFile f = parse_tensor_file(bytes, "half.bsdf");
  auto phi = floats("phi_i", {3}, {0.0f, 1.0f, 2.0f});
  f.fields["phi_i"].shape = phi.shape;
  f.fields["phi_i"].bytes = phi.bytes;
  try {
    measured_bsdf_from_tensor(f);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("half.bsdf"), std::string::npos) << e.what();
  }
}

TEST(Measured, MalformedTablesAreErrorsNamingTheField) {
  using namespace tensor_test;
  measured_test::Ggx g;
  const TensorFile good = parse_tensor_file(g.file(), "m.bsdf");
  auto expect_error = [](const TensorFile& f, const std::string& field) {
    try {
      measured_bsdf_from_tensor(f);
      ADD_FAILURE() << "expected an error about " << field;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("m.bsdf"), std::string::npos) << msg;
      EXPECT_NE(msg.find(field), std::string::npos) << msg;
    }
  };
  TensorFile missing = good;
  missing.fields.erase("sigma");
  expect_error(missing, "sigma");
  TensorFile shape = good;
  shape.fields["vndf"].shape[1] = 3;
  expect_error(shape, "vndf");
  TensorFile nan = good;
  const float bad = std::nanf("");
  std::memcpy(nan.fields["luminance"].bytes.data(), &bad, 4);
  expect_error(nan, "luminance");
  TensorFile zero = good;
  std::fill(zero.fields["vndf"].bytes.begin(), zero.fields["vndf"].bytes.end(), uint8_t(0));
  expect_error(zero, "vndf");
  TensorFile type = good;
  type.fields["ndf"].type = TensorField::kFloat64;
  expect_error(type, "ndf");
  TensorFile negative = good;
  const float minus = -1e-30f;
  std::memcpy(negative.fields["sigma"].bytes.data() + 8, &minus, 4);
  expect_error(negative, "sigma");
}

TEST(Measured, AbsurdTablesGiveFiniteValues) {
  // Values that are valid floats but overflow in f or its pdf (a damaged file that is still a
  // tensor file) make the surface black there, never infinite or NaN.
  using namespace tensor_test;
  TensorFile f = parse_tensor_file(measured_test::Ggx{}.file(), "m.bsdf");
  auto fill = [&](const char* name, float v) {
    auto& bytes = f.fields[name].bytes;
    for (size_t i = 0; i + 4 <= bytes.size(); i += 4) std::memcpy(&bytes[i], &v, 4);
  };
  fill("ndf", 3e38f);
  fill("sigma", 1e-38f);
  const MeasuredBsdf b = measured_bsdf_from_tensor(f);
  const Measured m{&b};
  Pcg32 rng(1, 2);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 wo = direction(89 * rng.next_float(), 360 * rng.next_float()), wi = direction(89 * rng.next_float(), 360 * rng.next_float());
    EXPECT_TRUE(m.eval(wo, wi).is_finite());
    EXPECT_TRUE(std::isfinite(m.pdf(wo, wi)));
    const auto s = m.sample(wo, 0.5f, Vec2(rng.next_float(), rng.next_float()));
    if (s) {
      EXPECT_TRUE(s->f.is_finite() && std::isfinite(s->pdf));
    }
  }
}

}  // namespace
}  // namespace tray
