#include "io/pbrt_spectrum.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tray {

namespace {

// CIE 1931 2-degree colour-matching functions x_bar, y_bar, z_bar, 380..780 nm every 10 nm
// (CIE 15:2004, table T.4), and the relative spectral power of CIE illuminant D65 at the same
// wavelengths (CIE S 014-2).
constexpr double kFirst = 380, kStep = 10;
constexpr int kCount = 41;
constexpr std::array<std::array<double, 4>, kCount> kTable{{
    {0.001368, 0.000039, 0.006450, 49.9755}, {0.004243, 0.000120, 0.020050, 54.6482},
    {0.014310, 0.000396, 0.067850, 82.7549}, {0.043510, 0.001210, 0.207400, 91.4860},
    {0.134380, 0.004000, 0.645600, 93.4318}, {0.283900, 0.011600, 1.385600, 86.6823},
    {0.348280, 0.023000, 1.747060, 104.865}, {0.336200, 0.038000, 1.772110, 117.008},
    {0.290800, 0.060000, 1.669200, 117.812}, {0.195360, 0.090980, 1.287640, 114.861},
    {0.095640, 0.139020, 0.812950, 115.923}, {0.032010, 0.208020, 0.465180, 108.811},
    {0.004900, 0.323000, 0.272000, 109.354}, {0.009300, 0.503000, 0.158200, 107.802},
    {0.063270, 0.710000, 0.078250, 104.790}, {0.165500, 0.862000, 0.042160, 107.689},
    {0.290400, 0.954000, 0.020300, 104.405}, {0.433450, 0.994950, 0.008750, 104.046},
    {0.594500, 0.995000, 0.003900, 100.000}, {0.762100, 0.952000, 0.002100, 96.3342},
    {0.916300, 0.870000, 0.001650, 95.7880}, {1.026300, 0.757000, 0.001100, 88.6856},
    {1.062200, 0.631000, 0.000800, 90.0062}, {1.002600, 0.503000, 0.000340, 89.5991},
    {0.854450, 0.381000, 0.000190, 87.6987}, {0.642400, 0.265000, 0.000050, 83.2886},
    {0.447900, 0.175000, 0.000020, 83.6992}, {0.283500, 0.107000, 0.000000, 80.0268},
    {0.164900, 0.061000, 0.000000, 80.2146}, {0.087400, 0.032000, 0.000000, 82.2778},
    {0.046770, 0.017000, 0.000000, 78.2842}, {0.022700, 0.008210, 0.000000, 69.7213},
    {0.011359, 0.004102, 0.000000, 71.6091}, {0.005790, 0.002091, 0.000000, 74.3490},
    {0.002899, 0.001047, 0.000000, 61.6040}, {0.001440, 0.000520, 0.000000, 69.8856},
    {0.000690, 0.000249, 0.000000, 75.0870}, {0.000332, 0.000120, 0.000000, 63.5927},
    {0.000166, 0.000060, 0.000000, 46.4182}, {0.000083, 0.000030, 0.000000, 66.8054},
    {0.000042, 0.000015, 0.000000, 63.3828},
}};

// The table's column c at wavelength l, linear between entries, zero outside.
double table(int c, double l) {
  double x = (l - kFirst) / kStep;
  if (x < 0 || x > kCount - 1) return 0;
  int i = std::min(int(x), kCount - 2);
  double t = x - i;
  return kTable[size_t(i)][size_t(c)] * (1 - t) + kTable[size_t(i) + 1][size_t(c)] * t;
}

// Integrates xyz_bar(l) s(l) dl by the midpoint rule on 1 nm steps.
template <typename F>
Xyz integrate(F&& s) {
  Xyz r;
  for (double l = kFirst + 0.5; l < kFirst + kStep * (kCount - 1); l += 1) {
    double v = s(l);
    r.x += table(0, l) * v;
    r.y += table(1, l) * v;
    r.z += table(2, l) * v;
  }
  return r;
}

Rgb raw_srgb(const Xyz& c) {
  return Rgb(float(3.2404542 * c.x - 1.5371385 * c.y - 0.4985314 * c.z),
             float(-0.9692660 * c.x + 1.8760108 * c.y + 0.0415560 * c.z),
             float(0.0556434 * c.x - 0.2040259 * c.y + 1.0572252 * c.z));
}

// The colour of the D65 table (near (1, 1, 1)); every conversion divides by it.
const Rgb& white() {
  static const Rgb w = [] {
    Xyz d = d65_xyz();
    return raw_srgb({d.x / d.y, 1.0, d.z / d.y});
  }();
  return w;
}

Rgb balanced(const Xyz& c) {
  Rgb v = raw_srgb(c);
  const Rgb& w = white();
  return Rgb(v.r / w.r, v.g / w.g, v.b / w.b);
}

// A light of chromaticity (x, y) and luminance 1.
Rgb light_of_chromaticity(double x, double y) { return balanced({x / y, 1.0, (1 - x - y) / y}); }

// RGB eta and k of metals, as RGB renderers commonly tabulate them from measured spectral
// data (Palik, Handbook of Optical Constants of Solids, 1985): an approximation of pbrt's
// spectral values, whose reflectance colours they reproduce closely. MgO and TiO2 are
// dielectrics in the visible (k = 0), given by their indices at 650, 550 and 450 nm.
struct MetalRgb {
  std::string_view name;
  Rgb eta, k;
};
constexpr MetalRgb kMetals[] = {
    {"Ag", {0.155f, 0.117f, 0.138f}, {4.828f, 3.122f, 2.147f}},
    {"Al", {1.657f, 0.880f, 0.521f}, {9.224f, 6.270f, 4.837f}},
    {"Au", {0.143f, 0.375f, 1.442f}, {3.983f, 2.386f, 1.603f}},
    {"Cu", {0.200f, 0.924f, 1.102f}, {3.912f, 2.452f, 2.142f}},
    {"CuZn", {0.444f, 0.527f, 1.094f}, {3.695f, 2.765f, 1.829f}},
    {"MgO", {1.732f, 1.738f, 1.753f}, {0.0f, 0.0f, 0.0f}},
    {"TiO2", {2.580f, 2.650f, 2.800f}, {0.0f, 0.0f, 0.0f}},
};

// Glasses: refractive index n_d (587.6 nm) from the SCHOTT catalogue.
struct Glass {
  std::string_view name;
  float n;
};
constexpr Glass kGlasses[] = {
    {"glass-BK7", 1.5168f},  {"glass-BAF10", 1.6700f}, {"glass-FK51A", 1.4866f}, {"glass-LASF9", 1.8503f},
    {"glass-F5", 1.6727f},   {"glass-F10", 1.7283f},   {"glass-F11", 1.7847f},
};

// CIE standard illuminants by chromaticity (CIE 15:2004, 2-degree observer).
struct Illuminant {
  std::string_view name;
  double x, y;
};
constexpr Illuminant kIlluminants[] = {
    {"stdillum-D50", 0.3457, 0.3585}, {"stdillum-F1", 0.3131, 0.3373},  {"stdillum-F2", 0.3721, 0.3751},
    {"stdillum-F3", 0.4091, 0.3941},  {"stdillum-F4", 0.4402, 0.4031},  {"stdillum-F5", 0.3138, 0.3452},
    {"stdillum-F6", 0.3779, 0.3882},  {"stdillum-F7", 0.3129, 0.3292},  {"stdillum-F8", 0.3458, 0.3586},
    {"stdillum-F9", 0.3741, 0.3727},  {"stdillum-F10", 0.3458, 0.3588}, {"stdillum-F11", 0.3805, 0.3769},
    {"stdillum-F12", 0.4370, 0.4042}, {"illum-acesD60", 0.32168, 0.33767},
};

}  // namespace

