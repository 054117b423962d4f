#include "render/film.h"

#include <stdexcept>

namespace tray {

void Film::merge(const Film& other) {
  if (other.m_width != m_width || other.m_height != m_height) throw std::invalid_argument("films differ in size");
  for (size_t i = 0; i < m_pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) m_pixels[i].sum[c].add(other.m_pixels[i].sum[c]);
    m_pixels[i].count += other.m_pixels[i].count;
    m_pixels[i].sum_sq.add(other.m_pixels[i].sum_sq);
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
