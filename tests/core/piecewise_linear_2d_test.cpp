// The bilinear warp (core/piecewise_linear_2d.h): its samples follow its density (chi-square on
// a grid of the unit square), invert undoes sample, and parameters interpolate the slices.
#include <gtest/gtest.h>

#include <cmath>

#include "core/piecewise_linear_2d.h"
#include "core/rng.h"
#include "stats/chi2.h"

namespace tray {
namespace {

// A bumpy positive function on the grid of nx x ny nodes, different in each slice.
std::vector<float> bumps(int nx, int ny, int slices) {
  std::vector<float> v;
  for (int s = 0; s < slices; ++s)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = double(i) / (nx - 1), y = double(j) / (ny - 1);
        v.push_back(float(0.05 + std::exp(-20 * ((x - 0.3 - 0.2 * s) * (x - 0.3 - 0.2 * s) + (y - 0.6) * (y - 0.6))) + (i == 3 && j == 2 ? 3 : 0)));
      }
  return v;
}

// Pearson's test of n samples of the warp at `param` against its density integrated over a
// 24 x 24 grid of cells (midpoint rule on 8 x 8 points a cell).
void expect_fits(const PiecewiseLinear2D& w, std::vector<float> param, double significance, const char* what) {
  constexpr int kCells = 24, kSub = 8;
  constexpr long kSamples = 300000;
  std::vector<double> observed(kCells * kCells, 0), expected(kCells * kCells, 0);
  Pcg32 rng(5, 7);
  for (long i = 0; i < kSamples; ++i) {
    const auto s = w.sample(Vec2(rng.next_float(), rng.next_float()), param);
    ASSERT_GE(s.p.x, 0.0f);
    ASSERT_LE(s.p.x, 1.0f);
    ASSERT_GE(s.p.y, 0.0f);
    ASSERT_LE(s.p.y, 1.0f);
    ASSERT_NEAR(s.pdf, w.eval(s.p, param), 1e-3f * s.pdf) << what;
    const int cx = std::min(int(s.p.x * kCells), kCells - 1), cy = std::min(int(s.p.y * kCells), kCells - 1);
    observed[size_t(cy * kCells + cx)] += 1;
  }
  double total = 0;
  for (int cy = 0; cy < kCells; ++cy)
    for (int cx = 0; cx < kCells; ++cx) {
      double sum = 0;
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b)
          sum += w.eval(Vec2(float((cx + (a + 0.5) / kSub) / kCells), float((cy + (b + 0.5) / kSub) / kCells)), param);
      expected[size_t(cy * kCells + cx)] = sum / (kSub * kSub) / (kCells * kCells) * kSamples;
      total += expected[size_t(cy * kCells + cx)];
    }
  EXPECT_NEAR(total, double(kSamples), 2e-3 * kSamples) << what << ": the density integrates to 1";
  const auto r = stats::chi2_test(observed, expected, significance);
  EXPECT_TRUE(r.passed) << what << ": " << r.message;
}

TEST(PiecewiseLinear2D, SamplesFollowTheDensity) {
  const double significance = stats::sidak(0.01, 4);
  PiecewiseLinear2D plain(bumps(9, 7, 1), 9, 7, {}, true);
  expect_fits(plain, {}, significance, "no parameter");
  // Two parameters of 2 and 3 values: at a node, and between nodes of both.
  PiecewiseLinear2D conditional(bumps(9, 7, 6), 9, 7, {{0.0f, 1.0f}, {0.0f, 0.5f, 2.0f}}, true);
  expect_fits(conditional, {0.0f, 0.5f}, significance, "at a node");
  expect_fits(conditional, {0.3f, 1.2f}, significance, "between nodes");
  expect_fits(conditional, {-4.0f, 9.0f}, significance, "beyond the nodes");
}

TEST(PiecewiseLinear2D, InvertUndoesSample) {
  PiecewiseLinear2D w(bumps(9, 7, 6), 9, 7, {{0.0f, 1.0f}, {0.0f, 0.5f, 2.0f}}, true);
  Pcg32 rng(3, 9);
  for (int i = 0; i < 20000; ++i) {
    const std::vector<float> param{rng.next_float() * 1.2f - 0.1f, rng.next_float() * 2.2f - 0.1f};
    const Vec2 u(rng.next_float(), rng.next_float());
    const auto s = w.sample(u, param);
    const auto back = w.invert(s.p, param);
    EXPECT_NEAR(back.p.x, std::clamp(u.x, 1e-7f, 1 - 1e-7f), 2e-4f) << i;
    EXPECT_NEAR(back.p.y, std::clamp(u.y, 1e-7f, 1 - 1e-7f), 2e-4f) << i;
    EXPECT_NEAR(back.pdf, s.pdf, 1e-3f * s.pdf) << i;
  }
}

TEST(PiecewiseLinear2D, ParametersInterpolateTheSlices) {
  // Unnormalised grids return the data: at a parameter's node the slice's values, between two
  // nodes the linear blend, for each channel.
  std::vector<float> data;
  for (int s = 0; s < 3; ++s)
    for (int n = 0; n < 4; ++n)
      for (int c = 0; c < 2; ++c) data.push_back(float(10 * s + n + 100 * c));
  PiecewiseLinear2D w(data, 2, 2, {{1.0f, 2.0f, 4.0f}}, false, 2);
  float out[2];
  w.eval(Vec2(1, 1), std::vector<float>{2.0f}, out);
  EXPECT_FLOAT_EQ(out[0], 13);
  EXPECT_FLOAT_EQ(out[1], 113);
  w.eval(Vec2(0.5f, 0), std::vector<float>{3.0f}, out);  // between slices 1 and 2, between nodes 0 and 1
  EXPECT_FLOAT_EQ(out[0], 15.5f);
  EXPECT_FLOAT_EQ(out[1], 115.5f);
  EXPECT_FLOAT_EQ(w.eval(Vec2(0, 0), std::vector<float>{100.0f}), 20);  // beyond the last node
}

TEST(PiecewiseLinear2D, BadGridsAreRejected) {
  EXPECT_THROW(PiecewiseLinear2D(std::vector<float>(4, 1), 1, 4, {}, true), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear2D(std::vector<float>(5, 1), 2, 2, {}, true), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear2D(std::vector<float>(4, 0), 2, 2, {}, true), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear2D(std::vector<float>{1, -1, 1, 1}, 2, 2, {}, true), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear2D(std::vector<float>(8, 1), 2, 2, {{1.0f, 1.0f}}, true), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear2D(std::vector<float>{1, 1, std::nanf(""), 1}, 2, 2, {}, false), std::invalid_argument);
}

}  // namespace
}  // namespace tray
