// Inverting transforms: singular is judged by the linear part, not by how far a transform moves.
#include <gtest/gtest.h>

#include <cmath>

#include "core/transform.h"

namespace tray {
namespace {

TEST(Transform, FarTranslationsAreNotSingular) {
  // A pivot test against the largest entry, translation included, called these singular.
  for (float d : {1e13f, 1e20f, 1e30f}) {
    Transform t((Transform::rotate(30, Vec3(0, 0, 1)) * Transform::translate(Vec3(d, -d, 0.5f * d))).matrix());
    Vec3 p = t.inverse().point(t.point(Vec3(1, 2, 3)));
    EXPECT_NEAR(p.x, 1, 1e-6 * d);
    Vec3 o = t.inverse().point(t.point(Vec3(0.0f)));
    EXPECT_TRUE(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z));
  }
  Matrix4 m = Matrix4::identity(), inv;
  m.m[0][3] = 1e25;
  ASSERT_TRUE(invert(m, inv));
  EXPECT_EQ(inv.m[0][3], -1e25);
  EXPECT_EQ(inv.m[0][0], 1);
}

TEST(Transform, SingularAndNonFiniteMatricesAreRefused) {
  Matrix4 m = Matrix4::identity(), inv;
  m.m[2][2] = 0;
  EXPECT_FALSE(invert(m, inv));
  m = Matrix4::identity();
  m.m[1][1] = 1e-20;  // small against the other axes
  EXPECT_FALSE(invert(m, inv));
  m = Matrix4::identity();
  m.m[0][3] = INFINITY;
  EXPECT_FALSE(invert(m, inv));
  // Uniformly tiny is not singular: it scales.
  m = Matrix4::identity();
  for (int i = 0; i < 3; ++i) m.m[i][i] = 1e-20;
  ASSERT_TRUE(invert(m, inv));
  EXPECT_DOUBLE_EQ(inv.m[1][1], 1e20);
  // A projective matrix is inverted as a whole.
  m = Matrix4::identity();
  m.m[3][2] = 1;
  m.m[3][3] = 0;
  m.m[2][3] = 1;
  m.m[2][2] = 0;
  ASSERT_TRUE(invert(m, inv));
  Matrix4 id = m * inv;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(id.m[i][j], i == j ? 1 : 0, 1e-12);
}

TEST(Transform, LookAtTakesTheDirectionOfUpWhateverItsLength) {
  // A short up vector is a direction like any other; only a zero one, or one along the view,
  // has none.
  Transform unit = Transform::look_at(Vec3(1, 2, 3), Vec3(0, 0, 0), Vec3(0, 1, 0));
  for (float s : {1e-20f, 1e-6f, 1e20f}) {
    Transform t = Transform::look_at(Vec3(1, 2, 3), Vec3(0, 0, 0), Vec3(0, s, 0));
    for (Vec3 v : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}) {
      Vec3 a = t.vector(v), b = unit.vector(v);
      EXPECT_NEAR(a.x, b.x, 1e-6f) << s;
      EXPECT_NEAR(a.y, b.y, 1e-6f) << s;
      EXPECT_NEAR(a.z, b.z, 1e-6f) << s;
    }
  }
  EXPECT_THROW(Transform::look_at(Vec3(1, 2, 3), Vec3(0.0f), Vec3(0.0f)), std::domain_error);
  EXPECT_THROW(Transform::look_at(Vec3(1, 2, 3), Vec3(0.0f), Vec3(1e-20f, 2e-20f, 3e-20f)), std::domain_error);
}

}  // namespace
}  // namespace tray
