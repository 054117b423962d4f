// Pixel reconstruction filters, applied by filter importance sampling (Ernst et al. 2006,
// "Filter importance sampling"; pbrt-v4 section 8.8): a camera sample's offset from its pixel's
// centre is drawn from the filter, and the sample carries the weight f / pdf. A pixel's film
// entry stays the sum of its own samples and their count, so that crops, split renders and
// resumed renders keep their bits, and a pixel's estimate is the filtered radiance
// integral f * L / integral f.
//
// Every filter is separable, f(x, y) = f(x) f(y), as in pbrt-v4. Each axis is sampled from a
// table of |f| integrated over each of kBins bins (a piecewise-constant density); the weight
// f / pdf is then near 1 for smooth filters, exactly 1 for boxes, and negative in the negative
// lobes of Mitchell's and Lanczos' filters.
#pragma once
#include <string>
#include <vector>

#include "core/vec.h"

namespace tray {

enum class FilterKind { kBox, kTriangle, kGaussian, kMitchell, kLanczos };

// Which filter and its parameters; the defaults of each kind are pbrt-v4's.
struct FilterDesc {
  FilterKind kind = FilterKind::kBox;
  Vec2 radius{0.5f, 0.5f};  // in pixels, per axis
  float sigma = 0.5f;       // gaussian: standard deviation in pixels
  float b = 1.0f / 3, c = 1.0f / 3;  // mitchell: Mitchell and Netravali's B and C
  float tau = 3;            // lanczos: the number of lobes of the window sinc(x / tau)
};

// The name of a filter kind ("box", "triangle", "gaussian", "mitchell", "lanczos"), and back
// (throws std::invalid_argument for another name).
const char* filter_name(FilterKind k);
FilterKind parse_filter_kind(const std::string& name);
// A kind's default radius in pixels: 0.5, 2, 1.5, 2 and 4.
float default_filter_radius(FilterKind k);

// f along one axis, at x pixels from the pixel's centre (0 beyond the radius).
float filter_1d(const FilterDesc& d, float radius, float x);

class PixelFilter {
 public:
  static constexpr int kBins = 64;  // per axis, across [-radius, radius]

  PixelFilter() = default;  // the box of one pixel
  explicit PixelFilter(const FilterDesc& desc);

  const FilterDesc& desc() const { return m_desc; }
  // The box of one pixel: offsets are uniform in the pixel and weights 1, so the camera takes
  // the sampler's numbers as they are.
  bool is_pixel_box() const { return m_pixel_box; }

  struct Sample {
    Vec2 offset;  // from the pixel's centre, in pixels
    float weight; // f / (pdf * integral f): 1 on average
  };
  Sample sample(Vec2 u) const { return sample_axes(u, m_x, m_y); }
  // The density of sample()'s offsets (per square pixel), and the normalised filter
  // f / integral f, which the weights make the samples' expectation.
  float pdf(Vec2 offset) const { return m_x.pdf(offset.x) * m_y.pdf(offset.y); }
  float normalized(Vec2 offset) const { return m_x.normalized(offset.x) * m_y.normalized(offset.y); }

 private:
  struct Axis {
    float radius = 0.5f;
    std::vector<float> cdf;  // kBins + 1 entries from 0 to 1
    std::vector<float> pdf_bins;  // density in each bin, per pixel
    float integral = 1;      // of f over [-radius, radius]
    FilterDesc desc;

    void build(const FilterDesc& d, float r);
    float pdf(float x) const;
    float normalized(float x) const { return filter_1d(desc, radius, x) / integral; }
    // An offset and its weight f / (pdf * integral).
    float sample(float u, float& weight) const;
  };
  static Sample sample_axes(Vec2 u, const Axis& x, const Axis& y);

  FilterDesc m_desc;
  bool m_pixel_box = true;
  Axis m_x, m_y;
};

}  // namespace tray
