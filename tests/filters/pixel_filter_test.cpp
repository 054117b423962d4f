// Pixel filters: each kind's shape, the sampled offsets against their density (chi-square),
// and the weights, which make the samples' mean the normalised filter's.
#include "filters/pixel_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/rng.h"
#include "stats/chi2.h"

namespace tray {
namespace {

FilterDesc desc(FilterKind kind, float rx, float ry) {
  FilterDesc d;
  d.kind = kind;
  d.radius = Vec2(rx, ry);
  return d;
}

// Every kind at its default radius, a wider box and an anisotropic Gaussian.
std::vector<FilterDesc> filters() {
  std::vector<FilterDesc> out;
  for (FilterKind k : {FilterKind::kBox, FilterKind::kTriangle, FilterKind::kGaussian, FilterKind::kMitchell, FilterKind::kLanczos})
    out.push_back(desc(k, default_filter_radius(k), default_filter_radius(k)));
  out.push_back(desc(FilterKind::kBox, 1.3f, 0.7f));
  FilterDesc g = desc(FilterKind::kGaussian, 2.5f, 1.0f);
  g.sigma = 0.8f;
  out.push_back(g);
  return out;
}

std::string name(const FilterDesc& d) {
  return std::string(filter_name(d.kind)) + " " + std::to_string(d.radius.x) + "x" + std::to_string(d.radius.y);
}

// The integral of g over [a, b] by the midpoint rule.
double integrate(const std::function<double(double)>& g, double a, double b, int steps = 4000) {
  double h = (b - a) / steps, s = 0;
  for (int i = 0; i < steps; ++i) s += g(a + (i + 0.5) * h);
  return s * h;
}

TEST(PixelFilter, ShapesAreThoseOfPbrt) {
  FilterDesc d;
  d.kind = FilterKind::kTriangle;
  EXPECT_FLOAT_EQ(filter_1d(d, 2, 0), 2);
  EXPECT_FLOAT_EQ(filter_1d(d, 2, 1.5f), 0.5f);
  EXPECT_EQ(filter_1d(d, 2, 2.5f), 0);
  d.kind = FilterKind::kGaussian;
  EXPECT_NEAR(filter_1d(d, 1.5f, 1.5f), 0, 1e-7);  // lowered to end at 0
  EXPECT_NEAR(filter_1d(d, 1.5f, 0), 1 / std::sqrt(2 * M_PI * 0.25) - std::exp(-4.5) / std::sqrt(2 * M_PI * 0.25), 1e-6);
  d.kind = FilterKind::kMitchell;
  EXPECT_NEAR(filter_1d(d, 2, 0), (6 - 2.0 / 3) / 6, 1e-6);  // (6 - 2B) / 6
  EXPECT_LT(filter_1d(d, 2, 1.5f), 0);                     // the negative lobe
  EXPECT_NEAR(filter_1d(d, 2, 2), 0, 1e-7);
  d.kind = FilterKind::kLanczos;
  EXPECT_NEAR(filter_1d(d, 4, 0), 1, 1e-6);
  EXPECT_NEAR(filter_1d(d, 4, 1), 0, 1e-6);
  EXPECT_NEAR(filter_1d(d, 4, 2), 0, 1e-6);
  EXPECT_LT(filter_1d(d, 4, 1.5f), 0);
  EXPECT_EQ(filter_1d(d, 4, 4.5f), 0);
  for (FilterKind k : {FilterKind::kBox, FilterKind::kTriangle, FilterKind::kGaussian, FilterKind::kMitchell, FilterKind::kLanczos})
    EXPECT_EQ(parse_filter_kind(filter_name(k)), k);
  EXPECT_THROW(parse_filter_kind("sinc"), std::invalid_argument);
}

// The box of one pixel takes the sampler's numbers as they are, with weight 1.
TEST(PixelFilter, TheBoxOfOnePixelIsTheJitterWithinThePixel) {
  EXPECT_TRUE(PixelFilter().is_pixel_box());
  EXPECT_TRUE(PixelFilter(FilterDesc{}).is_pixel_box());
  EXPECT_FALSE(PixelFilter(desc(FilterKind::kBox, 1, 0.5f)).is_pixel_box());
  PixelFilter box(desc(FilterKind::kBox, 0.5f, 0.5f));
  Pcg32 rng(3, 1);
  for (int i = 0; i < 1000; ++i) {
    Vec2 u(rng.next_float(), rng.next_float());
    PixelFilter::Sample s = box.sample(u);
    EXPECT_NEAR(s.offset.x, u.x - 0.5f, 1e-6f);
    EXPECT_NEAR(s.offset.y, u.y - 0.5f, 1e-6f);
    EXPECT_FLOAT_EQ(s.weight, 1);
  }
}

// Offsets follow pdf(): a chi-square test on a grid whose cells do not line up with the
// filter's table, the expected counts integrated from pdf() itself.
TEST(PixelFilter, OffsetsFollowTheirDensity) {
  const auto all = filters();
  for (const FilterDesc& d : all) {
    SCOPED_TRACE(name(d));
    PixelFilter f(d);
    const int bins = 19;
    const long n = 600000;
    std::vector<double> obs(size_t(bins) * bins, 0.0), expected(size_t(bins) * bins, 0.0);
    Pcg32 rng(21, 5);
    for (long i = 0; i < n; ++i) {
      Vec2 o = f.sample(Vec2(rng.next_float(), rng.next_float())).offset;
      ASSERT_TRUE(std::fabs(o.x) <= d.radius.x && std::fabs(o.y) <= d.radius.y) << o.x << " " << o.y;
      int bx = std::clamp(int((o.x + d.radius.x) / (2 * d.radius.x) * bins), 0, bins - 1);
      int by = std::clamp(int((o.y + d.radius.y) / (2 * d.radius.y) * bins), 0, bins - 1);
      obs[size_t(by) * bins + bx] += 1;
    }
    // The density is separable, pdf(x, y) = p(x) q(y): a cell's probability is the product of
    // its column's and its row's, each integrated along one axis and normalised.
    std::vector<double> px(bins), py(bins);
    double sx = 0, sy = 0;
    for (int b = 0; b < bins; ++b) {
      double hx = 2.0 * d.radius.x / bins, hy = 2.0 * d.radius.y / bins;
      px[size_t(b)] = integrate([&](double x) { return f.pdf(Vec2(float(x), 0)); }, -d.radius.x + b * hx, -d.radius.x + (b + 1) * hx);
      py[size_t(b)] = integrate([&](double y) { return f.pdf(Vec2(0, float(y))); }, -d.radius.y + b * hy, -d.radius.y + (b + 1) * hy);
      sx += px[size_t(b)];
      sy += py[size_t(b)];
    }
    for (int by = 0; by < bins; ++by)
      for (int bx = 0; bx < bins; ++bx) expected[size_t(by) * bins + bx] = double(n) * px[size_t(bx)] / sx * py[size_t(by)] / sy;
    // And the density integrates to 1 over the filter's square.
    EXPECT_NEAR(integrate([&](double y) { return integrate([&](double x) { return f.pdf(Vec2(float(x), float(y))); }, -d.radius.x, d.radius.x, 400); },
                          -d.radius.y, d.radius.y, 400),
                1.0, 2e-3);
    auto r = stats::chi2_test(obs, expected, stats::sidak(0.01, int(all.size())));
    EXPECT_TRUE(r.passed) << r.message;
  }
}

// The weights make the samples' mean of any g(offset) the integral of g times the normalised
// filter, within five standard errors estimated from the same samples; and they are negative
// exactly where the filter is.
TEST(PixelFilter, WeightsGiveTheNormalisedFiltersMean) {
  for (const FilterDesc& d : filters()) {
    SCOPED_TRACE(name(d));
    PixelFilter f(d);
    auto g = [](Vec2 o) { return 1.0 + 0.5 * o.x + o.x * o.x + 0.25 * o.y * o.y * o.y * o.y; };
    double expected = integrate(
        [&](double y) {
          return integrate([&](double x) { return f.normalized(Vec2(float(x), float(y))) * g(Vec2(float(x), float(y))); }, -d.radius.x,
                           d.radius.x, 800);
        },
        -d.radius.y, d.radius.y, 800);
    EXPECT_NEAR(integrate([&](double x) { return f.normalized(Vec2(float(x), 0)) / f.normalized(Vec2(0, 0)); }, -d.radius.x, d.radius.x) *
                    integrate([&](double y) { return f.normalized(Vec2(0, float(y))); }, -d.radius.y, d.radius.y),
                1.0, 1e-4);
    const long n = 400000;
    double sum = 0, sum2 = 0, weights = 0;
    int wrong_sign = 0;
    Pcg32 rng(8, 2);
    for (long i = 0; i < n; ++i) {
      PixelFilter::Sample s = f.sample(Vec2(rng.next_float(), rng.next_float()));
      double v = s.weight * g(s.offset);
      sum += v;
      sum2 += v * v;
      weights += s.weight;
      float fx = f.normalized(s.offset);
      wrong_sign += (s.weight < 0) != (fx < 0);
    }
    double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, expected, 5 * se + 1e-6);
    EXPECT_EQ(wrong_sign, 0);
    if (d.kind == FilterKind::kBox) {
      EXPECT_EQ(weights, double(n));  // boxes weigh every sample 1
    }
  }
}

}  // namespace
}  // namespace tray
