// Goniometric and projection lights: the texel each direction finds, what they send to a point,
// and their power against the solid angles they cover.
#include <gtest/gtest.h>

#include <cmath>

#include "core/math.h"
#include "core/warp.h"
#include "lights/image_point_light.h"

namespace tray {
namespace {

// An image of w x h texels whose value is given by f(x, y) (row 0 at the top).
std::shared_ptr<const std::vector<Rgb>> image(int w, int h, auto f) {
  auto t = std::make_shared<std::vector<Rgb>>(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) (*t)[size_t(y) * size_t(w) + size_t(x)] = f(x, y);
  return t;
}

TEST(ImagePointLight, GoniometricLightsLookUpTheirEqualAreaMap) {
  ImagePointLight l;
  l.kind = ImagePointLight::Kind::kGoniometric;
  l.width = l.height = 4;
  // The map's centre holds the frame's +z, its corners -z.
  l.texels = image(4, 4, [](int x, int y) { return Rgb(x >= 1 && x <= 2 && y >= 1 && y <= 2 ? 8.0f : 1.0f); });
  l.scale = Rgb(0.5f);
  EXPECT_EQ(l.intensity_toward(Vec3(0, 0, 1)), Rgb(4.0f));
  EXPECT_EQ(l.intensity_toward(Vec3(0, 0, -1)), Rgb(0.5f));
  const Vec2 st = sphere_to_square_equal_area(normalize(Vec3(1, 0.3f, -0.2f)));
  const int x = std::min(int(st.x * 4), 3), y = std::min(int(st.y * 4), 3);
  EXPECT_EQ(l.intensity_toward(normalize(Vec3(1, 0.3f, -0.2f))).r, (*l.texels)[size_t(y * 4 + x)].r * 0.5f);
  // Each texel covers 4 pi / 16 sr: power = 0.5 (4 x 8 + 12 x 1) 4 pi / 16.
  EXPECT_NEAR(l.power(), 0.5 * 44 * 4 * kPiD / 16, 1e-9);
  EXPECT_EQ(l.max_intensity(), Rgb(4.0f));
  // Sent to a point 2 units away along the light's -x: the intensity that way over r^2.
  l.p = Vec3(0.0f);
  auto s = l.sample_li(Vec3(-2, 0, 0), Vec2(0, 0));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->L, l.intensity_toward(Vec3(-1, 0, 0)) / 4.0f);
  EXPECT_TRUE(s->delta);
  EXPECT_EQ(s->wi, Vec3(1, 0, 0));
}

TEST(ImagePointLight, ProjectionLightsFillTheirWindowOnly) {
  ImagePointLight l;
  l.kind = ImagePointLight::Kind::kProjection;
  l.width = 4, l.height = 2;
  l.texels = image(4, 2, [](int x, int y) { return Rgb(float(x + 4 * y), 1, 0); });
  l.window_x = 2, l.window_y = 1;  // fov 90 across the shorter side of a 2:1 image
  EXPECT_EQ(l.intensity_toward(normalize(Vec3(0.1f, 0.1f, 1))).r, 6.0f);    // (s, t) = (0.525, 0.55): texel (2, 1)
  EXPECT_EQ(l.intensity_toward(normalize(Vec3(1.9f, 0.9f, 1))).r, 7.0f);    // texel (3, 1)
  EXPECT_EQ(l.intensity_toward(normalize(Vec3(-1.9f, -0.9f, 1))).r, 0.0f);  // texel (0, 0): t = 0 is row 0, as pbrt
  EXPECT_TRUE(l.intensity_toward(normalize(Vec3(2.1f, 0, 1))).is_black());  // beyond the window
  EXPECT_TRUE(l.intensity_toward(Vec3(0, 0, -1)).is_black());               // behind the light
  // A uniform square window of 90 degrees: its solid angle, 4 asin(sin^2 45 degrees) = 2 pi / 3.
  ImagePointLight u = l;
  u.width = u.height = 64;
  u.window_x = u.window_y = 1;
  u.texels = image(64, 64, [](int, int) { return Rgb(1.0f); });
  u.scale = Rgb(3.0f);
  EXPECT_NEAR(u.power(), 3 * 2 * kPiD / 3, 1e-3);
}

}  // namespace
}  // namespace tray
