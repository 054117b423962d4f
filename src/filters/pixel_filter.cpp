#include "filters/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/distribution.h"
#include "core/math.h"

namespace tray {

const char* filter_name(FilterKind k) {
  switch (k) {
    case FilterKind::kBox: return "box";
    case FilterKind::kTriangle: return "triangle";
    case FilterKind::kGaussian: return "gaussian";
    case FilterKind::kMitchell: return "mitchell";
    case FilterKind::kLanczos: return "lanczos";
  }
  return "?";
}

FilterKind parse_filter_kind(const std::string& name) {
  for (FilterKind k : {FilterKind::kBox, FilterKind::kTriangle, FilterKind::kGaussian, FilterKind::kMitchell, FilterKind::kLanczos})
    if (name == filter_name(k)) return k;
  throw std::invalid_argument("unknown filter \"" + name + "\" (expected box, triangle, gaussian, mitchell or lanczos)");
}

float default_filter_radius(FilterKind k) {
  switch (k) {
    case FilterKind::kBox: return 0.5f;
    case FilterKind::kTriangle: return 2;
    case FilterKind::kGaussian: return 1.5f;
    case FilterKind::kMitchell: return 2;
    case FilterKind::kLanczos: return 4;
  }
  return 0.5f;
}

namespace {

double gaussian(double x, double sigma) { return std::exp(-x * x / (2 * sigma * sigma)) / std::sqrt(2 * kPiD * sigma * sigma); }

// Mitchell and Netravali 1988, "Reconstruction filters in computer graphics", eq. 8, on [-2, 2].
double mitchell(double x, double b, double c) {
  x = std::fabs(x);
  if (x <= 1) return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) / 6;
  if (x <= 2) return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) / 6;
  return 0;
}

double sinc(double x) { return std::fabs(x) < 1e-5 ? 1 - kPiD * kPiD * x * x / 6 : std::sin(kPiD * x) / (kPiD * x); }

double filter_value(const FilterDesc& d, double r, double x) {
  if (std::fabs(x) > r) return 0;
  switch (d.kind) {
    case FilterKind::kBox: return 1;
    case FilterKind::kTriangle: return r - std::fabs(x);
    // pbrt-v4's Gaussian is lowered by its value at the radius, so that it ends at 0 there.
    case FilterKind::kGaussian: return std::max(0.0, gaussian(x, d.sigma) - gaussian(r, d.sigma));
    case FilterKind::kMitchell: return mitchell(2 * x / r, d.b, d.c);
    // Lanczos: sinc windowed by a sinc tau times wider (pbrt-v4's LanczosSincFilter).
    case FilterKind::kLanczos: return sinc(x) * sinc(x / d.tau);
  }
  return 0;
}

}  // namespace

float filter_1d(const FilterDesc& d, float radius, float x) { return float(filter_value(d, radius, x)); }

void PixelFilter::Axis::build(const FilterDesc& d, float r) {
  desc = d;
  radius = r;
  // Each bin's mass of |f| and of f by the midpoint rule.
  constexpr int kSteps = 32;
  const double h = 2.0 * r / kBins;
  std::vector<double> mass(kBins);
  double total = 0, signed_total = 0;
  for (int i = 0; i < kBins; ++i) {
    double m = 0, s = 0;
    for (int k = 0; k < kSteps; ++k) {
      double v = filter_value(d, r, -r + h * (i + (k + 0.5) / kSteps));
      m += std::fabs(v);
      s += v;
    }
    mass[size_t(i)] = m * h / kSteps;
    total += mass[size_t(i)];
    signed_total += s * h / kSteps;
  }
  if (!(signed_total > 0) || !std::isfinite(total))
    throw std::invalid_argument(std::string("the ") + filter_name(d.kind) + " filter's integral is not positive with these parameters");
  integral = float(signed_total);
  cdf.assign(kBins + 1, 0.0f);
  pdf_bins.assign(kBins, 0.0f);
  double run = 0;
  for (int i = 0; i < kBins; ++i) {
    run += mass[size_t(i)];
    cdf[size_t(i) + 1] = i + 1 == kBins ? 1.0f : float(run / total);
    pdf_bins[size_t(i)] = float(mass[size_t(i)] / total / h);
  }
}

float PixelFilter::Axis::pdf(float x) const {
  if (!(x >= -radius && x < radius)) return 0;
  int i = std::min(kBins - 1, int((x + radius) / (2 * radius) * kBins));
  return pdf_bins[size_t(std::max(i, 0))];
}

float PixelFilter::Axis::sample(float u, float& weight) const {
  // The last bin whose cumulative mass is at most u: never one of no mass.
  int i = int(first_above(cdf.data(), cdf.size(), u)) - 1;
  i = std::clamp(i, 0, kBins - 1);
  const float lo = cdf[size_t(i)], hi = cdf[size_t(i) + 1];
  const float t = hi > lo ? std::clamp((u - lo) / (hi - lo), 0.0f, 1.0f) : 0.5f;
  const float h = 2 * radius / kBins;
  float x = std::clamp(-radius + h * (float(i) + t), -radius, std::nextafter(radius, 0.0f));
  const float p = pdf_bins[size_t(i)];
  weight = p > 0 ? normalized(x) / p : 0;
  return x;
}

PixelFilter::PixelFilter(const FilterDesc& desc) : m_desc(desc) {
  m_pixel_box = desc.kind == FilterKind::kBox && desc.radius.x == 0.5f && desc.radius.y == 0.5f;
  m_x.build(desc, desc.radius.x);
  m_y.build(desc, desc.radius.y);
}

PixelFilter::Sample PixelFilter::sample_axes(Vec2 u, const Axis& x, const Axis& y) {
  Sample s;
  float wx, wy;
  s.offset = Vec2(x.sample(u.x, wx), y.sample(u.y, wy));
  s.weight = wx * wy;
  return s;
}

}  // namespace tray
