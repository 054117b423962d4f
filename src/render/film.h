// The film: for every pixel, the exact sum of its RGB sample values and the number of samples
// (box filter over the pixel area). Keeping sums instead of averages lets partial renders be
// added together, checkpointed and resumed exactly.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "render/exact_sum.h"

namespace tray {

struct FilmPixel {
  ExactSum sum[3];
  uint64_t count = 0;
  ExactSum sum_sq;  // sum of squared luminances, for the variance estimate (each square clamped as a sample is)
};

class Film {
 public:
  Film() = default;
  Film(int width, int height)
      : m_width(width), m_height(height), m_full_width(width), m_full_height(height), m_pixels(size_t(width) * height) {}

  int width() const { return m_width; }
  int height() const { return m_height; }
  // A film may cover a window of a larger image (a crop): its pixel (0, 0) is the image's
  // (x0, y0). Pixels and samples are those of the whole image, so a crop has the same bits as
  // the same pixels of a whole render.
  int x0() const { return m_x0; }
  int y0() const { return m_y0; }
  int full_width() const { return m_full_width; }
  int full_height() const { return m_full_height; }
  bool is_crop() const { return m_width != m_full_width || m_height != m_full_height; }
  // Places the film at (x0, y0) of an image of full_width x full_height, which must hold it.
  void set_window(int x0, int y0, int full_width, int full_height);
  FilmPixel& at(int x, int y) { return m_pixels[size_t(y) * m_width + x]; }
  const FilmPixel& at(int x, int y) const { return m_pixels[size_t(y) * m_width + x]; }
  std::vector<FilmPixel>& pixels() { return m_pixels; }
  const std::vector<FilmPixel>& pixels() const { return m_pixels; }

  void add_sample(int x, int y, Rgb L) {
    FilmPixel& p = at(x, y);
    p.sum[0].add(L.r);
    p.sum[1].add(L.g);
    p.sum[2].add(L.b);
    double lum = L.luminance();
    p.sum_sq.add(lum * lum);
    ++p.count;
  }
  // Adds another film's sums (of the same size and window) to this one.
  void merge(const Film& other);
  // Adds the sums of a window of the same image that lies inside this film's window at its
  // place: crops of one image rendered apart stitch into one film.
  void add_window(const Film& part);

  // The estimate of each pixel: the mean of its samples, as RGB floats, row-major from the top.
  std::vector<float> mean_rgb() const;

 private:
  int m_width = 0, m_height = 0;
  int m_x0 = 0, m_y0 = 0, m_full_width = 0, m_full_height = 0;
  std::vector<FilmPixel> m_pixels;
};

}  // namespace tray
