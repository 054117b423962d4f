// The per-pixel means of a render's accounts, as images: what --aovs writes and what the
// noise filters read. Each image is row-major from the top-left pixel; RGB images have 3
// floats per pixel, the others 1.
#pragma once
#include <string>
#include <vector>

#include "render/aov_film.h"
#include "render/film.h"

namespace tray {

struct AovImages {
  int width = 0, height = 0;
  int x0 = 0, y0 = 0, full_width = 0, full_height = 0;  // a crop's place (0: whole), as in Image
  std::vector<float> beauty, emitted, direct, indirect, diffuse2, albedo, normal;  // 3 channels
  std::vector<float> depth, count, variance;  // 1 channel: variance of the pixel mean's luminance

  struct Layer {
    const char* name;
    const std::vector<float>* data;
    int channels;
  };
  // Every layer with its name, in the order they are written.
  std::vector<Layer> layers() const;
};

AovImages make_aov_images(const Film& film, const AovFilm& aovs);

}  // namespace tray
