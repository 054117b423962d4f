// A procedural cloud: pbrt-v4's "cloud" medium, a density of noise that thins with altitude.
// The point p (in the medium's space; the cloud lies between altitudes y = 0 and 1) is scaled
// by `frequency`, displaced twice along noise's gradient (wisps, of amplitude 0.05 wispiness,
// halving), then five octaves of noise (weights 1/2, 1/4, ..., frequencies 1.99 apart) make
// the density d; (1 - y) 4.5 density d, clamped to [0, 1], plus 2 max(0, 0.5 - y) for a dense
// base, clamped again (Pharr, Jakob and Humphreys, pbrt-v4, media.h).
#pragma once
#include "core/vec.h"

namespace tray {

struct CloudDensity {
  float density = 1, wispiness = 1, frequency = 5;
  Vec3 p0{0.0f}, p1{1.0f};  // the box it fills, in the medium's space
  float operator()(Vec3 p) const;
  // At the point u of the box's unit cube.
  float at_unit(Vec3 u) const { return (*this)(p0 + (p1 - p0) * u); }
};

}  // namespace tray
