// A measured BRDF for tests: the tables of the RGL database's representation (materials/
// measured.h) filled from an isotropic Trowbridge-Reitz (GGX) distribution of roughness alpha,
// with a reflectance spectrum that is the same at every angle.
#pragma once
#include <cmath>
#include <vector>

#include "io/tensor_writer.h"

namespace tray::measured_test {

struct Ggx {
  double alpha = 0.4;
  int n_theta_o = 9;  // tabulated theta_o, at theta = (k / (n - 1))^2 pi / 2 as the tables' u
  int n_x = 33, n_y = 17;  // ndf, sigma and vndf nodes along u_theta and u_phi
  int n_s = 5;             // luminance and spectra nodes per axis
  // Tabulated as an anisotropic material would be: at n_phi_o azimuths of wo over the circle,
  // with wm's azimuth absolute instead of relative to wo's.
  bool anisotropic = false;
  int n_phi_o = 5;
  // The reflectance as an RGB file holds it ("rgb", these three channels) instead of spectra.
  bool rgb_file = false;
  float rgb[3] = {0.8f, 0.5f, 0.2f};
  std::vector<float> lambda{400, 500, 600, 700};
  std::vector<float> reflectance{0.8f, 0.8f, 0.8f, 0.8f};

  static double u_to_theta(double u) { return u * u * M_PI / 2; }
  static double u_to_phi(double u) { return (2 * u - 1) * M_PI; }
  double theta_o(int k) const { return u_to_theta(double(k) / (n_theta_o - 1)); }
  double phi_o(int j) const { return anisotropic ? -M_PI + 2 * M_PI * j / (n_phi_o - 1) : 0.0; }
  int phi_count() const { return anisotropic ? n_phi_o : 1; }
  double d(double cos_m) const {
    if (cos_m <= 0) return 0;
    const double c2 = cos_m * cos_m, t2 = (1 - c2) / c2, a2 = alpha * alpha;
    return 1 / (M_PI * a2 * c2 * c2 * (1 + t2 / a2) * (1 + t2 / a2));
  }
  // Projected area cos(theta) (1 + Lambda(theta)) of Smith's model.
  double sigma(double theta) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return 0.5 * c + 0.5 * std::sqrt(c * c + alpha * alpha * s * s);
  }

  std::vector<uint8_t> file() const {
    using namespace tensor_test;
    std::vector<float> theta_i, ndf, sig, vndf, lum, spectra;
    for (int k = 0; k < n_theta_o; ++k) theta_i.push_back(float(theta_o(k)));
    for (int y = 0; y < n_y; ++y)
      for (int x = 0; x < n_x; ++x) {
        const double t = u_to_theta(double(x) / (n_x - 1));
        ndf.push_back(float(d(std::cos(t))));
        sig.push_back(float(sigma(t)));
      }
    std::vector<float> phi_i;
    for (int j = 0; j < phi_count(); ++j) phi_i.push_back(float(phi_o(j)));
    for (int j = 0; j < phi_count(); ++j)
      for (int k = 0; k < n_theta_o; ++k) {
        const double to = theta_o(k), po = phi_o(j);
        const double wo[3] = {std::sin(to) * std::cos(po), std::sin(to) * std::sin(po), std::cos(to)};
        for (int y = 0; y < n_y; ++y)
          for (int x = 0; x < n_x; ++x) {
            // D_wo(m) on the square of u(m) (dw/du = 2 pi^2 u sin theta); an isotropic table's
            // phi is relative to wo's (here 0).
            const double u = double(x) / (n_x - 1), t = u_to_theta(u), p = u_to_phi(double(y) / (n_y - 1));
            const double m[3] = {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
            const double dot = std::max(0.0, wo[0] * m[0] + wo[1] * m[1] + wo[2] * m[2]);
            vndf.push_back(float(d(m[2]) * dot / sigma(to) * 2 * M_PI * M_PI * u * std::sin(t)));
          }
        for (int i = 0; i < n_s * n_s; ++i) lum.push_back(1.0f);
        if (rgb_file)
          for (float r : rgb)
            for (int i = 0; i < n_s * n_s; ++i) spectra.push_back(r);
        else
          for (float r : reflectance)
            for (int i = 0; i < n_s * n_s; ++i) spectra.push_back(r);
      }
    const uint64_t nt = uint64_t(n_theta_o), ny = uint64_t(n_y), nx = uint64_t(n_x), ns = uint64_t(n_s), np = uint64_t(phi_count());
    std::vector<Array> fields{floats("theta_i", {nt}, theta_i), floats("phi_i", {np}, phi_i), floats("ndf", {ny, nx}, ndf),
                              floats("sigma", {ny, nx}, sig), floats("vndf", {np, nt, ny, nx}, vndf),
                              floats("luminance", {np, nt, ns, ns}, lum), bytes("description", "GGX, alpha 0.4"),
                              bytes("jacobian", std::string(1, '\1'))};
    if (rgb_file) {
      fields.push_back(floats("rgb", {np, nt, 3, ns, ns}, spectra));
    } else {
      fields.push_back(floats("wavelengths", {uint64_t(lambda.size())}, lambda));
      fields.push_back(floats("spectra", {np, nt, uint64_t(lambda.size()), ns, ns}, spectra));
    }
    return encode(fields);
  }
};

}  // namespace tray::measured_test
