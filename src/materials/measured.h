// Measured BRDFs in the representation of Dupuy and Jakob 2018, "An Adaptive Parameterization
// for Efficient Material Acquisition and Rendering" (ACM TOG 37(6)), as the RGL material
// database publishes them (".bsdf" tensor files, io/measured_file.h) and pbrt-v4 and Mitsuba
// render them.
//
// A material was measured along directions drawn from its own visible normal distribution
// (VNDF), so its tables live on the unit square of that warp. In the local frame, with wo the
// direction toward the viewer (the "incident" direction of the measurement) and wm the half
// vector of wo and wi:
//
//   u(w)   = (sqrt(2 theta / pi), (phi + pi) / (2 pi))   a direction on the unit square
//   ndf    D(wm) on the square of u(wm)
//   sigma  the projected area sigma(wo) = integral D(m) max(0, wo . m) dm, on u(wo)
//   vndf   a density on u(wm) for each tabulated (phi_o, theta_o); its inverse maps u(wm) to
//          the "sample" square, on which
//   rgb    the reflectance factor R (the database's spectra, integrated to linear sRGB under
//          D65 at load) and
//   luminance  a density proportional to R's luminance, are tabulated
//
//   f(wo, wi) = R(s) D(wm) / (4 sigma(wo) |cos theta_i|),   s = vndf^-1(u(wm))
//
// (Dupuy and Jakob, eq. 12, with the projected area of Heitz 2014 for the VNDF's
// normalisation). Sampling draws s from the luminance, u(wm) = vndf(s), and reflects wo about
// wm; the density of wi is vndf_pdf lum_pdf / (4 (wo . wm) 2 pi^2 u_theta sin theta_m), the last
// factors the Jacobians of the reflection and of u (2 pi^2 u_theta sin theta_m = dw / du).
// Isotropic materials (at most two tabulated phi_o) store wm's azimuth relative to wo's.
// Both sides of the surface reflect alike (wo below is mirrored), as in pbrt-v4.
#pragma once
#include <optional>
#include <string>

#include "core/piecewise_linear_2d.h"
#include "materials/bsdf_sample.h"

namespace tray {

struct MeasuredBsdf {
  std::string path;
  PiecewiseLinear2D ndf, sigma, vndf, luminance, rgb;  // vndf, luminance, rgb take (phi_o, theta_o)
  bool isotropic = true;
  Rgb albedo{0.5f};  // directional albedo at theta_o = 30 degrees (set by finish())
  std::string description;

  // Computes the albedo estimate once the tables are set.
  void finish();
};

struct Measured {
  const MeasuredBsdf* data = nullptr;  // shared, never owned: io/measured_file.h keeps it

  static constexpr uint8_t flags() { return kLobeReflection | kLobeGlossy; }
  Rgb eval(Vec3 wo, Vec3 wi) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const;
  Rgb albedo_estimate() const { return data ? data->albedo : Rgb(0.0f); }
};

}  // namespace tray
