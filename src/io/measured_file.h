// Measured BRDFs from the RGL database's tensor files (materials/measured.h).
#pragma once
#include <string>

#include "io/tensor_file.h"
#include "materials/measured.h"

namespace tray {

// The BRDF of a tensor file's fields (theta_i, phi_i, ndf, sigma, vndf, luminance, spectra and
// wavelengths; description and jacobian as pbrt-v4 requires them). The spectra are
// reflectances, piecewise linear between their wavelengths and constant beyond, turned into
// linear sRGB under D65 as every reflectance spectrum of tray is (io/pbrt_spectrum.h). The
// database's RGB files hold "rgb" (three channels, linear sRGB) instead of spectra and
// wavelengths. Throws InputError naming the file and the field that is missing or malformed.
MeasuredBsdf measured_bsdf_from_tensor(const TensorFile& file);

// The BRDF of a file, read once per path and kept for the life of the program (materials that
// name it share it).
const MeasuredBsdf* load_measured_bsdf(const std::string& path);

}  // namespace tray
