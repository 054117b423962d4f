// Tangent-space normal maps: blue keeps the normal, red and green tilt it toward dp/du and
// n x dp/du, whatever the length of dp/du or its angle with the normal.
#include "textures/normal_map.h"

#include <gtest/gtest.h>

namespace tray {
namespace {

void expect_vec(Vec3 a, Vec3 b, float tol = 1e-6f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(NormalMap, BlueKeepsTheNormal) {
  const Vec3 n = normalize(Vec3(0.2f, 0.9f, -0.3f));
  expect_vec(normal_mapped(n, Vec3(1, 0, 0), Rgb(0.5f, 0.5f, 1.0f)), n);
}

TEST(NormalMap, RedAndGreenTiltTowardTheTangents) {
  const Vec3 n(0, 0, 1);
  // dp/du along +x, not perpendicular to n and not of unit length: only its direction in the
  // tangent plane counts.
  const Vec3 dpdu(3, 0, 1);
  const float s = std::sqrt(0.5f);
  expect_vec(normal_mapped(n, dpdu, Rgb(0.5f + 0.5f * s, 0.5f, 0.5f + 0.5f * s)), Vec3(s, 0, s));
  expect_vec(normal_mapped(n, dpdu, Rgb(0.5f, 0.5f + 0.5f * s, 0.5f + 0.5f * s)), Vec3(0, s, s));
  expect_vec(normal_mapped(n, dpdu, Rgb(0.5f, 0.0f, 0.5f)), Vec3(0, -1, 0));
}

TEST(NormalMap, DegenerateTexelsKeepTheNormal) {
  const Vec3 n(0, 1, 0);
  expect_vec(normal_mapped(n, Vec3(1, 0, 0), Rgb(0.5f)), n);
  expect_vec(normal_mapped(n, Vec3(1, 0, 0), Rgb(std::nanf(""), 0.5f, 1.0f)), n);
  // Without a usable dp/du the frame around n is any; the result is still a unit vector.
  Vec3 m = normal_mapped(n, Vec3(0, 0, 0), Rgb(0.9f, 0.5f, 0.7f));
  EXPECT_NEAR(length(m), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace tray
