#include "render/film.h"

#include <stdexcept>

namespace tray {

void Film::set_window(int x0, int y0, int full_width, int full_height) {
  if (x0 < 0 || y0 < 0 || int64_t(x0) + m_width > full_width || int64_t(y0) + m_height > full_height)
    throw std::invalid_argument("the film does not fit the image it is a window of");
  m_x0 = x0;
  m_y0 = y0;
  m_full_width = full_width;
  m_full_height = full_height;
}

void Film::merge(const Film& other) {
  if (other.m_width != m_width || other.m_height != m_height) throw std::invalid_argument("films differ in size");
  if (other.m_x0 != m_x0 || other.m_y0 != m_y0 || other.m_full_width != m_full_width || other.m_full_height != m_full_height)
    throw std::invalid_argument("films are windows of different places or images");
  add_window(other);
}

void Film::add_window(const Film& part) {
  const int dx = part.m_x0 - m_x0, dy = part.m_y0 - m_y0;
  if (part.m_full_width != m_full_width || part.m_full_height != m_full_height || dx < 0 || dy < 0 ||
      dx + part.m_width > m_width || dy + part.m_height > m_height)
    throw std::invalid_argument("the film is not a window inside this one");
  for (int y = 0; y < part.m_height; ++y)
    for (int x = 0; x < part.m_width; ++x) {
      FilmPixel& p = at(dx + x, dy + y);
      const FilmPixel& q = part.at(x, y);
      for (int c = 0; c < 3; ++c) p.sum[c].add(q.sum[c]);
      p.count += q.count;
      p.sum_sq.add(q.sum_sq);
    }
}

std::vector<float> Film::mean_rgb() const {
  std::vector<float> out(m_pixels.size() * 3, 0.0f);
  for (size_t i = 0; i < m_pixels.size(); ++i) {
    const FilmPixel& p = m_pixels[i];
    if (p.count == 0) continue;
    for (int c = 0; c < 3; ++c) out[3 * i + c] = float(p.sum[c].value() / double(p.count));
  }
  return out;
}

}  // namespace tray
