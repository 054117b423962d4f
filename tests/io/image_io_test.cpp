// OpenEXR images read back: the data window may start anywhere (negative, or far from the
// origin), and a Y-only image becomes grey RGB.
#include "io/image_io.h"

#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <filesystem>
#include <vector>

#include "test_util.h"

namespace tray {
namespace {

// Writes a w x h image whose data window starts at (x0, y0); channel c of pixel (x, y) (counted
// from the window's corner) holds 100 y + 10 x + c. Only the R channel (as Y) when `grey`.
void write_windowed_exr(const std::string& path, int x0, int y0, int w, int h, bool grey) {
  Imath::Box2i window(Imath::V2i(x0, y0), Imath::V2i(x0 + w - 1, y0 + h - 1));
  Imf::Header header(window, window);
  const char* names[3] = {"R", "G", "B"};
  int channels = grey ? 1 : 3;
  for (int c = 0; c < channels; ++c) header.channels().insert(grey ? "Y" : names[c], Imf::Channel(Imf::FLOAT));
  std::vector<float> px(size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) px[(size_t(y) * w + x) * 3 + c] = float(100 * y + 10 * x + c);
  Imf::FrameBuffer fb;
  size_t xs = 3 * sizeof(float), ys = xs * size_t(w);
  for (int c = 0; c < channels; ++c)
    fb.insert(grey ? "Y" : names[c], Imf::Slice::Make(Imf::FLOAT, px.data() + c, window, xs, ys));
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(fb);
  file.writePixels(h);
}

TEST(ImageIo, ExrDataWindowsAwayFromTheOriginAreReadFromTheirCorner) {
  auto dir = test::temp_dir("image-io");
  const int corners[][2] = {{0, 0}, {-3, -2}, {5, 7}, {-1000000, 2000000}};
  for (const auto& corner : corners) {
    for (bool grey : {false, true}) {
      SCOPED_TRACE(testing::Message() << "corner " << corner[0] << ", " << corner[1] << (grey ? " Y" : " RGB"));
      const std::string path = (dir / "w.exr").string();
      write_windowed_exr(path, corner[0], corner[1], 4, 3, grey);
      Image img = read_exr(path);
      ASSERT_EQ(img.width, 4);
      ASSERT_EQ(img.height, 3);
      for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x)
          for (int c = 0; c < 3; ++c)
            EXPECT_EQ(img.rgb[(size_t(y) * 4 + x) * 3 + c], float(100 * y + 10 * x + (grey ? 0 : c)));
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
