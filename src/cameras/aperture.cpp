#include "cameras/aperture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace tray {

namespace {

constexpr int kBuiltinSize = 256;  // texels a side of the built-in shapes (pbrt-v4's 256)
constexpr int kSubsamples = 4;     // per texel and axis, so that polygon edges are antialiased

struct P2 {
  double x, y;
};

// Even-odd rule against a closed polygon.
bool inside(const std::vector<P2>& poly, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const P2 a = poly[i], b = poly[j];
    if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

// The texels of f over [-1, 1]^2 (rows from y = -1 up), each the mean of its subsamples.
std::vector<float> rasterize(const std::function<double(double, double)>& f) {
  std::vector<float> v(size_t(kBuiltinSize) * kBuiltinSize);
  const double texel = 2.0 / kBuiltinSize, sub = texel / kSubsamples;
  for (int j = 0; j < kBuiltinSize; ++j)
    for (int i = 0; i < kBuiltinSize; ++i) {
      double sum = 0;
      for (int b = 0; b < kSubsamples; ++b)
        for (int a = 0; a < kSubsamples; ++a) sum += f(-1 + i * texel + (a + 0.5) * sub, -1 + j * texel + (b + 0.5) * sub);
      v[size_t(j) * kBuiltinSize + size_t(i)] = float(sum / (kSubsamples * kSubsamples));
    }
  return v;
}

}  // namespace

std::optional<Aperture> Aperture::builtin(std::string_view name) {
  // Each shape is drawn (a million subsamples) the first time it is asked for, then copied.
  if (name == "gaussian") return kept<0>(name);
  if (name == "square") return kept<1>(name);
  if (name == "pentagon") return kept<2>(name);
  if (name == "star") return kept<3>(name);
  return std::nullopt;
}

Aperture Aperture::draw(std::string_view name) {
  using std::numbers::pi;
  // pbrt-v4 draws these with +y down (its image is turned over before use), so they are
  // evaluated here at (x, -y) to lie in lens space as they do there.
  std::function<double(double, double)> f;
  if (name == "gaussian") {
    f = [](double x, double y) { return std::max(0.0, std::exp(-(x * x + y * y)) - std::exp(-1.0)); };
  } else if (name == "square") {
    f = [](double x, double y) { return std::fabs(x) < 0.5 && std::fabs(y) < 0.5 ? 1.0 : 0.0; };
  } else {
    std::vector<P2> poly;
    if (name == "pentagon") {
      // A regular pentagon of circumradius 0.8, a corner toward +y (before the turn).
      for (int k = 0; k < 5; ++k) poly.push_back({0.8 * std::sin(2 * pi * k / 5), 0.8 * std::cos(2 * pi * k / 5)});
    } else {
      // Five points on the unit circle at odd multiples of 36 degrees, between them corners
      // on the circle where the star's edges cross: radius cos 72 / cos 36.
      const double inner = std::cos(0.4 * pi) / std::cos(0.2 * pi);
      for (int k = 0; k < 10; ++k) {
        const double r = k & 1 ? 1.0 : inner;
        poly.push_back({r * std::cos(pi * k / 5), r * std::sin(pi * k / 5)});
      }
    }
    f = [poly](double x, double y) { return inside(poly, x, y) ? 1.0 : 0.0; };
  }
  return Aperture(kBuiltinSize, kBuiltinSize, rasterize([&](double x, double y) { return f(x, -y); }));
}

Aperture Aperture::from_image(int width, int height, const std::vector<float>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * size_t(height) * 3)
    throw std::invalid_argument("the aperture image is empty");
  std::vector<float> v(size_t(width) * size_t(height));
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const float* p = &rgb[(size_t(height - 1 - j) * size_t(width) + size_t(i)) * 3];
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(p[c]) || p[c] < 0)
          throw std::invalid_argument("the aperture image holds a negative or non-finite value");
      v[size_t(j) * size_t(width) + size_t(i)] = (p[0] + p[1] + p[2]) / 3;
    }
  return Aperture(width, height, std::move(v));
}

Aperture::Aperture(int w, int h, std::vector<float> v) : m_w(w), m_h(h), m_v(std::move(v)) {
  double sum = 0;
  for (float x : m_v) sum += x;
  const double mean = sum / double(m_v.size());
  if (!(mean > 0) || !std::isfinite(mean)) throw std::invalid_argument("the aperture image is black: it lets no light through");
  const float scale = float(std::numbers::pi / 4 / mean);
  // Bilinear weights reach one texel past a texel's centre, so each lit texel's reach is a box
  // of two texels around its centre.
  const double tx = 2.0 / w, ty = 2.0 / h;
  double r2 = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float& x = m_v[size_t(j) * size_t(w) + size_t(i)];
      x *= scale;
      if (!(x > 0)) continue;
      const double cx = -1 + (i + 0.5) * tx, cy = -1 + (j + 0.5) * ty;
      const double ex = std::fabs(cx) + tx, ey = std::fabs(cy) + ty;
      r2 = std::max(r2, ex * ex + ey * ey);
    }
  m_support = std::sqrt(r2);
}

float Aperture::weight(double x, double y) const {
  // Texel coordinates whose integers are texel centres.
  const double u = (x + 1) * 0.5 * m_w - 0.5, v = (y + 1) * 0.5 * m_h - 0.5;
  if (!(u > -1 && u < m_w && v > -1 && v < m_h)) return 0;
  const int i0 = int(std::floor(u)), j0 = int(std::floor(v));
  const float fu = float(u - i0), fv = float(v - j0);
  auto at = [&](int i, int j) { return i >= 0 && i < m_w && j >= 0 && j < m_h ? m_v[size_t(j) * size_t(m_w) + size_t(i)] : 0.0f; };
  return (1 - fv) * ((1 - fu) * at(i0, j0) + fu * at(i0 + 1, j0)) + fv * ((1 - fu) * at(i0, j0 + 1) + fu * at(i0 + 1, j0 + 1));
}

}  // namespace tray
