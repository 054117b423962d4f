// Piecewise-constant distributions for importance sampling tabulated functions
// (pbrt-v4 sec. A.4.2 and A.4.3): a 1D distribution over [0, 1) from n non-negative values, and
// a 2D one over [0, 1)^2 as a marginal over rows times a conditional within each row.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.h"

namespace tray {

// The index of the first of the n sorted values above x (std::upper_bound), n >= 1, by a
// binary search whose steps are selects rather than branches: where each step's comparison is
// a coin toss (a pixel filter's offsets), branches mispredict half of them; where the same
// cells come up again and again, branches that run ahead win.
template <typename T>
size_t first_above(const T* v, size_t n, T x) {
  const T* base = v;
  while (n > 1) {
    const size_t half = n / 2;
    base = base[half] <= x ? base + half : base;
    n -= half;
  }
  return size_t(base - v) + (*base <= x);
}

class Distribution1D {
 public:
  Distribution1D() = default;
  explicit Distribution1D(std::span<const float> f);

  size_t size() const { return m_pdf.size(); }
  double integral() const { return m_integral; }  // of the step function over [0, 1)
  // A continuous sample in [0, 1) with density pdf = f(x) / integral; also its cell.
  float sample(float u, float& pdf, size_t& cell) const;
  float pdf(float x) const;
  float cell_pdf(size_t i) const { return m_pdf[i]; }  // the density over cell i
  // The cumulative table, n + 1 values from 0 to 1, and the first index k with cdf[k] > u (as
  // std::upper_bound over the whole table; n + 1 when there is none).
  std::span<const double> cdf() const { return m_cdf; }
  size_t upper_index(double u) const;

 private:
  // Each cell's density f / integral (1 everywhere when f is all zero), computed once: the
  // samples and densities of environment maps read it at every path vertex, where a division
  // in double precision took as long as the rest of the lookup.
  std::vector<float> m_pdf;
  std::vector<double> m_cdf;  // size n + 1, cdf[n] == 1
  // A guide table (Chen and Asau 1974, "On generating random variates from an empirical
  // distribution"): guide[j] is upper_index(j / m) for j = 0..m, m a power of two. A u in
  // [j / m, (j + 1) / m) has its index between guide[j] and guide[j + 1], a range of about one
  // cell, so a search touches one or two lines of the cdf instead of log2(n) of them: on
  // environment maps those loads missed the caches. m = 0 without a table.
  std::vector<uint32_t> m_guide;
  double m_guide_scale = 0;  // m
  double m_integral = 0;
};

class Distribution2D {
 public:
  Distribution2D() = default;
  // f is row-major, width x height; rows run along v, columns along u.
  Distribution2D(std::span<const float> f, int width, int height);

  // A point in [0, 1)^2 with density pdf (with respect to area in the unit square).
  Vec2 sample(Vec2 u, float& pdf) const;
  float pdf(Vec2 p) const;
  double integral() const { return m_marginal.integral(); }

 private:
  std::vector<Distribution1D> m_rows;
  Distribution1D m_marginal;
  int m_height = 0;
};

}  // namespace tray
