// How much of a cut-out surface is there at a point: the material's alpha times its alpha
// texture's value at the surface coordinates. Rays pass through with the complement
// (SceneGeometry::alpha_passes), and an emitting cut-out sends this fraction of its radiance
// to a light sample (AreaLight, MeshLight), so that both ways of reaching it agree.
#pragma once
#include <span>

#include "materials/material.h"
#include "textures/texture.h"

namespace tray {

// Out of line: cut-outs are rare, and their textures' dispatch would swell the callers.
[[gnu::noinline]] float opacity(const Material& m, std::span<const Texture> textures, const TexturePoint& q);

}  // namespace tray
