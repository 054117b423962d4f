#include "io/measured_file.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/error.h"
#include "core/math.h"
#include "io/pbrt_spectrum.h"

namespace tray {

namespace {

// The linear sRGB of a spectrum that is 1 at wavelength k of `lambda` and 0 at the others,
// piecewise linear between them and constant beyond the first and last: the spectra's colour
// is the sum of these weighted by their values.
std::vector<Rgb> wavelength_weights(const std::vector<float>& lambda) {
  const size_t n = lambda.size();
  std::vector<Rgb> w(n);
  for (size_t k = 0; k < n; ++k) {
    SampledSpectrum s;
    auto point = [&](double l, double v) {
      s.lambda.push_back(l);
      s.value.push_back(v);
    };
    if (k == 0) point(std::min(0.0, double(lambda[0]) - 1), 1.0);
    else point(lambda[k - 1], 0.0);
    point(lambda[k], 1.0);
    if (k + 1 == n) point(std::max(10000.0, double(lambda[k]) + 1), 1.0);
    else point(lambda[k + 1], 0.0);
    w[k] = reflectance_rgb(s);
  }
  return w;
}

}  // namespace

MeasuredBsdf measured_bsdf_from_tensor(const TensorFile& file) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", file.path, what)); };
  auto field = [&](const char* name, size_t dims, TensorField::Type type) -> const TensorField& {
    const TensorField& f = file.field(name);
    if (f.shape.size() != dims || f.type != type)
      fail(fmt::format("field \"{}\" must be a {}-dimensional array of {}", name, dims, type == TensorField::kFloat32 ? "float32" : "uint8"));
    for (uint64_t e : f.shape)
      if (e == 0) fail(fmt::format("field \"{}\" is empty", name));
    return f;
  };
  const TensorField& theta_i = field("theta_i", 1, TensorField::kFloat32);
  const TensorField& phi_i = field("phi_i", 1, TensorField::kFloat32);
  // The reflectance: spectra at wavelengths, or the database's RGB files' "rgb" (linear sRGB).
  const bool spectral = file.fields.count("spectra") || !file.fields.count("rgb");
  const char* colour_name = spectral ? "spectra" : "rgb";
  const TensorField* wavelengths = spectral ? &field("wavelengths", 1, TensorField::kFloat32) : nullptr;
  const TensorField& ndf = field("ndf", 2, TensorField::kFloat32);
  const TensorField& sigma = field("sigma", 2, TensorField::kFloat32);
  const TensorField& vndf = field("vndf", 4, TensorField::kFloat32);
  const TensorField& luminance = field("luminance", 4, TensorField::kFloat32);
  const TensorField& spectra = field(colour_name, 5, TensorField::kFloat32);
  const TensorField& description = field("description", 1, TensorField::kUInt8);
  field("jacobian", 1, TensorField::kUInt8);

  const uint64_t n_phi = phi_i.shape[0], n_theta = theta_i.shape[0], n_lambda = spectral ? wavelengths->shape[0] : 3;
  auto shape = [](const TensorField& f) {
    std::string s;
    for (uint64_t e : f.shape) s += (s.empty() ? "" : " x ") + std::to_string(e);
    return s;
  };
  if (vndf.shape[0] != n_phi || vndf.shape[1] != n_theta)
    fail(fmt::format("field \"vndf\" is {}, but phi_i and theta_i have {} and {} values", shape(vndf), n_phi, n_theta));
  if (luminance.shape[0] != n_phi || luminance.shape[1] != n_theta)
    fail(fmt::format("field \"luminance\" is {}, but phi_i and theta_i have {} and {} values", shape(luminance), n_phi, n_theta));
  if (spectra.shape[0] != n_phi || spectra.shape[1] != n_theta || spectra.shape[2] != n_lambda || spectra.shape[3] != luminance.shape[2] ||
      spectra.shape[4] != luminance.shape[3])
    fail(fmt::format("field \"{}\" is {}; phi_i, theta_i, {} and luminance give {} x {} x {} x {} x {}", colour_name, shape(spectra),
                     spectral ? "wavelengths" : "3 colours", n_phi, n_theta, n_lambda, luminance.shape[2], luminance.shape[3]));
  for (const TensorField* f : {&ndf, &sigma, &vndf, &luminance})
    if (f->shape[f->shape.size() - 1] < 2 || f->shape[f->shape.size() - 2] < 2 || f->shape[f->shape.size() - 1] > 65536 ||
        f->shape[f->shape.size() - 2] > 65536)
      fail("every table needs 2 to 65,536 values along each of its two axes");

