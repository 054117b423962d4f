// Image bytes -> read_image, as textures and environment maps are read. Bytes that begin with
// the OpenEXR magic number go to a .exr file (read by OpenEXR), all others to a file that tray
// recognises by its content (JPEG through libjpeg-turbo; PNG, HDR, TGA, BMP, PNM through stb). Odd-sized inputs are read as data
// (srgb8 off), even-sized ones as colour.
#include <cstring>

#include "core/error.h"
#include "fuzz_input.h"
#include "io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const uint8_t kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
  bool exr = size >= 4 && std::memcmp(data, kExrMagic, 4) == 0;
  std::string path = tray::fuzz::write_file(exr ? "fuzz.exr" : "fuzz.img", tray::fuzz::as_text(data, size));
  try {
    tray::Image img = tray::read_image(path, size % 2 == 0);
    if (img.rgb.size() != size_t(img.width) * size_t(img.height) * 3) std::abort();
  } catch (const tray::InputError&) {
  }
  return 0;
}
