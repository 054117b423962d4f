#include "compare_command.h"

#include <fmt/core.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "filters/image_metrics.h"
#include "exit_status.h"

namespace tray {

namespace {

// Portable float map: "PF" (RGB) or "Pf" (grey), width, height, a scale whose sign gives the
// byte order (negative: little-endian), one whitespace byte, then floats, rows from the bottom.
Image read_pfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: error: cannot open the image", path));
  std::string magic;
  long width = 0, height = 0;
  double scale = 0;
  in >> magic >> width >> height >> scale;
  if (!in || (magic != "PF" && magic != "Pf") || width < 1 || height < 1 || width > 65536 || height > 65536 ||
      width * height > (1l << 28) || scale == 0)
    throw InputError(fmt::format("{}: error: not a valid PFM image", path));
  in.get();  // the single whitespace byte after the scale
  const int channels = magic == "PF" ? 3 : 1;
  const size_t values = size_t(width) * size_t(height) * channels;
  std::error_code ec;
  auto file_size = std::filesystem::file_size(path, ec);
  if (ec || file_size < uint64_t(in.tellg()) + values * 4)
    throw InputError(fmt::format("{}: error: the PFM image is shorter than its header says", path));
  std::vector<uint32_t> raw(values);
  in.read(reinterpret_cast<char*>(raw.data()), std::streamsize(values * 4));
  if (!in) throw InputError(fmt::format("{}: error: cannot read the PFM image", path));
  bool little = scale < 0;
  if (little != (std::endian::native == std::endian::little))
    for (auto& v : raw) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  Image img{int(width), int(height), std::vector<float>(size_t(width) * height * 3)};
  for (long y = 0; y < height; ++y)
    for (long x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) {
        uint32_t bits = raw[(size_t(height - 1 - y) * width + x) * channels + (channels == 3 ? c : 0)];
        std::memcpy(&img.rgb[(size_t(y) * width + x) * 3 + c], &bits, 4);
      }
  return img;
}

}  // namespace

Image read_any_image(const std::string& path) {
  switch (image_format_for(path)) {
    case ImageFormat::kExr: return read_exr(path);
    case ImageFormat::kPfm: return read_pfm(path);
    case ImageFormat::kPng:
    case ImageFormat::kJpeg: return read_image(path, true);
    case ImageFormat::kHdr: return read_image(path, false);
  }
  throw InputError(fmt::format("{}: error: unsupported image format", path));
}

int run_compare(const std::string& image, const std::string& reference, const std::optional<std::string>& error_path) {
  return exit_status_of([&] {
    if (error_path) image_format_for(*error_path);
    Image a = read_any_image(image);
    Image b = read_any_image(reference);
    if (a.width != b.width || a.height != b.height)
      throw InputError(fmt::format("tray compare: error: {} is {}x{} but the reference {} is {}x{}", image, a.width,
                                   a.height, reference, b.width, b.height));
    ImageMetrics m = compare_images(a, b);
    fmt::print("mse      {:.6e}\n", m.mse);
    fmt::print("rmse     {:.6e}\n", m.rmse);
    fmt::print("relmse   {:.6e}\n", m.relmse);
    fmt::print("mae      {:.6e}\n", m.mae);
    fmt::print("max_diff {:.6e} at pixel ({}, {})\n", m.max_abs, m.max_x, m.max_y);
    if (error_path) {
      write_image(*error_path, error_image(a, b));
      fmt::print(stderr, "tray: wrote {}\n", *error_path);
    }
    return 0;
  });
}

}  // namespace tray
