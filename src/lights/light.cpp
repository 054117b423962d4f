#include "lights/light.h"

namespace tray {

std::optional<LightSample> sample_li(const Light& l, Vec3 ref, Vec2 u) {
  return std::visit([&](const auto& x) { return x.sample_li(ref, u); }, l);
}

}  // namespace tray
