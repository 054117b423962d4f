// Tensor file bytes -> parse_tensor_file, and when they hold a measured BRDF's fields,
// measured_bsdf_from_tensor and a few evaluations and samples of it, which must be finite.
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_input.h"
#include "io/measured_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const tray::TensorFile f = tray::parse_tensor_file(std::vector<uint8_t>(data, data + size), "fuzz.bsdf");
    const tray::MeasuredBsdf b = tray::measured_bsdf_from_tensor(f);
    const tray::Measured m{&b};
    const tray::Vec3 dirs[] = {{0, 0, 1}, {0.6f, 0, 0.8f}, {-0.3f, 0.4f, 0.866f}, {0.99f, 0.1f, 0.0995f}};
    for (const tray::Vec3& wo : dirs)
      for (const tray::Vec3& wi : dirs) {
        const tray::Rgb v = m.eval(wo, wi);
        if (!v.is_finite() || !std::isfinite(m.pdf(wo, wi))) std::abort();
      }
    for (const tray::Vec3& wo : dirs) {
      auto s = m.sample(wo, 0.5f, tray::Vec2(0.3f, 0.7f));
      if (s && (!s->f.is_finite() || !std::isfinite(s->pdf))) std::abort();
    }
  } catch (const tray::InputError&) {
  }
  return 0;
}
