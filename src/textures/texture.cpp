#include "textures/texture.h"

#include <algorithm>
#include <cmath>

namespace tray {

namespace {

// Repeat: wrap into [0, size).
size_t wrap_index(int x, int y, int width, int height) {
  x %= width;
  y %= height;
  if (x < 0) x += width;
  if (y < 0) y += height;
  return size_t(y) * size_t(width) + size_t(x);
}

}  // namespace

Rgb ImageTexture::texel(int x, int y) const { return (*texels)[wrap_index(x, y, width, height)]; }

template <typename T, typename Get>
T ImageTexture::bilinear(Vec2 st, Get get) const {
  Vec2 p = uv.apply(st);
  // v = 1 is the top row of the image.
  float fx = p.x * float(width) - 0.5f, fy = (1.0f - p.y) * float(height) - 0.5f;
  if (!std::isfinite(fx) || !std::isfinite(fy)) return wrap == TextureWrap::kBlack ? T(0.0f) : get(0);
  if (wrap != TextureWrap::kRepeat) {
    // Beyond one texel outside, every lookup is the edge's (or black): clamped there, so that
    // huge coordinates convert safely.
    fx = std::clamp(fx, -1.0f, float(width));
    fy = std::clamp(fy, -1.0f, float(height));
  }
  float x0 = std::floor(fx), y0 = std::floor(fy);
  float tx = fx - x0, ty = fy - y0;
  // Keep indices small before converting, so huge coordinates cannot overflow.
  const int ix = wrap == TextureWrap::kRepeat ? int(std::fmod(double(x0), double(width))) : int(x0);
  const int iy = wrap == TextureWrap::kRepeat ? int(std::fmod(double(y0), double(height))) : int(y0);
  auto at = [&](int x, int y) -> T {
    if (wrap == TextureWrap::kRepeat) return get(wrap_index(x, y, width, height));
    if (wrap == TextureWrap::kClamp)
      return get(size_t(std::clamp(y, 0, height - 1)) * size_t(width) + size_t(std::clamp(x, 0, width - 1)));
    if (x < 0 || y < 0 || x >= width || y >= height) return T(0.0f);
    return get(size_t(y) * size_t(width) + size_t(x));
  };
  T c00 = at(ix, iy), c10 = at(ix + 1, iy), c01 = at(ix, iy + 1), c11 = at(ix + 1, iy + 1);
  return (c00 * (1 - tx) + c10 * tx) * (1 - ty) + (c01 * (1 - tx) + c11 * tx) * ty;
}

Rgb ImageTexture::eval(Vec2 st) const {
  return bilinear<Rgb>(st, [&](size_t i) { return (*texels)[i]; });
}

float ImageTexture::eval_alpha(Vec2 st) const {
  if (opaque) return 1;
  if (!alpha) return eval(st).average();
  return bilinear<float>(st, [&](size_t i) { return (*alpha)[i]; });
}

Rgb texture_mean(const Texture& t) {
  if (const auto* c = std::get_if<ConstantTexture>(&t)) return c->value;
  if (const auto* k = std::get_if<CheckerboardTexture>(&t)) return (k->a + k->b) * 0.5f;
  if (const auto* b = std::get_if<BilerpTexture>(&t)) {
    // Over the unit square of (u, v), which the transform may map anywhere: a 32 x 32 grid.
    Rgb sum(0.0f);
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) sum += b->eval(Vec2((float(i) + 0.5f) / 32, (float(j) + 0.5f) / 32));
    return sum * (1.0f / 1024);
  }
  const ImageTexture& img = std::get<ImageTexture>(t);
  if (!img.texels || img.texels->empty()) return Rgb(0.0f);
  double sum[3] = {0, 0, 0};
  for (const Rgb& c : *img.texels) sum[0] += c.r, sum[1] += c.g, sum[2] += c.b;
  const double n = double(img.texels->size());
  return Rgb(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

float texture_alpha_mean(const Texture& t) {
  const ImageTexture* img = std::get_if<ImageTexture>(&t);
  if (img && img->opaque) return 1;
  if (!img || !img->alpha) return texture_mean(t).average();
  double sum = 0;
  for (float a : *img->alpha) sum += a;
  return img->alpha->empty() ? 0.0f : float(sum / double(img->alpha->size()));
}

}  // namespace tray
