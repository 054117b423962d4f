// Films on disk: partial renders, checkpoints and their merges, as OpenEXR files.
//
// Besides a viewable RGB image (the mean of each pixel), the file holds every pixel's exact
// sample sums (the 128-bit fixed-point sums of render/exact_sum.h, as four 32-bit UINT channels
// each), its sample count and its sum of squared luminances, so that films read back can be
// merged or resumed without losing a bit. Attributes record what produced the film; a checksum
// over the sums detects damaged files.
#pragma once
#include <cstdint>
#include <string>

#include "render/aov_film.h"
#include "render/film.h"

namespace tray {

// The most samples a pixel of a film may hold: the most a render takes (--spp, --spp-range).
constexpr uint64_t kMaxFilmSamples = uint64_t(1) << 24;

struct FilmInfo {
  std::string scene;        // the scene file it renders
  uint64_t scene_hash = 0;  // hash of the scene file and the settings that change the image
  uint64_t seed = 0;
  uint64_t sample_begin = 0, sample_end = 0;  // the sample range this film covers (or aims at)
  std::string settings;     // command-line overrides, to resume with the same settings
  bool accounts = false;    // read_film: the film keeps the separate accounts
};

// Writes atomically (temporary file, flushed, renamed). Throws std::runtime_error on failure.
// With `accounts`, the film keeps the separate accounts' sums too (of the film's size).
void write_film(const std::string& path, const Film& film, const FilmInfo& info, const AovFilm* accounts = nullptr);

// Reads a film written by write_film; throws InputError naming the file when it is not one, is
// damaged, its checksum does not match, or a pixel holds more than kMaxFilmSamples samples or
// sums beyond what they can add up to. info.accounts tells whether it keeps the separate
// accounts; they are returned in *accounts when given (empty when the film has none).
Film read_film(const std::string& path, FilmInfo& info, AovFilm* accounts = nullptr);

// True when the file is a tray film (has the film channels and attributes).
bool is_film_file(const std::string& path);

}  // namespace tray
