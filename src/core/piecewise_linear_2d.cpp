#include "core/piecewise_linear_2d.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tray {

namespace {

// The largest i in [0, n - 2] for which below(i) holds (0 when none does); below must hold
// for a prefix of the indices.
template <typename F>
int find_interval(int n, const F& below) {
  int lo = 0, hi = n - 2;
  if (hi < 0) return 0;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (below(mid)) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

// t in [0, 1] where the integral from 0 of a density linear from a (at 0) to b (at 1) reaches
// `area`: a t + (b - a) t^2 / 2 = area.
float solve_linear_density(float a, float b, float area) {
  float t;
  if (std::fabs(a - b) < 1e-4f * (a + b)) t = (a + b) > 0 ? 2 * area / (a + b) : 0.0f;
  else t = (a - std::sqrt(std::max(0.0f, a * a + 2 * area * (b - a)))) / (a - b);
  return std::clamp(t, 0.0f, 1.0f);
}

// x clamped to [0, 1], NaN to 0.
float unit(float x) { return x > 0 ? std::min(x, 1.0f) : 0.0f; }

}  // namespace

PiecewiseLinear2D::PiecewiseLinear2D(std::span<const float> data, int nx, int ny, std::vector<std::vector<float>> params,
                                     bool sampleable, int channels)
    : m_nx(nx), m_ny(ny), m_channels(channels), m_params(std::move(params)) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (nx < 2 || ny < 2) fail("a grid needs at least 2 x 2 values");
  if (channels < 1 || channels > 16 || (sampleable && channels != 1)) fail("a sampled grid has one channel, others 1 to 16");
  if (m_params.size() > size_t(kMaxParams)) fail("at most 3 parameters");
  uint64_t slices = 1;
  for (const auto& values : m_params) {
    if (values.empty()) fail("a parameter needs at least one value");
    for (size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) fail("a parameter value is not finite");
      if (i > 0 && !(values[i] > values[i - 1])) fail("a parameter's values must increase");
    }
    slices *= values.size();
    if (slices > (uint64_t(1) << 32)) fail("too many slices");
  }
  m_strides.assign(m_params.size(), 0);
  uint32_t stride = 1;
  for (int d = int(m_params.size()) - 1; d >= 0; --d) {
    m_strides[size_t(d)] = stride;
    stride *= uint32_t(m_params[size_t(d)].size());
  }
  const uint64_t per_slice = uint64_t(nx) * uint64_t(ny);
  if (data.size() != slices * per_slice * uint64_t(channels)) fail("the data's size does not match the grid");
  for (float v : data)
    if (!std::isfinite(v) || (sampleable && v < 0)) fail(sampleable ? "a density value is negative or not finite" : "a value is not finite");
  m_data.assign(data.begin(), data.end());
  if (!sampleable) return;

  m_marginal.resize(size_t(slices) * size_t(ny));
  m_conditional.resize(size_t(slices * per_slice));
  std::vector<double> c(static_cast<size_t>(per_slice)), m(static_cast<size_t>(ny));
  for (size_t s = 0; s < slices; ++s) {
    float* v = m_data.data() + s * per_slice;
    // Trapezoid sums in units of the node spacing: along each row, then of the rows' totals; in
    // double until normalised, so that large values neither overflow nor lose the small ones.
    for (int j = 0; j < ny; ++j) {
      const size_t row = size_t(j) * size_t(nx);
      c[row] = 0;
      for (int i = 0; i + 1 < nx; ++i) c[row + size_t(i) + 1] = c[row + size_t(i)] + 0.5 * (double(v[row + size_t(i)]) + double(v[row + size_t(i) + 1]));
    }
    m[0] = 0;
    for (int j = 0; j + 1 < ny; ++j) m[size_t(j) + 1] = m[size_t(j)] + 0.5 * (c[size_t(j + 1) * size_t(nx) - 1] + c[size_t(j + 2) * size_t(nx) - 1]);
    const double total = m[size_t(ny) - 1];
    if (!(total > 0) || !std::isfinite(total)) fail("a slice of the density is zero everywhere");
    float* cc = m_conditional.data() + s * per_slice;
    float* mm = m_marginal.data() + s * size_t(ny);
    for (size_t k = 0; k < per_slice; ++k) {
      v[k] = float(double(v[k]) / total);
      cc[k] = float(c[k] / total);
    }
    for (size_t j = 0; j < size_t(ny); ++j) mm[j] = float(m[j] / total);
  }
}

PiecewiseLinear2D::Slices PiecewiseLinear2D::slices(std::span<const float> param) const {
  const int dims = int(m_params.size());
  if (int(param.size()) < dims) throw std::invalid_argument("PiecewiseLinear2D: too few parameters");
  uint32_t base = 0;
  std::array<float, kMaxParams> w1{};
  for (int d = 0; d < dims; ++d) {
    const auto& values = m_params[size_t(d)];
    const int n = int(values.size());
    if (n == 1) continue;
    const float x = param[size_t(d)];
    const int k = find_interval(n, [&](int i) { return values[size_t(i)] <= x; });
    float w = (x - values[size_t(k)]) / (values[size_t(k) + 1] - values[size_t(k)]);
    w1[size_t(d)] = w >= 0 ? std::min(w, 1.0f) : 0.0f;  // NaN too
    base += m_strides[size_t(d)] * uint32_t(k);
  }
  Slices s;
  for (int corner = 0; corner < (1 << dims); ++corner) {
    float w = 1;
    uint32_t index = base;
    for (int d = 0; d < dims; ++d) {
      const bool upper = (corner >> d) & 1;
      w *= upper ? w1[size_t(d)] : 1 - w1[size_t(d)];
      if (upper) index += m_strides[size_t(d)];
    }
    if (w == 0) continue;
    s.index[size_t(s.count)] = index;
    s.weight[size_t(s.count)] = w;
    ++s.count;
  }
  return s;
}

