// A density on the unit square that interpolates a grid of values bilinearly, sampled and
// inverted exactly by the inversion method: a marginal density over rows (linear between two
// rows' integrals, so drawn by solving a quadratic), then the conditional density within the
// row so chosen. This is the warp of Dupuy and Jakob 2018, "An Adaptive Parameterization for
// Efficient Material Acquisition and Rendering" (ACM TOG 37(6)), section 5, which pbrt-v4
// (PiecewiseLinear2D) and Mitsuba (Marginal2D) use for measured BRDFs.
//
// The grid may depend on up to three parameters (the incident angles of a measured BRDF, a
// wavelength): one grid, a "slice", for each combination of the parameters' tabulated values.
// Between tabulated values every table (values and cumulative sums) is interpolated linearly,
// so that sample, invert and eval agree at any parameter. Beyond the first and last values the
// nearest slice is used.
//
// Data are nx values along x (contiguous), ny rows along y per slice; slices follow each
// other with the last parameter varying fastest, as the arrays of a C-order tensor
// [p0][p1]...[y][x]. Node (i, j) lies at (i / (nx - 1), j / (ny - 1)).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.h"

namespace tray {

class PiecewiseLinear2D {
 public:
  static constexpr int kMaxParams = 3;

  PiecewiseLinear2D() = default;
  // sampleable: each slice is normalised to a density over the unit square and its cumulative
  // sums kept for sample and invert (values must then be finite and non-negative, and no slice
  // may be all zero). Otherwise eval returns the interpolated values as given, `channels` of
  // them per node (interleaved). Throws std::invalid_argument for inconsistent sizes or values.
  PiecewiseLinear2D(std::span<const float> data, int nx, int ny, std::vector<std::vector<float>> params, bool sampleable,
                    int channels = 1);

  struct Point {
    Vec2 p;
    float pdf;  // density at p (with respect to area on the unit square)
  };
  // A point drawn from the density (sampleable grids only), and the inverse of that mapping.
  Point sample(Vec2 u, std::span<const float> param = {}) const;
  Point invert(Vec2 p, std::span<const float> param = {}) const;
  // The density at p (sampleable grids) or the interpolated value of channel 0.
  float eval(Vec2 p, std::span<const float> param = {}) const;
  // Every channel's interpolated value at p into out[0 .. channels).
  void eval(Vec2 p, std::span<const float> param, float* out) const;

  int channels() const { return m_channels; }
  int param_count() const { return int(m_params.size()); }
  size_t memory_bytes() const { return 4 * (m_data.size() + m_marginal.size() + m_conditional.size()); }

 private:
  // The slices at a parameter and their weights (at most 2^kMaxParams of them).
  struct Slices {
    std::array<uint32_t, 1 << kMaxParams> index{};
    std::array<float, 1 << kMaxParams> weight{};
    int count = 0;
  };
  Slices slices(std::span<const float> param) const;
  // sum over slices of weight * table[slice * stride + i]
  static float lookup(const std::vector<float>& table, size_t stride, size_t i, const Slices& s);

  int m_nx = 0, m_ny = 0, m_channels = 1;
  std::vector<std::vector<float>> m_params;
  std::vector<uint32_t> m_strides;  // in slices, per parameter
  std::vector<float> m_data;
  std::vector<float> m_marginal;     // per slice: ny cumulative row integrals, the last 1
  std::vector<float> m_conditional;  // per slice and row: nx cumulative sums along the row
};

}  // namespace tray
