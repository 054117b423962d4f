// Films read back: a film with a valid checksum but sums no render makes is refused, so that
// merging and resuming cannot overflow the exact sums; the separate accounts come back bit for
// bit; a crop keeps its place; films of the first version are still read.
#include "io/film_io.h"

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "test_util.h"

namespace tray {
namespace {

std::string error_of(const Film& film, const std::string& path) {
  write_film(path, film, FilmInfo{"s.json", 1, 2, 0, 4, "{}"});
  return test::input_error_of([&] {
    FilmInfo info;
    read_film(path, info);
  });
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
  f.at(2, 1).sum_sq.v = 2 * int128_t(ExactSum::kMaxValue * ExactSum::kScale + 1);  // more than one sample adds
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (2, 1) holds sums that no render makes");
  f = film;
  f.at(0, 1).sum_sq.v = -1;
  EXPECT_EQ(error_of(f, path), path + ": error: the film is damaged: pixel (0, 1) holds sums that no render makes");
  std::filesystem::remove_all(dir);
}

TEST(FilmIo, AccountsComeBackBitForBit) {
  auto dir = test::temp_dir("film-io");
  const std::string path = (dir / "a.exr").string();
  Film film(4, 3);
  AovFilm accounts(4, 3);
  PathAovs a;
  a.direct = Rgb(0.25f, 3.5f, 1e-7f);
  a.indirect = Rgb(-0.0f, 2, 7);
  a.albedo = Rgb(0.8f, 0.1f, 0.5f);
  a.normal = Vec3(0.6f, -0.8f, 0);
  a.depth = 12.75f;
  for (int s = 0; s < 3; ++s) {
    film.add_sample(1, 2, Rgb(1, 2, 3));
    accounts.add(1, 2, a);
  }
  write_film(path, film, FilmInfo{"s.json", 1, 2, 0, 4, "{}"}, &accounts);
  FilmInfo info;
  AovFilm back;
  Film f = read_film(path, info, &back);
  EXPECT_TRUE(info.accounts);
  ASSERT_EQ(back.sums().size(), accounts.sums().size());
  for (size_t i = 0; i < back.sums().size(); ++i) EXPECT_TRUE(back.sums()[i].v == accounts.sums()[i].v) << i;
  EXPECT_EQ(f.at(1, 2).count, 3u);
  EXPECT_DOUBLE_EQ(back.pixel(1, 2)[18].value(), 3 * 12.75);
  // A film without them says so, and gives none.
  write_film(path, film, FilmInfo{"s.json", 1, 2, 0, 4, "{}"});
  read_film(path, info, &back);
  EXPECT_FALSE(info.accounts);
  EXPECT_TRUE(back.empty());
  // Accounts no render makes: more than the pixel's samples can add.
  accounts.sums()[AovFilm::kChannels * 6 + 4].v = 4 * int128_t(ExactSum::kMaxValue * ExactSum::kScale + 1);
  write_film(path, film, FilmInfo{"s.json", 1, 2, 0, 4, "{}"}, &accounts);
  try {
    read_film(path, info, &back);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": error: the film is damaged: pixel (2, 1) holds sums that no render makes");
  }
  std::filesystem::remove_all(dir);
}

// A crop's film keeps its place in the image; a window that cannot hold the film is refused.
TEST(FilmIo, ACropKeepsItsPlaceInTheImage) {
  auto dir = test::temp_dir("film-io");
  const std::string path = (dir / "c.exr").string();
  Film film(5, 3);
  film.set_window(11, 4, 40, 30);
  film.add_sample(4, 2, Rgb(1, 2, 3));
  write_film(path, film, FilmInfo{"s.json", 1, 2, 0, 4, "{}"});
  FilmInfo info;
  Film back = read_film(path, info);
  EXPECT_EQ(back.width(), 5);
  EXPECT_EQ(back.height(), 3);
  EXPECT_EQ(back.x0(), 11);
  EXPECT_EQ(back.y0(), 4);
  EXPECT_EQ(back.full_width(), 40);
  EXPECT_EQ(back.full_height(), 30);
  EXPECT_TRUE(back.is_crop());
  EXPECT_EQ(back.at(4, 2).count, 1u);
  // A whole film is whole when read back.
  write_film(path, Film(5, 3), FilmInfo{"s.json", 1, 2, 0, 4, "{}"});
  EXPECT_FALSE(read_film(path, info).is_crop());

  // Windows written by hand into an otherwise valid film.
  for (const char* window : {"36 4 40 30", "11 28 40 30", "-1 0 40 30", "0 0 5", "0 0 5 3 7", "0 0 99999999999999999999 3", "a b c d",
                             "0  0 5 3", "0 0 16385 3", "0 0 16384 16384"}) {
    SCOPED_TRACE(window);
    Imf::InputFile in(path.c_str());
    Imf::Header h = in.header();
    h.insert("tray.window", Imf::StringAttribute(window));
    // Copy the pixels as they are: only the header changes.
    const std::string copy = (dir / "bad.exr").string();
    {
      Imf::OutputFile out(copy.c_str(), h);
      out.copyPixels(in);
    }
    try {
      read_film(copy, info);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), copy + ": error: the film's window \"" + window + "\" does not hold its 5x3 pixels");
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(FilmIo, FilmsOfTheFirstVersionAreRead) {
  // A partial film written by a tray whose squared-luminance sums were doubles.
  FilmInfo info;
  Film f = read_film(std::string(TRAY_SOURCE_DIR) + "/tests/bad-input/films/part-a.exr", info);
  EXPECT_FALSE(info.accounts);
  uint64_t samples = 0;
  for (const FilmPixel& p : f.pixels()) {
    samples += p.count;
    double mean_y = (p.sum[0].value() * 0.2126 + p.sum[1].value() * 0.7152 + p.sum[2].value() * 0.0722) / double(p.count);
    // The squares' mean is at least the mean's square.
    if (p.count > 0) {
      EXPECT_GE(p.sum_sq.value() / double(p.count), mean_y * mean_y * (1 - 1e-9));
    }
  }
  EXPECT_GT(samples, 0u);
}

}  // namespace
}  // namespace tray
