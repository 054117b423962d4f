// OBJ bytes -> load_obj, then each material -> mtl_material. The input up to its first NUL byte
// is the OBJ file; whatever follows is written beside it as fuzz.mtl, which the OBJ may name
// with "mtllib fuzz.mtl".
#include "core/error.h"
#include "fuzz_input.h"
#include "io/mtl_material.h"
#include "io/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view in = tray::fuzz::as_text(data, size);
  size_t nul = in.find('\0');
  std::string_view mtl = nul == std::string_view::npos ? std::string_view() : in.substr(nul + 1);
  tray::fuzz::write_file("fuzz.mtl", mtl);
  std::string obj = tray::fuzz::write_file("fuzz.obj", in.substr(0, nul));
  try {
    tray::ObjMesh mesh = tray::load_obj(obj);
    for (const tray::ObjMaterial& m : mesh.materials) {
      tray::MtlMaterial mm = tray::mtl_material(m, !m.map_kd.empty(), !m.map_pr.empty(), !m.map_ks.empty());
      // A material never reflects more than it receives.
      tray::Rgb a = mm.material.albedo_estimate();
      if (!(a.max() <= 1.0001f)) __builtin_trap();
    }
  } catch (const tray::InputError&) {
  }
  return 0;
}
