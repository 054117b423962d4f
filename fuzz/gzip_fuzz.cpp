// gzip bytes -> gunzip -> parse_ply: how a .ply.gz mesh is read, in memory. The decompressed
// size is capped at 64 MiB here (4 GiB in tray) so that a bomb stops well inside -rss_limit_mb.
#include "core/error.h"
#include "fuzz_input.h"
#include "io/gzip.h"
#include "io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    std::string ply = tray::gunzip(tray::fuzz::as_text(data, size), size_t(64) << 20, "fuzz.ply.gz");
    tray::parse_ply(ply, "fuzz.ply.gz");
  } catch (const tray::InputError&) {
  }
  return 0;
}
