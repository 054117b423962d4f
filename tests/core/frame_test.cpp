// Shading frames: orthonormal and right-handed, and oriented by a tangent when one is given.
#include "core/frame.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "core/warp.h"

namespace tray {
namespace {

void expect_orthonormal(const Frame& f) {
  EXPECT_NEAR(length(f.s), 1, 1e-5f);
  EXPECT_NEAR(length(f.t), 1, 1e-5f);
  EXPECT_NEAR(dot(f.s, f.t), 0, 1e-5f);
  EXPECT_NEAR(dot(f.s, f.n), 0, 1e-5f);
  EXPECT_NEAR(dot(f.t, f.n), 0, 1e-5f);
  Vec3 c = cross(f.s, f.t);  // right-handed: s x t = n
  EXPECT_NEAR(c.x, f.n.x, 1e-5f);
  EXPECT_NEAR(c.y, f.n.y, 1e-5f);
  EXPECT_NEAR(c.z, f.n.z, 1e-5f);
}

TEST(Frame, TangentFramesFollowTheTangentInTheNormalsPlane) {
  Pcg32 rng(8, 1);
  for (int i = 0; i < 1000; ++i) {
    Vec3 n = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    Vec3 tangent = square_to_uniform_sphere(Vec2(rng.next_float(), rng.next_float())) * (1e-3f + 100 * rng.next_float());
    Frame f = Frame::from_normal_tangent(n, tangent);
    expect_orthonormal(f);
    // s is the tangent's part in the plane, normalised.
    Vec3 in_plane = tangent - n * dot(n, tangent);
    if (length(in_plane) < 1e-3f * length(tangent)) continue;
    Vec3 d = normalize(in_plane) - f.s;
    EXPECT_LT(length(d), 1e-4f) << i;
  }
  // A tangent along the normal, or none, gives the normal's own frame.
  Vec3 n = normalize(Vec3(0.2f, -0.3f, 0.9f));
  Frame a = Frame::from_normal_tangent(n, n * 3.0f), b = Frame::from_normal(n), c = Frame::from_normal_tangent(n, Vec3(0.0f));
  EXPECT_EQ(a.s.x, b.s.x);
  EXPECT_EQ(c.t.y, b.t.y);
  expect_orthonormal(a);
}

}  // namespace
}  // namespace tray
