// What the surface and the volumetric path tracers share.
#pragma once
#include "scene/scene.h"

namespace tray {

// Veach's power heuristic (beta = 2) for strategy f against strategy g, with densities already
// multiplied by their sample counts.
inline float power_heuristic(float f, float g) {
  float f2 = f * f, g2 = g * g;
  return f2 + g2 > 0 ? f2 / (f2 + g2) : 0.0f;
}

// The shading normal of a material with a normal map and/or a bump map (the normal map
// first). Out of line: most materials have neither, and the paths' loops stay small.
[[gnu::noinline]] Vec3 mapped_normal(const Scene& scene, const Material& mat, const Hit& hit, const SurfacePoint& sp);

}  // namespace tray
