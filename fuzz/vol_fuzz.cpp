// Grid volume bytes -> read_mitsuba_vol, as a medium's "grid": {"file": ...} reads them.
#include <cstdlib>

#include "core/error.h"
#include "fuzz_input.h"
#include "io/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string path = tray::fuzz::write_file("fuzz.vol", tray::fuzz::as_text(data, size));
  try {
    tray::Bounds3 box;
    tray::VoxelGrid g = tray::read_mitsuba_vol(path, box);
    if (g.data.size() != g.voxels() * size_t(g.channels)) std::abort();
  } catch (const tray::InputError&) {
  }
  return 0;
}
