// Checks shared by the tests of the volumetric path tracer: chords through balls of medium, a
// film's agreement with the expected value of every pixel within its noise, and the same bits
// for any thread count.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/ray.h"
#include "render/film.h"
#include "test_util.h"

namespace tray::test {

// The length of the chord that ray r cuts through the sphere (c, R), or 0.
inline double chord(const Ray& r, Vec3 c, double radius) {
  const double ox = r.o.x - c.x, oy = r.o.y - c.y, oz = r.o.z - c.z;
  const double dd = double(r.d.x) * r.d.x + double(r.d.y) * r.d.y + double(r.d.z) * r.d.z;
  const double b = ox * r.d.x + oy * r.d.y + oz * r.d.z;
  const double disc = b * b - dd * (ox * ox + oy * oy + oz * oz - radius * radius);
  return disc > 0 ? 2 * std::sqrt(disc / dd) : 0;
}

// Expects the film to agree with expected(x, y, c), the expected value of each pixel and
// channel: the mean over the pixels of the differences lies within 5 standard errors of 0, and
// that standard error is below `power` times the mean expected value (the test can see an error
// that large).
template <typename F>
void expect_film_matches(const Film& film, F expected, double power) {
  for (int c = 0; c < 3; ++c) {
    std::vector<double> diff;
    double expected_sum = 0;
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) {
        const double e = expected(x, y, c);
        diff.push_back(pixel_mean(film, x, y, c) - e);
        expected_sum += e;
      }
    auto [m, se] = mean_se(diff);
    EXPECT_NEAR(m, 0.0, 5 * se) << "channel " << c << ", standard error " << se;
    EXPECT_LT(se, power * expected_sum / double(diff.size())) << "channel " << c;
  }
}

// Expects the scene to render to the same bits on one thread and on two, and not to black.
inline void expect_same_bits_on_one_and_two_threads(const std::string& json) {
  Film one = render_json(json, 1), two = render_json(json, 2);
  double total = 0;
  for (int y = 0; y < one.height(); ++y)
    for (int x = 0; x < one.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(pixel_mean(one, x, y, c), pixel_mean(two, x, y, c)) << x << "," << y;
        total += pixel_mean(one, x, y, c);
      }
  EXPECT_GT(total, 0);
}

}  // namespace tray::test
