// Anisotropic microfacets follow the surface's dp/du: the same rough conductor on a quad whose
// parametrisation is turned by 90 degrees, with its two roughnesses exchanged, is the same
// surface and renders the same image up to noise; with them not exchanged it does not.
#include <gtest/gtest.h>
#include <fmt/core.h>

#include <cmath>

#include "test_util.h"

namespace tray {
namespace {

using test::render_json;

// A 4x4 quad in z = 0 (normal +z), its u edge along `edge_u`, seen from above at a slant and
// lit by a small sphere; conductor roughnesses (ru, rv) along u and v.
std::string scene(const char* corner, const char* edge_u, const char* edge_v, double ru, double rv) {
  return fmt::format(R"({{
    "render": {{"resolution": [32, 32], "spp": 64, "max_depth": 2, "seed": 5}},
    "camera": {{"fov": 50, "look_at": {{"eye": [0, -3, 3], "target": [0, 0, 0], "up": [0, 0, 1]}}}},
    "materials": [{{"name": "metal", "type": "conductor", "metal": "Al", "roughness_u": {}, "roughness_v": {}}},
                  {{"name": "lamp", "type": "lambertian", "albedo": 0}}],
    "shapes": [{{"type": "quad", "corner": {}, "edge_u": {}, "edge_v": {}, "material": "metal"}},
               {{"type": "sphere", "center": [0, 2, 1.5], "radius": 0.3, "material": "lamp", "emission": {{"radiance": 30}}}}]
  }})", ru, rv, corner, edge_u, edge_v);
}

// The per-pixel luminance mean and the variance of that mean, from the film's sums.
struct PixelEstimate {
  double mean, var;
};
PixelEstimate estimate(const Film& f, int x, int y) {
  const FilmPixel& p = f.at(x, y);
  double n = double(p.count);
  double m = (0.2126 * p.sum[0].value() + 0.7152 * p.sum[1].value() + 0.0722 * p.sum[2].value()) / n;
  return {m, std::max(0.0, (p.sum_sq.value() - n * m * m) / (n - 1)) / n};
}

// The mean over pixels of (a - b)^2 / (var a + var b): about 1 when the two films estimate the
// same image (each term about a chi-square variable of one degree), much more when they do not.
double mean_squared_z(const Film& a, const Film& b, int& pixels) {
  double sum = 0;
  pixels = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      PixelEstimate ea = estimate(a, x, y), eb = estimate(b, x, y);
      if (ea.var + eb.var <= 0) continue;
      double d = ea.mean - eb.mean;
      sum += d * d / (ea.var + eb.var);
      ++pixels;
    }
  return sum / pixels;
}

TEST(Anisotropy, RoughnessFollowsTheSurfaceParametrisation) {
  // Quad A runs u along +x; quad B covers the same square with u along +y and v along -x, so
  // its normal is +z too. B with (rv, ru) is A with (ru, rv) turned into B's frame.
  const char* corner_a = "[-2, -2, 0]";
  const char* corner_b = "[2, -2, 0]";
  Film a = render_json(scene(corner_a, "[4, 0, 0]", "[0, 4, 0]", 0.01, 0.4));
  Film b = render_json(scene(corner_b, "[0, 4, 0]", "[-4, 0, 0]", 0.4, 0.01));
  Film c = render_json(scene(corner_b, "[0, 4, 0]", "[-4, 0, 0]", 0.01, 0.4));
  int n = 0;
  double same = mean_squared_z(a, b, n);
  ASSERT_GT(n, 500);
  // The mean of n chi-square(1) variables has standard deviation sqrt(2 / n); the variances are
  // estimated from 64 samples, which widens it, hence 6 of them and a margin of 0.15.
  EXPECT_LT(same, 1.15 + 6 * std::sqrt(2.0 / n)) << "the same surface renders differently";
  int m = 0;
  double turned = mean_squared_z(a, c, m);
  EXPECT_GT(turned, 10.0) << "turning the parametrisation does not turn the highlight";
}

}  // namespace
}  // namespace tray
