// Bump maps: a height that grows linearly along u tilts a flat surface's normal against u by
// atan(slope), whatever the parametrisation's scale; a flat height leaves the normal alone.
#include "textures/bump_map.h"

#include <gtest/gtest.h>

namespace tray {
namespace {

TEST(BumpMap, ALinearRampTiltsTheNormalByItsSlope) {
  const Vec3 n(0, 0, 1);
  // dp/du of length 4: u = x / 4. Heights k u rise by k over 4 units of x: a slope of k / 4.
  const Vec3 dpdu(4, 0, 0), dpdv(0, 2, 0);
  const float k = 1.5f;
  Vec3 m = bump_mapped(n, dpdu, dpdv, 0.0f, k * kBumpStep, 0.0f);
  const float slope = k / 4;
  EXPECT_NEAR(m.x, -slope / std::sqrt(1 + slope * slope), 1e-4f);
  EXPECT_NEAR(m.y, 0.0f, 1e-6f);
  EXPECT_NEAR(m.z, 1 / std::sqrt(1 + slope * slope), 1e-4f);
  // Along v (dp/dv of length 2): the same ramp tilts twice as much, against y.
  m = bump_mapped(n, dpdu, dpdv, 0.0f, 0.0f, k * kBumpStep);
  EXPECT_NEAR(m.y, -(k / 2) / std::sqrt(1 + k * k / 4), 1e-4f);
}

TEST(BumpMap, FlatHeightsKeepTheNormalAndItsSide) {
  const Vec3 n = normalize(Vec3(0.3f, -0.4f, 0.8f));
  const Vec3 dpdu = normalize(cross(n, Vec3(0, 0, 1))), dpdv = cross(dpdu, n);  // a left-handed pair
  Vec3 m = bump_mapped(n, dpdu, dpdv, 0.7f, 0.7f, 0.7f);
  EXPECT_NEAR(dot(m, n), 1.0f, 1e-6f);
  // Degenerate derivatives keep n.
  m = bump_mapped(n, Vec3(0.0f), Vec3(0.0f), 0.0f, 0.0f, 0.0f);
  EXPECT_EQ(m.x, n.x);
}

}  // namespace
}  // namespace tray
