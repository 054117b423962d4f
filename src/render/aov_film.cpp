#include "render/aov_film.h"

#include <stdexcept>

namespace tray {

void AovFilm::add(int x, int y, const PathAovs& a) {
  ExactSum* p = &m_sums[(size_t(y) * m_width + x) * kChannels];
  const Rgb* rgb[5] = {&a.emitted, &a.direct, &a.indirect, &a.diffuse2, &a.albedo};
  for (int k = 0; k < 5; ++k)
    for (int c = 0; c < 3; ++c) p[3 * k + c].add((*rgb[k])[c]);
  p[15].add(a.normal.x);
  p[16].add(a.normal.y);
  p[17].add(a.normal.z);
  p[18].add(a.depth);
}

void AovFilm::merge(const AovFilm& other) {
  if (other.m_width != m_width || other.m_height != m_height) throw std::invalid_argument("account films differ in size");
  add_window(other, 0, 0);
}

void AovFilm::add_window(const AovFilm& part, int dx, int dy) {
  if (dx < 0 || dy < 0 || dx + part.m_width > m_width || dy + part.m_height > m_height)
    throw std::invalid_argument("the account film is not a window inside this one");
  for (int y = 0; y < part.m_height; ++y) {
    const ExactSum* from = part.pixel(0, y);
    ExactSum* to = &m_sums[(size_t(dy + y) * m_width + dx) * kChannels];
    for (size_t i = 0; i < size_t(part.m_width) * kChannels; ++i) to[i].add(from[i]);
  }
}

}  // namespace tray
