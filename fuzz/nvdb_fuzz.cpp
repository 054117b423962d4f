// NanoVDB bytes -> read_nanovdb_grid, as a medium's "grid": {"file": "x.nvdb"} and pbrt's
// "nanovdb" media read them: every offset of the tree is checked before it is followed.
#include <cstdlib>

#include "core/error.h"
#include "fuzz_input.h"
#include "io/nanovdb_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string path = tray::fuzz::write_file("fuzz.nvdb", tray::fuzz::as_text(data, size));
  try {
    if (auto g = tray::read_nanovdb_grid(path, "density")) {
      if (g->values.data.size() != g->values.voxels()) std::abort();
      tray::require_non_negative(*g, path);
    }
  } catch (const tray::InputError&) {
  }
  return 0;
}
