// The film's windows: crops of one image add into a larger window at their place, and nothing
// that lies outside it or belongs to another image is accepted.
#include "render/film.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "render/aov_film.h"

namespace tray {
namespace {

Film window(int x0, int y0, int w, int h, float value) {
  Film f(w, h);
  f.set_window(x0, y0, 10, 8);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.add_sample(x, y, Rgb(value + float(x0 + x), float(y0 + y), 1));
  return f;
}

TEST(Film, WindowsAddAtTheirPlace) {
  Film big(6, 5);
  big.set_window(2, 1, 10, 8);
  big.add_window(window(2, 1, 3, 2, 0.5f));
  big.add_window(window(5, 3, 3, 3, 0.25f));
  big.add_window(window(5, 3, 3, 3, 0.25f));  // a second sample range of the same crop
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x) {
      const FilmPixel& p = big.at(x, y);
      const bool first = x < 3 && y < 2, second = x >= 3 && y >= 2;
      EXPECT_EQ(p.count, first ? 1u : second ? 2u : 0u) << x << ", " << y;
      const double red = first ? 0.5 + 2 + x : second ? 2 * (0.25 + 2 + x) : 0;
      EXPECT_EQ(p.sum[0].value(), red) << x << ", " << y;
      EXPECT_EQ(p.sum[1].value(), double(p.count) * (1 + y));
    }
  EXPECT_THROW(big.add_window(window(1, 1, 2, 2, 0)), std::invalid_argument);  // sticks out left
  EXPECT_THROW(big.add_window(window(7, 5, 2, 1, 0)), std::invalid_argument);  // sticks out right
  EXPECT_THROW(big.add_window(window(2, 5, 2, 2, 0)), std::invalid_argument);  // sticks out below
  Film other(3, 2);
  other.set_window(2, 1, 12, 8);
  EXPECT_THROW(big.add_window(other), std::invalid_argument);  // a window of another image
}

TEST(AovFilm, WindowsAddAtTheirPlace) {
  AovFilm big(4, 3), part(2, 2);
  PathAovs a;
  a.direct = Rgb(0.5f, 0, 0);
  a.depth = 2;
  part.add(1, 0, a);
  big.add_window(part, 2, 1);
  EXPECT_EQ(big.pixel(3, 1)[3].value(), 0.5);       // direct's red
  EXPECT_EQ(big.pixel(3, 1)[18].value(), 2.0);      // depth
  EXPECT_EQ(big.pixel(2, 1)[3].value(), 0.0);
  EXPECT_THROW(big.add_window(part, 3, 0), std::invalid_argument);
  EXPECT_THROW(big.add_window(part, -1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tray