Rgb xyz_to_linear_srgb(const Xyz& c) { return raw_srgb(c); }

namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) m[i][j] += a[i][k] * b[k][j];
  return m;
}
std::array<double, 3> apply(const Mat3& m, const std::array<double, 3>& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}
Mat3 inverse(const Mat3& m) {
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  Mat3 r;
  r[0] = {(m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det,
          (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det};
  r[1] = {(m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det,
          (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det};
  r[2] = {(m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det,
          (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det};
  return r;
}
std::array<double, 3> xyz_of(Vec2 xy) { return {double(xy.x) / xy.y, 1.0, (1.0 - xy.x - xy.y) / xy.y}; }

// RGB to XYZ of a space: its primaries' XYZ as columns, scaled so that (1, 1, 1) is its white
// of luminance 1.
Mat3 rgb_to_xyz(const RgbColorSpace& cs) {
  Mat3 p;
  const std::array<double, 3> cols[3] = {xyz_of(cs.r), xyz_of(cs.g), xyz_of(cs.b)};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p[i][j] = cols[j][i];
  const std::array<double, 3> s = apply(inverse(p), xyz_of(cs.white));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p[i][j] *= s[j];
  return p;
}

// The Bradford cone response (Lam 1985) and the von Kries scaling between two whites in it.
Mat3 bradford(Vec2 from, Vec2 to) {
  const Mat3 b = {{{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}}};
  const auto s = apply(b, xyz_of(from)), d = apply(b, xyz_of(to));
  const Mat3 scale = {{{d[0] / s[0], 0, 0}, {0, d[1] / s[1], 0}, {0, 0, d[2] / s[2]}}};
  return multiply(inverse(b), multiply(scale, b));
}

const RgbColorSpace kSrgb{{0.64f, 0.33f}, {0.30f, 0.60f}, {0.15f, 0.06f}, {0.3127f, 0.3290f}, true};

}  // namespace

std::optional<RgbColorSpace> rgb_color_space(std::string_view name) {
  if (name == "srgb") return kSrgb;
  if (name == "rec2020") return RgbColorSpace{{0.708f, 0.292f}, {0.170f, 0.797f}, {0.131f, 0.046f}, {0.3127f, 0.3290f}};
  if (name == "dci-p3") return RgbColorSpace{{0.680f, 0.320f}, {0.265f, 0.690f}, {0.150f, 0.060f}, {0.3127f, 0.3290f}};
  if (name == "aces2065-1") return RgbColorSpace{{0.7347f, 0.2653f}, {0.0f, 1.0f}, {0.0001f, -0.077f}, {0.32168f, 0.33767f}};
  return std::nullopt;
}

namespace {

Mat3 srgb_matrix(const RgbColorSpace& cs, bool light) {
  Mat3 m = rgb_to_xyz(cs);
  if (!light) m = multiply(bradford(cs.white, kSrgb.white), m);
  return multiply(inverse(rgb_to_xyz(kSrgb)), m);
}

std::array<float, 9> flat(const Mat3& m) {
  std::array<float, 9> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[size_t(3 * i + j)] = float(m[size_t(i)][size_t(j)]);
  return out;
}

}  // namespace

Rgb to_linear_srgb(Rgb c, const RgbColorSpace& cs, bool light) {
  if (cs.is_srgb) return c;
  const auto v = apply(srgb_matrix(cs, light), {c.r, c.g, c.b});
  // Rounding would leave a white's channels a few ulps past 1, which reflectances may not be.
  auto snap = [](double x) { return std::fabs(x - 1) < 1e-6 ? 1.0f : std::fabs(x) < 1e-9 ? 0.0f : float(x); };
  return {snap(v[0]), snap(v[1]), snap(v[2])};
}

std::array<float, 9> to_linear_srgb_matrix(const RgbColorSpace& cs, bool light) { return flat(srgb_matrix(cs, light)); }
std::array<float, 9> from_linear_srgb_matrix(const RgbColorSpace& cs, bool light) { return flat(inverse(srgb_matrix(cs, light))); }

RgbColorSpace acescg_color_space() { return {{0.713f, 0.293f}, {0.165f, 0.830f}, {0.128f, 0.044f}, {0.32168f, 0.33767f}}; }

Vec2 chromaticity(const Xyz& c) {
  double s = c.x + c.y + c.z;
  return s > 0 ? Vec2(float(c.x / s), float(c.y / s)) : Vec2(0, 0);
}

double planck(double lambda_nm, double temperature) {
  if (temperature <= 0) return 0;
  constexpr double c = 299792458.0, h = 6.62607015e-34, kb = 1.380649e-23;
  double l = lambda_nm * 1e-9;
  return 2 * h * c * c / (std::pow(l, 5) * (std::exp(h * c / (l * kb * temperature)) - 1));
}

double SampledSpectrum::operator()(double l) const {
  if (lambda.empty() || l < lambda.front() || l > lambda.back()) return 0;
  size_t i = size_t(std::upper_bound(lambda.begin(), lambda.end(), l) - lambda.begin());
  if (i == 0) return value.front();
  if (i >= lambda.size()) return value.back();
  double t = (l - lambda[i - 1]) / (lambda[i] - lambda[i - 1]);
  return value[i - 1] * (1 - t) + value[i] * t;
}

Xyz sampled_xyz(const SampledSpectrum& s) { return integrate(s); }
Xyz blackbody_xyz(double temperature) { return integrate([&](double l) { return planck(l, temperature); }); }
Xyz d65_xyz() { return integrate([](double l) { return table(3, l); }); }

Rgb light_rgb(const Xyz& e) {
  if (!(e.y > 0)) return Rgb(0.0f);
  return balanced({e.x / e.y, 1.0, e.z / e.y});
}

Rgb reflectance_rgb(const SampledSpectrum& s) {
  Xyz c = integrate([&](double l) { return s(l) * table(3, l); });
  double n = d65_xyz().y;
  return balanced({c.x / n, c.y / n, c.z / n});
}

Rgb blackbody_light_rgb(double temperature) { return light_rgb(blackbody_xyz(temperature)); }

Rgb blackbody_reflectance_rgb(double temperature) {
  // Normalised to a peak of 1: the peak is at Wien's displacement wavelength.
  double peak = planck(2.897771955e6 / temperature, temperature);
  Xyz c = integrate([&](double l) { return planck(l, temperature) / peak * table(3, l); });
  double n = d65_xyz().y;
  return balanced({c.x / n, c.y / n, c.z / n});
}

Rgb blackbody_emission_rgb(double temperature) {
  const double peak = planck(2.897771955e6 / temperature, temperature);
  const Xyz c = integrate([&](double l) { return planck(l, temperature) / peak; });
  const double y_bar = integrate([](double) { return 1.0; }).y;
  return light_rgb(c) * float(c.y / y_bar);
}

std::optional<NamedSpectrum> named_spectrum(std::string_view name) {
  if (name == "stdillum-D65") return NamedSpectrum{Rgb(1.0f), true, false};
  if (name == "stdillum-A") return NamedSpectrum{blackbody_light_rgb(2856), true, false};
  for (const auto& i : kIlluminants)
    if (i.name == name) return NamedSpectrum{light_of_chromaticity(i.x, i.y), true, false};
  for (const auto& g : kGlasses)
    if (g.name == name) return NamedSpectrum{Rgb(g.n), false, true};
  constexpr std::string_view prefix = "metal-";
  if (name.substr(0, prefix.size()) == prefix) {
    std::string_view rest = name.substr(prefix.size());
    for (const auto& m : kMetals) {
      if (rest.substr(0, m.name.size()) != m.name) continue;
      std::string_view which = rest.substr(m.name.size());
      if (which == "-eta") return NamedSpectrum{m.eta, false, false};
      if (which == "-k") return NamedSpectrum{m.k, false, false};
    }
  }
  return std::nullopt;
}

}  // namespace tray