  MeasuredBsdf b;
  b.path = file.path;
  b.description.assign(description.bytes.begin(), description.bytes.end());
  const std::vector<float> phi = phi_i.floats(), theta = theta_i.floats();
  const std::vector<float> lambda = spectral ? wavelengths->floats() : std::vector<float>{};
  b.isotropic = n_phi <= 2;
  if (!b.isotropic) {
    const float span = phi.back() - phi.front();
    if (!(span > 0) || std::lround(2 * kPi / span) != 1)
      fail(fmt::format("phi_i spans {} radians; tray reads anisotropic materials measured over the whole circle", span));
  }
  auto grid = [&](const char* name, const TensorField& f, std::vector<std::vector<float>> params, bool sampled, int channels,
                  std::vector<float> data) {
    const size_t d = f.shape.size();
    try {
      return PiecewiseLinear2D(data, int(f.shape[d - 1]), int(f.shape[d - 2]), std::move(params), sampled, channels);
    } catch (const std::invalid_argument& e) {
      fail(fmt::format("field \"{}\": {}", name, e.what()));
    }
    return PiecewiseLinear2D();
  };
  for (const auto& [name, f] : {std::pair<const char*, const TensorField*>{"ndf", &ndf}, {"sigma", &sigma}})
    for (float v : f->floats())
      if (!(v >= 0) || !std::isfinite(v)) fail(fmt::format("field \"{}\": a value is negative or not finite", name));
  b.ndf = grid("ndf", ndf, {}, false, 1, ndf.floats());
  b.sigma = grid("sigma", sigma, {}, false, 1, sigma.floats());
  b.vndf = grid("vndf", vndf, {phi, theta}, true, 1, vndf.floats());
  b.luminance = grid("luminance", luminance, {phi, theta}, true, 1, luminance.floats());

  // The colours interleaved: [phi][theta][lambda or channel][y][x] -> [phi][theta][y][x][rgb].
  for (float l : lambda)
    if (!std::isfinite(l)) fail("field \"wavelengths\": a wavelength is not finite");
  for (size_t k = 1; k < lambda.size(); ++k)
    if (!(lambda[k] > lambda[k - 1])) fail("field \"wavelengths\": the wavelengths must increase");
  const std::vector<Rgb> weights = spectral ? wavelength_weights(lambda) : std::vector<Rgb>{Rgb(1, 0, 0), Rgb(0, 1, 0), Rgb(0, 0, 1)};
  const std::vector<float> s = spectra.floats();
  const size_t nodes = size_t(spectra.shape[3] * spectra.shape[4]), slices = size_t(n_phi * n_theta);
  std::vector<float> rgb(slices * nodes * 3, 0.0f);
  for (size_t slice = 0; slice < slices; ++slice)
    for (size_t k = 0; k < size_t(n_lambda); ++k) {
      const float* in = s.data() + (slice * size_t(n_lambda) + k) * nodes;
      float* out = rgb.data() + slice * nodes * 3;
      for (size_t i = 0; i < nodes; ++i) {
        out[3 * i] += weights[k].r * in[i];
        out[3 * i + 1] += weights[k].g * in[i];
        out[3 * i + 2] += weights[k].b * in[i];
      }
    }
  b.rgb = grid(colour_name, spectra, {phi, theta}, false, 3, std::move(rgb));
  b.finish();
  return b;
}

const MeasuredBsdf* load_measured_bsdf(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const MeasuredBsdf>> loaded;
  std::error_code ec;
  std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (ec) key = path;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = loaded.find(key);
  if (it != loaded.end()) return it->second.get();
  auto b = std::make_unique<const MeasuredBsdf>(measured_bsdf_from_tensor(read_tensor_file(path)));
  return loaded.emplace(key, std::move(b)).first->second.get();
}

}  // namespace tray
