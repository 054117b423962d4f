// Diffuse reflection and transmission: sampling against the density on the whole sphere, from
// either side; sample() agrees with eval(); reciprocity; the albedo on each side is the
// reflectance or the transmittance.
#include "materials/diffuse_transmission.h"

#include <gtest/gtest.h>

#include "brdf_test_util.h"

namespace tray {
namespace {

using namespace brdf_test;

DiffuseTransmission sheet(Rgb r, Rgb t) {
  DiffuseTransmission d;
  d.reflectance = r;
  d.transmittance = t;
  return d;
}

TEST(ChiSquare, DiffuseTransmission) {
  const DiffuseTransmission cases[] = {sheet(Rgb(0.3f), Rgb(0.5f)), sheet(Rgb(0.6f, 0.2f, 0.1f), Rgb(0.05f, 0.3f, 0.2f)),
                                       sheet(Rgb(0.0f), Rgb(0.8f)), sheet(Rgb(0.7f), Rgb(0.0f))};
  const double significance = stats::sidak(0.01, 8);
  for (const auto& d : cases)
    for (Vec3 wo : {direction(35, 40), direction(125, 250)}) expect_chi2(d, wo, significance, "wo.z " + std::to_string(wo.z));
}

TEST(DiffuseTransmission, SamplesAgreeWithEvalAndAreReciprocal) {
  const DiffuseTransmission d = sheet(Rgb(0.6f, 0.2f, 0.1f), Rgb(0.05f, 0.3f, 0.2f));
  expect_sample_matches_eval(d, direction(20, 10));
  expect_sample_matches_eval(d, direction(160, 80));
  expect_reciprocal(d);
  // Through the sheet too: f(wo, wi) = f(wi, wo) when the two lie on opposite sides.
  const Vec3 a = direction(30, 10), b = direction(140, 200);
  EXPECT_EQ(d.eval(a, b), d.eval(b, a));
  EXPECT_EQ(d.eval(a, b), d.transmittance * kInvPi);
  EXPECT_EQ(d.eval(a, direction(70, 300)), d.reflectance * kInvPi);
}

// f |cos| integrated over wo's side is the reflectance, over the other side the transmittance,
// and the sampled estimate of the whole albedo is their sum, from either side.
TEST(DiffuseTransmission, AlbedosAreTheColours) {
  const DiffuseTransmission d = sheet(Rgb(0.3f, 0.1f, 0.6f), Rgb(0.5f, 0.2f, 0.3f));
  for (Vec3 wo : {direction(50, 0), direction(100, 30)}) {
    for (int c = 0; c < 3; ++c) {
      const double same = integrate_sphere([&](Vec3 wi) { return wi.z * wo.z > 0 ? d.eval(wo, wi)[c] * std::fabs(wi.z) : 0.0f; });
      const double through = integrate_sphere([&](Vec3 wi) { return wi.z * wo.z < 0 ? d.eval(wo, wi)[c] * std::fabs(wi.z) : 0.0f; });
      EXPECT_NEAR(same, d.reflectance[c], 1e-4);
      EXPECT_NEAR(through, d.transmittance[c], 1e-4);
      const Estimate e = albedo_mc(d, wo, c);
      EXPECT_NEAR(e.mean, d.reflectance[c] + d.transmittance[c], 5 * e.std_error + 1e-6);
    }
  }
}

}  // namespace
}  // namespace tray
