// Films read back: a film with a valid checksum but sums no render makes is refused, so that
// merging and resuming cannot overflow the exact sums.
#include "io/film_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "test_util.h"

namespace tray {
namespace {

std::string error_of(const Film& film, const std::string& path) {
  write_film(path, film, FilmInfo{"s.json", 1, 2, 0, 4, "{}"});
  try {
    FilmInfo info;
    read_film(path, info);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FilmIo, SumsNoRenderMakesAreRefused) {
  auto dir = test::temp_dir("film-io");
  const std::string path = (dir / "f.exr").string();
  Film film(3, 2);
  film.add_sample(0, 0, Rgb(1e15f, 0.5f, 0));
  film.add_sample(2, 1, Rgb(-1e15f, 0, 0));
  EXPECT_EQ(error_of(film, path), "");  // the largest sample values a render keeps

  Film f = film;
  f.at(1, 0).sum[0].v = 1;  // a sum without a sample
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (1, 0) holds sums that no render makes");
  f = film;
  f.at(0, 0).sum[2].v = f.at(0, 0).sum[0].v * 2;  // more than one sample can add
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (0, 0) holds sums that no render makes");
  f = film;
  f.at(2, 1).count = kMaxFilmSamples + 1;
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (2, 1) holds sums that no render makes");
  f = film;
  f.at(2, 1).sum_sq = NAN;
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (2, 1) holds sums that no render makes");
  f = film;
  f.at(0, 1).sum_sq = -1;
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (0, 1) holds sums that no render makes");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
