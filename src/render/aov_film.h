// Separate accounts of a render (arbitrary output variables): per pixel, sums over samples of
// the radiance split by how it arrived, and of the first hit's albedo, normal and depth.
//   emitted   emission seen directly (no scattering)
//   direct    light scattered once on its way to the camera
//   indirect  light scattered two or more times
//   diffuse2  light reflected diffusely at least twice (the account that Jensen & Christensen
//             1995 and the t-ray report filter)
// emitted + direct + indirect is the beauty image, to floating-point rounding.
// The sums are exact (render/exact_sum.h), as the film's are: accounts of split, merged, resumed
// and distributed renders have the bits of one render's.
#pragma once
#include <vector>

#include "core/vec.h"
#include "render/exact_sum.h"

namespace tray {

// What one path sample contributes to the accounts.
struct PathAovs {
  Rgb emitted, direct, indirect, diffuse2;
  // Of the first surface hit, or of the point where the camera ray first scatters in a medium
  // (its single-scattering albedo, and a normal facing the camera); 0 when the ray escapes.
  Rgb albedo;
  Vec3 normal;      // shading normal there, facing the camera
  float depth = 0;  // distance to it
};

class AovFilm {
 public:
  static constexpr int kChannels = 19;  // 5 RGB accounts, normal, depth
  AovFilm() = default;
  AovFilm(int width, int height) : m_width(width), m_height(height), m_sums(size_t(width) * height * kChannels) {}

  int width() const { return m_width; }
  int height() const { return m_height; }
  bool empty() const { return m_sums.empty(); }
  void add(int x, int y, const PathAovs& a);
  // Adds another account film's sums (of the same size) to this one.
  void merge(const AovFilm& other);
  // Adds the sums of a smaller account film whose pixel (0, 0) is this one's (dx, dy).
  void add_window(const AovFilm& part, int dx, int dy);
  // A pixel's kChannels sums: emitted, direct, indirect, diffuse2, albedo (RGB each), normal
  // (x, y, z), depth. Divided by the film pixel's sample count they are the accounts' means.
  const ExactSum* pixel(int x, int y) const { return &m_sums[(size_t(y) * m_width + x) * kChannels]; }
  // Every pixel's sums, row-major, kChannels per pixel.
  std::vector<ExactSum>& sums() { return m_sums; }
  const std::vector<ExactSum>& sums() const { return m_sums; }

 private:
  int m_width = 0, m_height = 0;
  std::vector<ExactSum> m_sums;
};

}  // namespace tray
