#include "render/aov_images.h"

#include <algorithm>

namespace tray {

std::vector<AovImages::Layer> AovImages::layers() const {
  return {{"beauty", &beauty, 3},     {"direct", &direct, 3}, {"indirect", &indirect, 3}, {"diffuse2", &diffuse2, 3},
          {"emitted", &emitted, 3},   {"albedo", &albedo, 3}, {"normal", &normal, 3},     {"depth", &depth, 1},
          {"count", &count, 1},       {"variance", &variance, 1}};
}

AovImages make_aov_images(const Film& film, const AovFilm& aovs) {
  AovImages a;
  a.width = film.width();
  a.height = film.height();
  if (film.is_crop() || film.x0() != 0 || film.y0() != 0) {
    a.x0 = film.x0();
    a.y0 = film.y0();
    a.full_width = film.full_width();
    a.full_height = film.full_height();
  }
  const size_t n = size_t(a.width) * a.height;
  a.beauty = film.mean_rgb();
  for (auto* v : {&a.emitted, &a.direct, &a.indirect, &a.diffuse2, &a.albedo, &a.normal}) v->assign(3 * n, 0.0f);
  for (auto* v : {&a.depth, &a.count, &a.variance}) v->assign(n, 0.0f);
  std::vector<float>* rgb[6] = {&a.emitted, &a.direct, &a.indirect, &a.diffuse2, &a.albedo, &a.normal};
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      size_t i = size_t(y) * a.width + x;
      const FilmPixel& p = film.at(x, y);
      double cnt = double(p.count);
      a.count[i] = float(cnt);
      if (p.count == 0) continue;
      const ExactSum* s = aovs.pixel(x, y);
      for (int k = 0; k < 6; ++k)
        for (int c = 0; c < 3; ++c) (*rgb[k])[3 * i + c] = float(s[3 * k + c].value() / cnt);
      a.depth[i] = float(s[18].value() / cnt);
      // The variance of the pixel's mean luminance: the unbiased sample variance over n.
      double mean_y = (p.sum[0].value() * 0.2126 + p.sum[1].value() * 0.7152 + p.sum[2].value() * 0.0722) / cnt;
      if (p.count > 1) {
        double var = (p.sum_sq.value() - cnt * mean_y * mean_y) / (cnt - 1);
        a.variance[i] = float(std::max(var, 0.0) / cnt);
      }
    }
  return a;
}

}  // namespace tray
