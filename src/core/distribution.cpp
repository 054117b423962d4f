#include "core/distribution.h"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/math.h"

namespace tray {

Distribution1D::Distribution1D(std::span<const float> f) : m_pdf(f.size()), m_cdf(f.size() + 1, 0.0) {
  const size_t n = f.size();
  for (size_t i = 0; i < n; ++i) m_cdf[i + 1] = m_cdf[i] + double(std::max(f[i], 0.0f)) / double(n);
  m_integral = m_cdf[n];
  for (size_t i = 0; i < n; ++i) m_pdf[i] = m_integral > 0 ? float(double(f[i]) / m_integral) : 1.0f;
  if (m_integral > 0) {
    for (size_t i = 1; i <= n; ++i) m_cdf[i] /= m_integral;
  } else {
    // All zero: sample uniformly so that callers never divide by zero.
    for (size_t i = 1; i <= n; ++i) m_cdf[i] = double(i) / double(n);
  }
  m_cdf[n] = 1.0;
  // j / m and u m are exact in double for a power of two m, so the cell j = floor(u m) of a
  // float u is that of the table's boundaries.
  if (n + 1 < size_t(UINT32_MAX)) {
    const size_t m = std::bit_ceil(n);
    m_guide.resize(m + 1);
    m_guide_scale = double(m);
    for (size_t j = 0; j <= m; ++j)
      m_guide[j] = uint32_t(std::upper_bound(m_cdf.begin(), m_cdf.end(), double(j) / double(m)) - m_cdf.begin());
  }
}

size_t Distribution1D::upper_index(double u) const {
  if (m_guide_scale > 0 && u >= 0 && u < 1) {
    const size_t j = size_t(u * m_guide_scale);
    // cdf[k] <= j / m <= u for every k below guide[j]; cdf[guide[j + 1]] > (j + 1) / m > u.
    const auto lo = m_cdf.begin() + m_guide[j], hi = m_cdf.begin() + m_guide[j + 1];
    return size_t(std::upper_bound(lo, hi, u) - m_cdf.begin());
  }
  return size_t(std::upper_bound(m_cdf.begin(), m_cdf.end(), u) - m_cdf.begin());
}

float Distribution1D::sample(float u, float& pdf, size_t& cell) const {
  const size_t n = m_pdf.size();
  // The last cell whose cdf does not exceed u.
  size_t i = upper_index(double(u));
  i = std::clamp<size_t>(i, 1, n) - 1;
  while (i + 1 < n && m_cdf[i + 1] - m_cdf[i] == 0 && double(u) >= m_cdf[i + 1]) ++i;
  cell = i;
  double width = m_cdf[i + 1] - m_cdf[i];
  double t = width > 0 ? (double(u) - m_cdf[i]) / width : 0.5;
  pdf = m_pdf[i];
  float x = float((double(i) + std::clamp(t, 0.0, 1.0)) / double(n));
  return std::min(x, kOneMinusEpsilon);
}

float Distribution1D::pdf(float x) const {
  return m_pdf[size_t(cell_index(x, int(m_pdf.size())))];
}

Distribution2D::Distribution2D(std::span<const float> f, int width, int height) : m_height(height) {
  std::vector<float> row_integrals(static_cast<size_t>(height));
  m_rows.reserve(size_t(height));
  for (int y = 0; y < height; ++y) {
    m_rows.emplace_back(f.subspan(size_t(y) * size_t(width), size_t(width)));
    row_integrals[size_t(y)] = float(m_rows.back().integral());
  }
  m_marginal = Distribution1D(row_integrals);
}

Vec2 Distribution2D::sample(Vec2 u, float& pdf) const {
  float pv, pu;
  size_t row, col;
  float v = m_marginal.sample(u.y, pv, row);
  float x = m_rows[row].sample(u.x, pu, col);
  pdf = pv * pu;
  return {x, v};
}

float Distribution2D::pdf(Vec2 p) const {
  size_t row = size_t(cell_index(p.y, m_height));
  return m_marginal.pdf(p.y) * m_rows[row].pdf(p.x);
}

}  // namespace tray
