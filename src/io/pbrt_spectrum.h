// Spectra of pbrt-v4 scenes as tray's linear sRGB colours.
//
// A spectrum s(lambda) becomes CIE 1931 XYZ by integration against the colour-matching
// functions (CIE 1931 2-degree observer, tabulated every 10 nm from 380 to 780 nm and
// interpolated linearly), then linear sRGB (IEC 61966-2-1 primaries, D65 white):
//
//   lights       XYZ = integral(xyz_bar s) / integral(y_bar s)         pbrt-v4 scales every light
//                                                                     spectrum to luminance 1
//                                                                     before its "scale"
//   reflectances XYZ = integral(xyz_bar s D65) / integral(y_bar D65)   the colour under D65
//
// Both are divided per channel by the colour of the D65 table itself, so that a constant
// spectrum becomes exactly grey and D65 exactly white. Blackbody spectra follow Planck's law;
// pbrt normalises them to a peak of 1, which matters only for reflectances.
#pragma once
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "core/vec.h"

namespace tray {

struct Xyz {
  double x = 0, y = 0, z = 0;
};

// Linear sRGB of XYZ (the standard matrix, D65 white).
Rgb xyz_to_linear_srgb(const Xyz& c);
// xy chromaticity of XYZ.
Vec2 chromaticity(const Xyz& c);

// Spectral radiance of a black body at `temperature` kelvin, wavelength in nm (Planck's law, SI
// units per metre of wavelength).
double planck(double lambda_nm, double temperature);

// A spectrum as wavelength (nm) / value pairs, linear between them and zero outside.
struct SampledSpectrum {
  std::vector<double> lambda, value;
  double operator()(double l) const;
};

// XYZ of a spectrum, integrated against the colour-matching functions (unnormalised).
Xyz sampled_xyz(const SampledSpectrum& s);
Xyz blackbody_xyz(double temperature);
Xyz d65_xyz();

// Colour of a light of the spectrum, normalised to luminance 1 (see above).
Rgb light_rgb(const Xyz& emitted);
// Colour of a reflectance (or any unitless spectrum) under D65.
Rgb reflectance_rgb(const SampledSpectrum& s);
// Colour of a blackbody light of luminance 1, and of pbrt's peak-normalised blackbody spectrum
// used as a reflectance.
Rgb blackbody_light_rgb(double temperature);
Rgb blackbody_reflectance_rgb(double temperature);
// Radiance of pbrt's peak-normalised blackbody spectrum as it emits (a grid medium's
// "temperature"): the colour of a blackbody light times the spectrum's luminance,
// integral(y_bar s) / integral(y_bar).
Rgb blackbody_emission_rgb(double temperature);

// pbrt-v4's named spectra, as colours: the metals' eta and k ("metal-Cu-eta", ...), glasses'
// indices of refraction ("glass-BK7", ... at the sodium d line, 587.6 nm), and standard
// illuminants ("stdillum-D65", "stdillum-A", "stdillum-F1".."F12", "illum-acesD60") as lights
// of luminance 1.
struct NamedSpectrum {
  Rgb rgb;
  bool illuminant = false;  // a light's colour rather than a material constant
  bool dispersive = false;  // varies with wavelength in pbrt beyond what RGB can hold (glass)
};
std::optional<NamedSpectrum> named_spectrum(std::string_view name);

// pbrt-v4's RGB colour spaces (its ColorSpace directive): the xy chromaticities of their
// primaries and of their illuminant's white. "srgb" (Rec. 709 primaries, D65), "rec2020"
// (ITU-R BT.2020, D65), "dci-p3" (DCI-P3 primaries, D65, as pbrt-v4 defines it) and
// "aces2065-1" (ACES AP0 primaries, the ACES white near D60; SMPTE ST 2065-1).
struct RgbColorSpace {
  Vec2 r, g, b, white;
  bool is_srgb = false;
};
std::optional<RgbColorSpace> rgb_color_space(std::string_view name);

// A colour given in colour space `cs` as tray's linear sRGB. A reflectance (or any unitless
// colour) keeps its white: through XYZ with the white of cs adapted to D65 by the Bradford
// transform (Lam 1985), as pbrt-v4's RGB reflectance spectra are white for (1, 1, 1) in every
// space. A light is not adapted: white light of cs is its illuminant's colour (a slightly warm
// white for ACES), as pbrt-v4 multiplies an RGB light's spectrum by the space's illuminant.
// Colours outside sRGB's gamut have negative channels.
Rgb to_linear_srgb(Rgb c, const RgbColorSpace& cs, bool light);
// The same as a matrix (row-major) that takes a colour of cs to linear sRGB, for many colours,
// and its inverse, which takes linear sRGB to cs.
std::array<float, 9> to_linear_srgb_matrix(const RgbColorSpace& cs, bool light);
std::array<float, 9> from_linear_srgb_matrix(const RgbColorSpace& cs, bool light);
// ACES AP1 with the ACES white (ACEScg's working space), which pbrt-v4 does not name.
RgbColorSpace acescg_color_space();

}  // namespace tray
