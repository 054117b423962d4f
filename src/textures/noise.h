// Perlin's gradient noise and its sums over octaves, the basis of procedural textures
// (pbrt's "fbm", "wrinkled", "windy", "marble" and "dots").
//
// noise(p) is Perlin's improved noise (Perlin 2002, "Improving Noise"): pseudo-random
// gradients at the integer lattice, chosen by hashing the lattice point through his table of
// 256 values, blended with the quintic 6t^5 - 15t^4 + 10t^3. It is 0 at every lattice point,
// lies in about [-1, 1], repeats every 256 units and averages 0. The gradient choice and the
// hash order are pbrt's (Pharr, Jakob and Humphreys, "Physically Based Rendering", 4th ed.,
// section 10.6.2), so that pbrt's scenes get pbrt's patterns.
#pragma once
#include "core/vec.h"

namespace tray {

float perlin_noise(Vec3 p);
// The same noise without SIMD: the portable build's perlin_noise, and what the x86-64-v3
// build's eight-lane version is checked against bit for bit.
float perlin_noise_scalar(Vec3 p);
// The gradient of perlin_noise at p (pbrt's DNoise), analytic: the blend weights' derivatives
// times the corners' values plus the weights times the corners' gradients.
Vec3 perlin_noise_gradient(Vec3 p);

// Fractional Brownian motion: sum over i < octaves of omega^i noise(1.99^i p) (pbrt's FBm
// without filtering: every octave is kept, and pixel sampling averages the finest).
float fbm(Vec3 p, float omega, int octaves);

// Turbulence: the same sum of |noise|, plus pbrt's mean 0.2 for the octave beyond the last.
float turbulence(Vec3 p, float omega, int octaves);

}  // namespace tray
