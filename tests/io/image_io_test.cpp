// Images read back. OpenEXR: the data window may start anywhere (negative, or far from the
// origin), a Y-only image becomes grey RGB, and a luminance-chroma image its colours. JPEG: baseline, progressive, grey and CMYK
// files decode to the colours written, and damaged files are errors. 16-bit PNG and PGM keep
// every bit of their samples.
#include "io/image_io.h"

#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>

#include <stb_image_write.h>
#include <turbojpeg.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "core/error.h"
#include "io/pbrt_spectrum.h"
#include "test_util.h"

namespace tray {
namespace {

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A w x h image of the given TurboJPEG pixel format as a JPEG file's bytes.
std::vector<unsigned char> encode_jpeg(const std::vector<unsigned char>& px, int w, int h, int pixel_format, int subsampling,
                                       int quality, int flags) {
  std::unique_ptr<void, int (*)(tjhandle)> tj(tjInitCompress(), tjDestroy);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  EXPECT_EQ(tjCompress2(tj.get(), px.data(), w, 0, h, pixel_format, &out, &size, subsampling, quality, flags), 0);
  std::vector<unsigned char> bytes(out, out + size);
  tjFree(out);
  return bytes;
}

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

// A crop is written with its place in the whole image (data and display windows) and reads
// back as the crop; PNG holds the crop alone.
TEST(ImageIo, CropsKeepTheirPlaceInExr) {
  auto dir = test::temp_dir("image-io");
  Image img{3, 2, {}};
  for (int i = 0; i < 18; ++i) img.rgb.push_back(0.125f * float(i));
  img.x0 = 7;
  img.y0 = 5;
  img.full_width = 20;
  img.full_height = 10;
  for (bool float32 : {false, true}) {
    const std::string path = (dir / "crop.exr").string();
    write_image(path, img, float32);
    Imf::InputFile file(path.c_str());
    const Imath::Box2i data = file.header().dataWindow(), display = file.header().displayWindow();
    EXPECT_EQ(data.min, Imath::V2i(7, 5));
    EXPECT_EQ(data.max, Imath::V2i(9, 6));
    EXPECT_EQ(display.min, Imath::V2i(0, 0));
    EXPECT_EQ(display.max, Imath::V2i(19, 9));
    Image back = read_exr(path);
    ASSERT_EQ(back.width, 3);
    ASSERT_EQ(back.height, 2);
    EXPECT_EQ(back.rgb, img.rgb);  // multiples of 1/8 below 4 are exact in halves
  }
  const std::string png = (dir / "crop.png").string();
  write_image(png, img);
  Image back = read_image(png);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  std::filesystem::remove_all(dir);
}

// OpenEXR's luminance-chroma images (Y, RY, BY, chroma at half resolution) come back as the
// colours written: a red and a blue half, each constant, read away from where they meet (the
// chroma filter reaches 13 pixels to each side); and their alpha. The Y channel alone would
// give grey.
TEST(ImageIo, ExrLuminanceChromaImagesKeepTheirColours) {
  auto dir = test::temp_dir("image-yc");
  const std::string path = (dir / "yc.exr").string();
  const int w = 96, h = 8;
  const Imf::Rgba red(0.8f, 0.2f, 0.1f, 0.5f), blue(0.1f, 0.3f, 0.9f, 0.5f);
  std::vector<Imf::Rgba> px(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[size_t(y) * w + x] = x < w / 2 ? red : blue;
  for (int corner : {0, -6}) {  // chroma at half resolution needs even corners
    SCOPED_TRACE(testing::Message() << "data window at " << corner);
    {
      Imath::Box2i window(Imath::V2i(corner, corner), Imath::V2i(corner + w - 1, corner + h - 1));
      Imf::RgbaOutputFile file(path.c_str(), Imf::Header(window, window), Imf::WRITE_YCA);
      // The buffer's origin is the window's corner; the file reads pixel (x, y) at base + x + y w.
      file.setFrameBuffer(px.data() - corner - ptrdiff_t(corner) * w, 1, w);
      file.writePixels(h);
    }
    Image img = read_exr(path);
    ASSERT_EQ(img.width, w);
    ASSERT_EQ(img.height, h);
    ASSERT_EQ(img.alpha.size(), size_t(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (std::abs(x - w / 2) < 16) continue;
        const Imf::Rgba& want = x < w / 2 ? red : blue;
        const float* got = &img.rgb[(size_t(y) * w + x) * 3];
        // Halves, and luminance and chroma rounded to halves again: a few parts in 1000.
        EXPECT_NEAR(got[0], float(want.r), 0.01f) << x << ", " << y;
        EXPECT_NEAR(got[1], float(want.g), 0.01f) << x << ", " << y;
        EXPECT_NEAR(got[2], float(want.b), 0.01f) << x << ", " << y;
        EXPECT_NEAR(img.alpha[size_t(y) * w + x], 0.5f, 1e-3f);
      }
  }
  std::filesystem::remove_all(dir);
}

// A PNG of 8-bit samples with `comp` channels (stb's writer) as a file.
void write_png(const std::string& path, const std::vector<unsigned char>& px, int w, int h, int comp) {
  std::vector<unsigned char> bytes;
  auto append = [](void* to, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(to);
    out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
  };
  ASSERT_NE(stbi_write_png_to_func(append, &bytes, w, h, comp, px.data(), w * comp), 0);
  write_bytes(path, bytes);
}

// RGBA and grey + alpha PNGs keep their alpha channel (never sRGB-decoded); an alpha of 1
// everywhere is dropped; the colour is read as without alpha.
// Writes RGB pixels (and Y instead when `grey`) with the given chromaticities attribute.
void write_exr_with_chromaticities(const std::string& path, const std::vector<float>& rgb, const Imf::Chromaticities& c, bool grey = false) {
  const int w = int(rgb.size() / 3);
  Imath::Box2i window(Imath::V2i(0, 0), Imath::V2i(w - 1, 0));
  Imf::Header header(window, window);
  Imf::addChromaticities(header, c);
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < (grey ? 1 : 3); ++k) header.channels().insert(grey ? "Y" : names[k], Imf::Channel(Imf::FLOAT));
  Imf::FrameBuffer fb;
  for (int k = 0; k < (grey ? 1 : 3); ++k)
    fb.insert(grey ? "Y" : names[k], Imf::Slice::Make(Imf::FLOAT, rgb.data() + k, window, 3 * sizeof(float), 3 * sizeof(float) * size_t(w)));
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(fb);
  file.writePixels(1);
}

TEST(ImageIo, ExrChromaticitiesOtherThanSrgbAreConverted) {
  // tray writes its EXR images with Rec. 709 primaries and D65 white said explicitly, and reads
  // images of other primaries (ACES AP0 here) as linear sRGB, their white kept white.
  const auto dir = test::temp_dir("chroma");
  const std::string ours = (dir / "ours.exr").string();
  write_image(ours, Image{2, 1, {0.2f, 0.4f, 0.6f, 1, 2, 3}}, true);
  {
    Imf::InputFile f(ours.c_str());
    ASSERT_TRUE(Imf::hasChromaticities(f.header()));
    const Imf::Chromaticities& c = Imf::chromaticities(f.header());
    EXPECT_NEAR(c.red.x, 0.64f, 1e-6f);
    EXPECT_NEAR(c.white.y, 0.329f, 1e-6f);
  }
  EXPECT_EQ(read_image(ours).rgb, (std::vector<float>{0.2f, 0.4f, 0.6f, 1, 2, 3}));

  const RgbColorSpace aces = *rgb_color_space("aces2065-1");
  const Imf::Chromaticities ap0(Imath::V2f(aces.r.x, aces.r.y), Imath::V2f(aces.g.x, aces.g.y), Imath::V2f(aces.b.x, aces.b.y),
                                Imath::V2f(aces.white.x, aces.white.y));
  const std::string theirs = (dir / "aces.exr").string();
  write_exr_with_chromaticities(theirs, {1, 1, 1, 1, 0, 0, 0.1f, 0.5f, 0.2f}, ap0);
  const Image img = read_image(theirs);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.rgb[size_t(c)], 1.0f, 1e-5f) << "white, channel " << c;
  const Rgb red = to_linear_srgb(Rgb(1, 0, 0), aces, false), other = to_linear_srgb(Rgb(0.1f, 0.5f, 0.2f), aces, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(img.rgb[size_t(3 + c)], red[c], 1e-5f) << "AP0 red, channel " << c;
    EXPECT_NEAR(img.rgb[size_t(6 + c)], other[c], 1e-5f) << "a colour, channel " << c;
  }
  EXPECT_GT(red.r, 1.0f);  // AP0's red lies far beyond sRGB's
  EXPECT_LT(red.b, 0.0f);

  // Luminance alone is the same in every space.
  const std::string grey = (dir / "grey.exr").string();
  write_exr_with_chromaticities(grey, {0.25f, 0, 0, 0.75f, 0, 0}, ap0, true);
  EXPECT_EQ(read_image(grey).rgb, (std::vector<float>{0.25f, 0.25f, 0.25f, 0.75f, 0.75f, 0.75f}));

  // Primaries on one line are no colour space.
  const std::string flat = (dir / "flat.exr").string();
  write_exr_with_chromaticities(flat, {1, 1, 1}, Imf::Chromaticities(Imath::V2f(0.3f, 0.3f), Imath::V2f(0.3f, 0.3f), Imath::V2f(0.3f, 0.3f)));
  const std::string e = test::input_error_of([&] { read_image(flat); });
  EXPECT_NE(e.find("flat.exr: error: the image's chromaticities are not a colour space"), std::string::npos) << e;
}

TEST(ImageIo, LinearOutputsTakeTheDisplaysColourSpace) {
  // An EXR written in ACEScg says so and reads back as the linear sRGB it came from; PFM and
  // HDR hold the converted values; PNG stays sRGB.
  const auto dir = test::temp_dir("space");
  const Image img{3, 1, {1, 1, 1, 0.8f, 0.2f, 0.1f, 0.05f, 0.3f, 0.9f}};
  Display d;
  d.space = OutputSpace::kAcesCg;
  const std::string exr = (dir / "cg.exr").string(), pfm = (dir / "cg.pfm").string(), png = (dir / "cg.png").string();
  write_image(exr, img, true, d);
  write_image(pfm, img, true, d);
  write_image(png, img, true, d);
  {
    Imf::InputFile f(exr.c_str());
    const Imf::Chromaticities& c = Imf::chromaticities(f.header());
    EXPECT_NEAR(c.red.x, 0.713f, 1e-6f);
    EXPECT_NEAR(c.white.x, 0.32168f, 1e-6f);
  }
  const Image back = read_image(exr);
  // The PFM's floats, after its three header lines (one row, so no flip to undo).
  std::ifstream in(pfm, std::ios::binary);
  std::string header;
  for (int line = 0; line < 3; ++line) std::getline(in, header);
  Image raw{3, 1, std::vector<float>(9)};
  in.read(reinterpret_cast<char*>(raw.rgb.data()), 9 * sizeof(float));
  ASSERT_TRUE(in);
  const RgbColorSpace cg = acescg_color_space();
  for (size_t i = 0; i < img.rgb.size(); ++i) EXPECT_NEAR(back.rgb[i], img.rgb[i], 2e-5f) << i;
  for (size_t p = 0; p < 3; ++p) {
    const Rgb srgb = to_linear_srgb(Rgb(raw.rgb[3 * p], raw.rgb[3 * p + 1], raw.rgb[3 * p + 2]), cg, false);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(srgb[c], img.rgb[3 * p + size_t(c)], 2e-5f) << p << " " << c;
  }
  EXPECT_NEAR(raw.rgb[0], 1.0f, 1e-5f);  // white stays white
  EXPECT_GT(std::fabs(raw.rgb[3] - img.rgb[3]), 0.05f);  // a colour does not
  const Image shown = read_image(png);
  EXPECT_NEAR(shown.rgb[3], 0.8f, 0.01f);
  EXPECT_THROW(parse_output_space("prophoto"), std::invalid_argument);
  EXPECT_EQ(parse_output_space("aces2065-1"), OutputSpace::kAces2065);
}

TEST(ImageIo, AlphaChannelsAreKeptUnlessOpaque) {
  auto dir = test::temp_dir("image-alpha");
  const std::string path = (dir / "a.png").string();
  write_png(path, {255, 0, 0, 255, 0, 0, 255, 51, 255, 255, 255, 0}, 3, 1, 4);
  Image img = read_image(path);
  ASSERT_EQ(img.alpha.size(), 3u);
  EXPECT_EQ(img.alpha[0], 1.0f);
  EXPECT_FLOAT_EQ(img.alpha[1], 0.2f);
  EXPECT_EQ(img.alpha[2], 0.0f);
  EXPECT_EQ(img.rgb[0], 1.0f);
  EXPECT_EQ(img.rgb[5], 1.0f);
  EXPECT_EQ(img.rgb[3], 0.0f);
  write_png(path, {128, 255, 128, 102}, 2, 1, 2);
  img = read_image(path, false);
  ASSERT_EQ(img.alpha.size(), 2u);
  EXPECT_EQ(img.alpha[0], 1.0f);
  EXPECT_FLOAT_EQ(img.alpha[1], 0.4f);
  EXPECT_FLOAT_EQ(img.rgb[4], 128.0f / 255.0f);
  write_png(path, {10, 20, 30, 255, 40, 50, 60, 255}, 2, 1, 4);
  img = read_image(path);
  EXPECT_TRUE(img.alpha.empty());
  write_png(path, {10, 20, 30, 40, 50, 60}, 2, 1, 3);
  img = read_image(path);
  EXPECT_TRUE(img.alpha.empty());
  std::filesystem::remove_all(dir);
}

// A 24-bit BMP of 2x2 pixels stored bottom row first (the usual order) or, with a negative
// height, top row first; pixel (x, y) from the top has the colour (10 + x, 20 + y, 30).
std::vector<unsigned char> bmp_2x2(bool top_down) {
  std::vector<unsigned char> b = {'B', 'M', 70, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0, 0, 2, 0, 0, 0};
  const int32_t height = top_down ? -2 : 2;
  for (int k = 0; k < 4; ++k) b.push_back((unsigned char)(uint32_t(height) >> (8 * k)));
  const unsigned char rest[] = {1, 0, 24, 0, 0, 0, 0, 0, 16, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  b.insert(b.end(), rest, rest + sizeof rest);
  for (int row = 0; row < 2; ++row) {
    const int y = top_down ? row : 1 - row;
    for (int x = 0; x < 2; ++x) b.insert(b.end(), {30, (unsigned char)(20 + y), (unsigned char)(10 + x)});  // BGR
    b.insert(b.end(), {0, 0});  // rows are padded to 4 bytes
  }
  return b;
}

TEST(ImageIo, BmpFilesStoredEitherWayUpReadFromTheTop) {
  auto dir = test::temp_dir("image-io-bmp");
  const std::string path = (dir / "b.bmp").string();
  for (bool top_down : {false, true}) {
    SCOPED_TRACE(top_down ? "top row first" : "bottom row first");
    write_bytes(path, bmp_2x2(top_down));
    Image img = read_image(path, false);
    ASSERT_EQ(img.width, 2);
    ASSERT_EQ(img.height, 2);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) {
        const float* p = &img.rgb[size_t(y * 2 + x) * 3];
        EXPECT_FLOAT_EQ(p[0] * 255.0f, float(10 + x));
        EXPECT_FLOAT_EQ(p[1] * 255.0f, float(20 + y));
        EXPECT_FLOAT_EQ(p[2] * 255.0f, 30.0f);
      }
  }
  std::filesystem::remove_all(dir);
}

// A 16x16 JPEG of four flat 8x8 quadrants (the colours of kQuadrants, top-left, top-right,
// bottom-left, bottom-right) at quality 100, 4:4:4, or grey; `flags` as TurboJPEG takes them.
const unsigned char kQuadrants[4][3] = {{200, 40, 40}, {40, 200, 40}, {40, 40, 200}, {230, 230, 230}};
std::vector<unsigned char> encode_quadrants(bool grey, int flags) {
  std::vector<unsigned char> px(16 * 16 * 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) px[(y * 16 + x) * 3 + c] = kQuadrants[(y / 8) * 2 + x / 8][grey ? 0 : c];
  return encode_jpeg(px, 16, 16, TJPF_RGB, grey ? TJSAMP_GRAY : TJSAMP_444, 100, flags);
}

TEST(ImageIo, JpegFilesDecodeToTheirColours) {
  auto dir = test::temp_dir("image-io-jpeg");
  const std::string path = (dir / "q.jpg").string();
  for (bool grey : {false, true}) {
    for (int flags : {0, TJFLAG_PROGRESSIVE}) {
      SCOPED_TRACE(testing::Message() << (grey ? "grey" : "colour") << (flags ? " progressive" : " baseline"));
      write_bytes(path, encode_quadrants(grey, flags));
      for (bool srgb : {false, true}) {
        Image img = read_image(path, srgb);
        ASSERT_EQ(img.width, 16);
        ASSERT_EQ(img.height, 16);
        for (int y = 0; y < 16; ++y)
          for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c) {
              // Quality 100 without subsampling keeps flat blocks within a level or two.
              float want = kQuadrants[(y / 8) * 2 + x / 8][grey ? 0 : c] / 255.0f;
              float got = img.rgb[size_t(y * 16 + x) * 3 + c];
              if (srgb) got = linear_to_srgb(got);
              EXPECT_NEAR(got, want, 2.5f / 255.0f) << "pixel (" << x << ", " << y << ") channel " << c;
            }
      }
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, CmykJpegFilesAreConvertedAsAdobeWritesThem) {
  // Adobe stores CMYK inverted (0 is full ink), so that R = C K / 255; TurboJPEG writes YCCK.
  std::vector<unsigned char> px(16 * 16 * 4);
  for (int i = 0; i < 16 * 16; ++i) {
    for (int c = 0; c < 3; ++c) px[size_t(i) * 4 + c] = kQuadrants[((i / 16) / 8) * 2 + (i % 16) / 8][c];
    px[size_t(i) * 4 + 3] = 200;
  }
  auto dir = test::temp_dir("image-io-cmyk");
  const std::string path = (dir / "cmyk.jpg").string();
  write_bytes(path, encode_jpeg(px, 16, 16, TJPF_CMYK, TJSAMP_444, 100, 0));
  Image img = read_image(path, false);
  ASSERT_EQ(img.width, 16);
  for (int i = 0; i < 16 * 16; ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(img.rgb[size_t(i) * 3 + c] * 255.0f, kQuadrants[((i / 16) / 8) * 2 + (i % 16) / 8][c] * 200.0f / 255.0f, 2.5f) << "pixel " << i;
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, DamagedJpegFilesAreErrors) {
  auto dir = test::temp_dir("image-io-bad-jpeg");
  const std::string path = (dir / "bad.jpg").string();
  auto error_of = [&](const std::vector<unsigned char>& bytes) -> std::string {
    write_bytes(path, bytes);
    return test::input_error_of([&] { read_image(path); });
  };
  std::vector<unsigned char> good = encode_quadrants(false, 0);
  EXPECT_EQ(error_of(good), "");
  EXPECT_EQ(error_of(encode_quadrants(false, TJFLAG_PROGRESSIVE)), "");
  auto refused = [&](const std::vector<unsigned char>& bytes, const std::string& message) {
    std::string e = error_of(bytes);
    EXPECT_EQ(e.rfind(path + ": error: " + message, 0), 0u) << e;
  };
  // Cut inside the entropy-coded data of a busy 64x64 image, which libjpeg would decode with
  // grey for the rest and a warning.
  std::vector<unsigned char> busy(64 * 64 * 3);
  for (size_t i = 0; i < busy.size(); ++i) busy[i] = (unsigned char)((i * 2654435761u) >> 24);
  std::vector<unsigned char> big = encode_jpeg(busy, 64, 64, TJPF_RGB, TJSAMP_444, 90, 0);
  EXPECT_EQ(error_of(big), "");
  ASSERT_GT(big.size(), 4000u);  // the headers take about 600 bytes
  refused(std::vector<unsigned char>(big.begin(), big.end() - 2000), "cannot decode the JPEG image (");
  // Cut inside the headers.
  refused(std::vector<unsigned char>(good.begin(), good.begin() + long(good.size()) / 2), "cannot read the JPEG image (");
  refused(std::vector<unsigned char>(good.begin(), good.begin() + 20), "the JPEG file has no image (it is truncated, or holds tables only)");
  // Past the size limit (a sparse file: nothing is written but its first bytes).
  write_bytes(path, good);
  std::filesystem::resize_file(path, (uint64_t(1) << 30) + 1);
  try {
    read_image(path);
    ADD_FAILURE() << "a JPEG file over 1 GiB was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": error: the JPEG file is larger than 1 GiB");
  }
  // A Huffman table of more than 256 codes.
  std::vector<unsigned char> huff = {0xff, 0xd8, 0xff, 0xc4, 0x00, 0x14, 0x00};
  for (int i = 0; i < 16; ++i) huff.push_back(0xff);
  huff.insert(huff.end(), 64, 0);
  refused(huff, "cannot read the JPEG image (");
  std::filesystem::remove_all(dir);
}

// A 16-bit RGB PNG of one row: each pixel's three samples as given.
std::vector<unsigned char> png16_row(const std::vector<uint16_t>& samples) {
  std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto be32 = [](std::vector<unsigned char>& v, uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) v.push_back((unsigned char)(x >> s));
  };
  auto chunk = [&](const char* type, const std::vector<unsigned char>& data) {
    be32(out, uint32_t(data.size()));
    std::vector<unsigned char> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    be32(out, uint32_t(crc32(0, body.data(), uInt(body.size()))));
  };
  std::vector<unsigned char> ihdr;
  be32(ihdr, uint32_t(samples.size() / 3));
  be32(ihdr, 1);
  ihdr.insert(ihdr.end(), {16, 2, 0, 0, 0});  // 16 bits, RGB, deflate, no filter, no interlace
  chunk("IHDR", ihdr);
  std::vector<unsigned char> raw = {0};  // the row's filter: none
  for (uint16_t v : samples) raw.insert(raw.end(), {(unsigned char)(v >> 8), (unsigned char)(v & 255)});
  uLongf size = compressBound(uLong(raw.size()));
  std::vector<unsigned char> z(size);
  EXPECT_EQ(compress(z.data(), &size, raw.data(), uLong(raw.size())), Z_OK);
  z.resize(size);
  chunk("IDAT", z);
  chunk("IEND", {});
  return out;
}

// Renders written as JPEG (sRGB, quality 95) and Radiance .hdr (linear RGBE) read back as
// written, within each encoding's precision; a crop holds its own pixels alone.
TEST(ImageIo, JpegAndHdrOutputsReadBackAsWritten) {
  EXPECT_EQ(image_format_for("a/B.JPG"), ImageFormat::kJpeg);
  EXPECT_EQ(image_format_for("b.jpeg"), ImageFormat::kJpeg);
  EXPECT_EQ(image_format_for("c.Hdr"), ImageFormat::kHdr);
  try {
    image_format_for("d.tga");
    ADD_FAILURE() << ".tga accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(expected .exr, .png, .jpg, .hdr or .pfm)"), std::string::npos) << e.what();
  }
  // No extension at all (or a name that is only one, which the file system reads as a name).
  for (const char* name : {"out/render", "out/.exr"}) {
    const std::string error = test::input_error_of([&] { image_format_for(name); });
    EXPECT_NE(error.find("has no extension to tell its image format"), std::string::npos) << name << ": " << error;
  }
  auto dir = test::temp_dir("jpeg-hdr");
  const int w = 40, h = 24;
  Image img;
  img.width = w, img.height = h;
  img.rgb.resize(size_t(w) * h * 3);
  // Smooth in [0, 1] for JPEG's sake; the .hdr image scales it over eight decades.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) img.rgb[(size_t(y) * w + x) * 3 + c] = float(x + 2 * c) / float(w + 4) * (0.3f + 0.7f * float(y) / float(h));
  // JPEG: the sRGB codes of what was written, give or take JPEG's loss on a smooth image.
  write_image((dir / "a.jpg").string(), img);
  Image jpg = read_image((dir / "a.jpg").string(), true);
  ASSERT_EQ(jpg.width, w);
  ASSERT_EQ(jpg.height, h);
  double worst = 0, total = 0;
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    const double d = std::abs(255.0 * (linear_to_srgb(jpg.rgb[i]) - linear_to_srgb(img.rgb[i])));
    worst = std::max(worst, d);
    total += d;
  }
  EXPECT_LT(total / double(img.rgb.size()), 1.0) << "mean error in 8-bit codes";
  EXPECT_LT(worst, 6.0) << "largest error in 8-bit codes";
  // .hdr: a shared 8-bit mantissa, so each channel is within 1/128 of its pixel's largest.
  Image hdr_in = img;
  for (size_t i = 0; i < hdr_in.rgb.size(); ++i) hdr_in.rgb[i] *= std::pow(10.0f, float(i % 9) - 4.0f);
  hdr_in.rgb[0] = -1.0f;                     // negative: written as 0
  hdr_in.rgb[4] = std::nanf("");             // NaN: written as 0
  write_image((dir / "a.hdr").string(), hdr_in);
  Image hdr = read_image((dir / "a.hdr").string(), false);
  ASSERT_EQ(hdr.width, w);
  ASSERT_EQ(hdr.height, h);
  int off = 0;
  for (size_t p = 0; p < size_t(w) * h; ++p) {
    float largest = 0;
    for (int c = 0; c < 3; ++c) largest = std::max(largest, hdr_in.rgb[3 * p + c] > 0 ? hdr_in.rgb[3 * p + c] : 0.0f);
    for (int c = 0; c < 3; ++c) {
      const float want = hdr_in.rgb[3 * p + c] > 0 ? hdr_in.rgb[3 * p + c] : 0.0f;
      off += !(std::abs(hdr.rgb[3 * p + c] - want) <= largest / 128.0f);
    }
  }
  EXPECT_EQ(off, 0);
  EXPECT_EQ(hdr.rgb[0], 0.0f);
  EXPECT_EQ(hdr.rgb[4], 0.0f);
  // A crop holds its pixels alone.
  Image crop = img;
  crop.x0 = 5, crop.y0 = 7, crop.full_width = 100, crop.full_height = 80;
  for (const char* name : {"c.jpg", "c.hdr"}) {
    write_image((dir / name).string(), crop);
    Image back = read_image((dir / name).string(), std::string(name).ends_with(".jpg"));
    EXPECT_EQ(back.width, w) << name;
    EXPECT_EQ(back.height, h) << name;
  }
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, SixteenBitSamplesKeepTheirLowByte) {
  auto dir = test::temp_dir("image-io-16-bit");
  // Samples that share their high byte, which an 8-bit reading would make equal.
  const std::vector<uint16_t> samples = {0x1200, 0x1201, 0x12ff, 0xfffe, 0xffff, 0, 0x8000, 0x80a0, 1};
  const std::string png = (dir / "sixteen.png").string(), pgm = (dir / "sixteen.pgm").string();
  write_bytes(png, png16_row(samples));
  // The same samples as a 16-bit PGM (big-endian), one grey pixel each.
  std::vector<unsigned char> pgm_bytes;
  const std::string header = "P5\n9 1\n65535\n";
  pgm_bytes.assign(header.begin(), header.end());
  for (uint16_t v : samples) pgm_bytes.insert(pgm_bytes.end(), {(unsigned char)(v >> 8), (unsigned char)(v & 255)});
  write_bytes(pgm, pgm_bytes);
  for (bool srgb : {false, true}) {
    Image a = read_image(png, srgb), g = read_image(pgm, srgb);
    ASSERT_EQ(a.width, 3);
    ASSERT_EQ(g.width, 9);
    ASSERT_EQ(a.rgb.size(), 9u);
    ASSERT_EQ(g.rgb.size(), 27u);
    for (size_t i = 0; i < samples.size(); ++i) {
      float v = float(samples[i]) / 65535.0f, expected = srgb ? srgb_to_linear(v) : v;
      EXPECT_EQ(a.rgb[i], expected) << "PNG sample " << i << " srgb " << srgb;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(g.rgb[3 * i + size_t(c)], expected) << "PGM sample " << i << " srgb " << srgb;
    }
    EXPECT_LT(a.rgb[0], a.rgb[1]);
    EXPECT_LT(a.rgb[1], a.rgb[2]);
  }
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, PnmSamplesAreDividedByTheHeadersMaximum) {
  auto dir = test::temp_dir("image-io-pnm-maximum");
  const std::string path = (dir / "m.pnm").string();
  auto pnm = [&](const std::string& header, const std::vector<unsigned char>& data) {
    std::vector<unsigned char> bytes(header.begin(), header.end());
    bytes.insert(bytes.end(), data.begin(), data.end());
    write_bytes(path, bytes);
  };
  // One-byte samples of maximum 15 (RGB), two-byte samples of maximum 1023 (grey).
  pnm("P6\n2 1\n15\n", {0, 5, 15, 15, 10, 1});
  Image a = read_image(path, false);
  const float want_a[6] = {0, 5 / 15.0f, 1, 1, 10 / 15.0f, 1 / 15.0f};
  ASSERT_EQ(a.rgb.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a.rgb[size_t(i)], want_a[i]) << i;
  pnm("P5\n3 1\n1023\n", {0x03, 0xff, 0x02, 0x00, 0x00, 0x01});
  Image b = read_image(path, false);
  const float want_b[3] = {1, 512 / 1023.0f, 1 / 1023.0f};
  ASSERT_EQ(b.rgb.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(b.rgb[size_t(i)], want_b[i / 3]) << i;
  // A sample above the maximum is an error naming the pixel.
  pnm("P5\n3 1\n1023\n", {0x03, 0xff, 0x04, 0x00, 0x00, 0x01});
  try {
    read_image(path, false);
    ADD_FAILURE() << "a sample above the maximum was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": error: pixel 1 has a sample of 1024, above the header's maximum of 1023");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