float PiecewiseLinear2D::lookup(const std::vector<float>& table, size_t stride, size_t i, const Slices& s) {
  float v = 0;
  for (int c = 0; c < s.count; ++c) v += s.weight[size_t(c)] * table[size_t(s.index[size_t(c)]) * stride + i];
  return v;
}

PiecewiseLinear2D::Point PiecewiseLinear2D::sample(Vec2 u, std::span<const float> param) const {
  const Slices s = slices(param);
  const size_t nx = size_t(m_nx), ny = size_t(m_ny), per_slice = nx * ny;
  constexpr float kLo = 1e-7f, kHi = 1 - 1e-7f;
  u = Vec2(std::clamp(unit(u.x), kLo, kHi), std::clamp(unit(u.y), kLo, kHi));

  // The row: the marginal is linear between two rows' integrals r0 and r1.
  auto marginal = [&](int j) { return lookup(m_marginal, ny, size_t(j), s); };
  const int row = find_interval(m_ny, [&](int j) { return marginal(j) < u.y; });
  const size_t row_end = size_t(row) * nx + nx - 1;
  const float r0 = lookup(m_conditional, per_slice, row_end, s), r1 = lookup(m_conditional, per_slice, row_end + nx, s);
  const float t = solve_linear_density(r0, r1, u.y - marginal(row));

  // The column, within the row interpolated at t.
  const size_t row_start = size_t(row) * nx;
  auto cdf = [&](int i) {
    return (1 - t) * lookup(m_conditional, per_slice, row_start + size_t(i), s) +
           t * lookup(m_conditional, per_slice, row_start + nx + size_t(i), s);
  };
  const float target = u.x * ((1 - t) * r0 + t * r1);
  const int col = find_interval(m_nx, [&](int i) { return cdf(i) < target; });
  auto value = [&](size_t i) {
    return (1 - t) * lookup(m_data, per_slice, row_start + i, s) + t * lookup(m_data, per_slice, row_start + nx + i, s);
  };
  const float c0 = value(size_t(col)), c1 = value(size_t(col) + 1);
  const float x = solve_linear_density(c0, c1, target - cdf(col));
  return {Vec2((float(col) + x) / float(m_nx - 1), (float(row) + t) / float(m_ny - 1)),
          ((1 - x) * c0 + x * c1) * float(m_nx - 1) * float(m_ny - 1)};
}

PiecewiseLinear2D::Point PiecewiseLinear2D::invert(Vec2 p, std::span<const float> param) const {
  const Slices s = slices(param);
  const size_t nx = size_t(m_nx), ny = size_t(m_ny), per_slice = nx * ny;
  const float gx = unit(p.x) * float(m_nx - 1), gy = unit(p.y) * float(m_ny - 1);
  const int col = std::min(int(gx), m_nx - 2), row = std::min(int(gy), m_ny - 2);
  const float x = gx - float(col), t = gy - float(row);
  const size_t i00 = size_t(row) * nx + size_t(col);
  const float c0 = (1 - t) * lookup(m_data, per_slice, i00, s) + t * lookup(m_data, per_slice, i00 + nx, s);
  const float c1 = (1 - t) * lookup(m_data, per_slice, i00 + 1, s) + t * lookup(m_data, per_slice, i00 + nx + 1, s);
  const float pdf = ((1 - x) * c0 + x * c1) * float(m_nx - 1) * float(m_ny - 1);

  const size_t row_end = size_t(row) * nx + nx - 1;
  const float r0 = lookup(m_conditional, per_slice, row_end, s), r1 = lookup(m_conditional, per_slice, row_end + nx, s);
  const float before = (1 - t) * lookup(m_conditional, per_slice, i00, s) + t * lookup(m_conditional, per_slice, i00 + nx, s);
  const float total = (1 - t) * r0 + t * r1;
  const float ux = total > 0 ? (x * (c0 + 0.5f * x * (c1 - c0)) + before) / total : x;
  const float uy = t * (r0 + 0.5f * t * (r1 - r0)) + lookup(m_marginal, ny, size_t(row), s);
  return {Vec2(ux, uy), pdf};
}

void PiecewiseLinear2D::eval(Vec2 p, std::span<const float> param, float* out) const {
  const Slices s = slices(param);
  const size_t nx = size_t(m_nx), ny = size_t(m_ny), nc = size_t(m_channels), per_slice = nx * ny * nc;
  const float gx = unit(p.x) * float(m_nx - 1), gy = unit(p.y) * float(m_ny - 1);
  const int col = std::min(int(gx), m_nx - 2), row = std::min(int(gy), m_ny - 2);
  const float x = gx - float(col), y = gy - float(row);
  const size_t i00 = (size_t(row) * nx + size_t(col)) * nc;
  const float scale = m_marginal.empty() ? 1.0f : float(m_nx - 1) * float(m_ny - 1);
  for (size_t c = 0; c < nc; ++c) {
    const float v00 = lookup(m_data, per_slice, i00 + c, s), v10 = lookup(m_data, per_slice, i00 + nc + c, s);
    const float v01 = lookup(m_data, per_slice, i00 + nx * nc + c, s), v11 = lookup(m_data, per_slice, i00 + (nx + 1) * nc + c, s);
    out[c] = ((1 - y) * ((1 - x) * v00 + x * v10) + y * ((1 - x) * v01 + x * v11)) * scale;
  }
}

float PiecewiseLinear2D::eval(Vec2 p, std::span<const float> param) const {
  std::array<float, 16> out{};
  eval(p, param, out.data());
  return out[0];
}

}  // namespace tray
