// Reading and writing images: linear OpenEXR (half or float), Radiance .hdr and PFM, and
// sRGB-encoded 8-bit PNG and JPEG.
// Every write goes to a temporary file in the target's folder, which is then renamed over the
// target, so a failure never leaves a truncated or partial image behind.
#pragma once
#include <string>
#include <vector>

#include "io/tonemap.h"

namespace tray {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // linear RGB, row-major from the top-left pixel
  // The alpha channel in [0, 1], one value a pixel in the same order, when the file has one
  // whose values are not all 1 (read_image only; write_image ignores it).
  std::vector<float> alpha{};
  // A crop of a larger image lies at (x0, y0) of a full_width x full_height image (0: the
  // image is whole). EXR keeps the place (data and display windows); the other formats hold
  // the crop alone.
  int x0 = 0, y0 = 0, full_width = 0, full_height = 0;
};

enum class ImageFormat { kExr, kPng, kPfm, kJpeg, kHdr };

// The format a path's extension names (.exr, .png, .pfm, .jpg or .jpeg, .hdr; any case);
// throws InputError otherwise.
ImageFormat image_format_for(const std::string& path);

// Writes img to path in the format of its extension. EXR: half floats unless float32 is set;
// PNG and JPEG (quality 95): as `display` shows them (io/tonemap.h: by default clamped to
// [0, 1]), sRGB-encoded; .hdr: linear RGBE (8 bits of mantissa shared by the three channels),
// negative values as 0. Throws std::runtime_error naming the file when writing fails.
void write_image(const std::string& path, const Image& img, bool exr_float32 = false, const Display& display = {});

// Reads an RGB (or Y) OpenEXR image; throws InputError naming the file when it cannot.
Image read_exr(const std::string& path);

// Checks an OpenEXR file's header before OpenEXR reads it, as OpenEXR allocates what a header
// declares before it finds the file too short: every attribute must fit in the file, every
// part's data window must have at most max_side pixels a side and max_pixels in all, and at
// most max_pixels_per_byte pixels for each byte of the file. Throws InputError naming the file.
void check_exr_header(const std::string& path, long max_side, long max_pixels, long max_pixels_per_byte);

// Reads an image as linear RGB: OpenEXR and Radiance .hdr as they are; PNG, JPEG, TGA, BMP
// and PPM/PGM decoded from sRGB when `srgb8` (colour images) or divided by their largest value
// (255, or 65535 for 16-bit PNG and PPM/PGM, read at full precision) otherwise (data such as
// roughness). The size is checked before any pixel is decoded: at most 2^28 pixels and
// 65536 a side. Throws InputError naming the file.
Image read_image(const std::string& path, bool srgb8 = true);

// sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1], and its inverse.
float linear_to_srgb(float v);
float srgb_to_linear(float v);

}  // namespace tray
