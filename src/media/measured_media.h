// Measured scattering coefficients of real materials, by name: the media of pbrt-v4's
// "preset" (MakeNamedMedium) and "name" (the subsurface material).
#pragma once
#include <optional>
#include <string_view>

#include "core/vec.h"

namespace tray {

struct MeasuredMedium {
  Rgb sigma_s, sigma_a;  // per millimetre; sigma_s is the reduced scattering coefficient for the
                         // first twelve (measured for diffusion, to be used with g = 0)
};

// The coefficients of the medium of that name, or nullopt.
std::optional<MeasuredMedium> measured_medium(std::string_view name);

// The single-scattering albedo whose semi-infinite medium, under a boundary of index eta,
// reflects the fraction rd of diffuse light in the diffusion dipole's closed form (Jensen,
// Marschner, Levoy and Hanrahan 2001, "A Practical Model for Subsurface Light Transport",
// eqs. 5 and the total diffuse reflectance), found by bisection; rd in [0, 1).
float albedo_for_diffuse_reflectance(float rd, float eta);

}  // namespace tray
