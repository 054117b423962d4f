#include "lights/area_light.h"

namespace tray {

Rgb AreaLight::textured_emission(const TexturePoint& q) const { return eval_texture(*emission, q); }

}  // namespace tray
