// Piecewise-constant distributions: the search they sample by, chi-square fits of their cells
// against the tabulated function, and their densities at the points they return.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include "core/distribution.h"
#include "core/math.h"
#include "core/rng.h"
#include "stats/chi2.h"

namespace tray {
namespace {

// Chi-square of the cells' counts from `samples` draws against samples f_i / sum f, over the
// cells of nonzero f, at significance 1e-4.
void expect_counts_fit(const std::vector<float>& f, const std::vector<double>& count, int samples) {
  double sum = 0;
  for (float v : f) sum += v;
  double chi2 = 0;
  int dof = -1;
  for (size_t i = 0; i < f.size(); ++i) {
    if (f[i] == 0) continue;
    const double expected = samples * f[i] / sum;
    chi2 += (count[i] - expected) * (count[i] - expected) / expected;
    ++dof;
  }
  EXPECT_GT(stats::chi2_survival(chi2, dof), 1e-4) << chi2 << " with " << dof << " degrees of freedom";
}

// first_above is std::upper_bound: on sorted values with runs of equal ones, for x below, at,
// between and above them.
TEST(Distribution, FirstAboveIsUpperBound) {
  Pcg32 rng(3, 5);
  for (int trial = 0; trial < 2000; ++trial) {
    const size_t n = 1 + rng.next_below(trial < 1000 ? 9 : 300);
    std::vector<double> v(n);
    double x = rng.next_float();
    for (double& e : v) {
      if (rng.next_float() < 0.6f) x += rng.next_float();  // else a repeat of the last value
      e = x;
    }
    std::vector<double> probes = {v.front() - 1, v.back() + 1};
    for (size_t i = 0; i < n; ++i) probes.insert(probes.end(), {v[i], v[i] + 0.25 * rng.next_float()});
    for (double p : probes)
      ASSERT_EQ(first_above(v.data(), n, p), size_t(std::upper_bound(v.begin(), v.end(), p) - v.begin())) << n << " " << p;
    // The same in single precision (mesh lights' and pixel filters' tables).
    std::vector<float> vf(v.begin(), v.end());
    for (double p : probes) {
      const float pf = float(p);
      ASSERT_EQ(first_above(vf.data(), n, pf), size_t(std::upper_bound(vf.begin(), vf.end(), pf) - vf.begin())) << n << " " << pf;
    }
  }
}

// The guide table's search is std::upper_bound over the whole cdf: for tables of every size
// (powers of two and not, runs of zero cells, one large cell among tiny ones), at each cdf
// value, the floats beside it, the table's boundaries j / m, random numbers, and outside [0, 1).
TEST(Distribution, GuidedSearchIsUpperBound) {
  Pcg32 rng(11, 13);
  for (int trial = 0; trial < 600; ++trial) {
    const size_t n = 1 + rng.next_below(trial < 300 ? 40 : 3000);
    std::vector<float> f(n);
    for (float& v : f) {
      const float r = rng.next_float();
      v = r < 0.3f ? 0.0f : r < 0.35f ? 1e4f * rng.next_float() : rng.next_float();
    }
    const Distribution1D d(f);
    const auto cdf = d.cdf();
    ASSERT_EQ(cdf.size(), n + 1);
    std::vector<double> probes = {-0.5, -0.0, 0.0, 1.0, 1.5, double(kOneMinusEpsilon)};
    for (double c : cdf) {
      const float cf = float(c);
      probes.insert(probes.end(), {c, double(cf), double(std::nextafter(cf, 0.0f)), double(std::nextafter(cf, 1.0f))});
    }
    const size_t m = std::bit_ceil(n);
    for (size_t j = 0; j <= m; ++j) probes.push_back(double(j) / double(m));
    for (int k = 0; k < 200; ++k) probes.push_back(double(rng.next_float()));
    for (double u : probes)
      ASSERT_EQ(d.upper_index(u), size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin())) << n << " " << u;
  }
}

// The cells of n samples against n f_i / sum f: chi-square at significance 1e-4; zero cells
// are never drawn, and the density at each point returned is f of its cell over the integral.
TEST(Distribution, OneDimensionalSamplesFollowTheFunction) {
  const std::vector<float> f = {0.5f, 0, 2, 1, 0, 0, 3.5f, 0.25f, 1, 0, 4, 0.75f};
  const Distribution1D d(f);
  double sum = 0;
  for (float v : f) sum += v;
  EXPECT_NEAR(d.integral(), sum / double(f.size()), 1e-12);
  const int samples = 200000;
  std::vector<double> count(f.size(), 0);
  Pcg32 rng(11, 2);
  for (int s = 0; s < samples; ++s) {
    float pdf;
    size_t cell;
    const float x = d.sample(rng.next_float(), pdf, cell);
    ASSERT_LT(cell, f.size());
    ASSERT_GE(x, float(cell) / float(f.size()));
    ASSERT_LE(x, float(cell + 1) / float(f.size()));
    ASSERT_GT(f[cell], 0) << "a zero cell was drawn";
    EXPECT_FLOAT_EQ(pdf, float(double(f[cell]) / d.integral()));
    EXPECT_FLOAT_EQ(d.pdf(std::min(x, 0.99999f)), pdf);
    count[cell] += 1;
  }
  expect_counts_fit(f, count, samples);
}

// Every u of the sampler's grid (multiples of 2^-24) lands in a cell of nonzero value, even
// next to runs of zero cells and at the ends.
TEST(Distribution, NoNumberReachesAZeroCell) {
  const std::vector<float> f = {0, 0, 1, 0, 0, 0, 2, 0};
  const Distribution1D d(f);
  for (uint32_t k = 0; k < (1u << 24); k += 4099) {
    float pdf;
    size_t cell;
    d.sample(float(k) * 0x1p-24f, pdf, cell);
    ASSERT_GT(f[cell], 0) << k;
  }
  for (float u : {0.0f, 0x1p-24f, 1.0f / 3, 0.999999940f}) {
    float pdf;
    size_t cell;
    d.sample(u, pdf, cell);
    EXPECT_GT(f[cell], 0) << u;
  }
}

// A 4 x 3 table: chi-square of the 2D cells, and the density returned equals pdf() there.
TEST(Distribution, TwoDimensionalSamplesFollowTheTable) {
  const int w = 4, h = 3;
  const std::vector<float> f = {1, 2, 0, 3, 0.5f, 0, 0, 1, 4, 1, 2, 0.5f};
  const Distribution2D d(f, w, h);
  double sum = 0;
  for (float v : f) sum += v;
  const int samples = 200000;
  std::vector<double> count(f.size(), 0);
  Pcg32 rng(5, 9);
  for (int s = 0; s < samples; ++s) {
    float pdf;
    const Vec2 p = d.sample(Vec2(rng.next_float(), rng.next_float()), pdf);
    const int x = std::min(int(p.x * w), w - 1), y = std::min(int(p.y * h), h - 1);
    ASSERT_GT(f[size_t(y * w + x)], 0) << "a zero cell was drawn";
    EXPECT_NEAR(pdf, f[size_t(y * w + x)] / (sum / (w * h)), 1e-4f);
    EXPECT_NEAR(d.pdf(p), pdf, 1e-5f * pdf);
    count[size_t(y * w + x)] += 1;
  }
  expect_counts_fit(f, count, samples);
}

}  // namespace
}  // namespace tray
