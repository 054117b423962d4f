// How much of a cut-out surface is there at a point: the material's alpha times its alpha
// texture's value at the surface coordinates. Rays pass through with the complement
// (SceneGeometry::alpha_passes), and an emitting cut-out sends this fraction of its radiance
// to a light sample (AreaLight, MeshLight), so that both ways of reaching it agree.
#pragma once
#include <span>

#include "materials/material.h"
#include "textures/texture.h"

namespace tray {

inline float opacity(const Material& m, std::span<const Texture> textures, const TexturePoint& q) {
  float a = m.alpha();
  if (m.alpha_texture() >= 0) a *= eval_texture_alpha(textures[size_t(m.alpha_texture())], q);
  return a;
}

}  // namespace tray
