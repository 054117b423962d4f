#include "materials/opacity.h"

namespace tray {

float opacity(const Material& m, std::span<const Texture> textures, const TexturePoint& q) {
  float a = m.alpha();
  if (m.alpha_texture() >= 0) a *= eval_texture_alpha(textures[size_t(m.alpha_texture())], q);
  return a;
}

}  // namespace tray
