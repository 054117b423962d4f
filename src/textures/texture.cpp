#include "textures/texture.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <tuple>

#include "core/math.h"
#include "core/rng.h"
#include "textures/noise.h"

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

Vec2 PointMapping::map(Vec3 p) const {
  const Vec3 t = to_texture.point(p);
  switch (kind) {
    case Kind::kSpherical: {
      const float len = std::sqrt(dot(t, t));
      if (!(len > 0) || !std::isfinite(len)) return Vec2(0, 0);
      const Vec3 d = t / len;
      float phi = std::atan2(d.y, d.x);
      if (phi < 0) phi += 2 * kPi;
      return Vec2(std::acos(std::clamp(d.z, -1.0f, 1.0f)) / kPi, phi / (2 * kPi));
    }
    case Kind::kCylindrical:
      return Vec2((kPi + std::atan2(t.y, t.x)) / (2 * kPi), t.z);
    case Kind::kPlanar:
      return Vec2(delta.x + dot(t, vs), delta.y + dot(t, vt));
  }
  return Vec2(0, 0);
}

Rgb DotsTexture::eval(Vec2 st) const {
  const Vec2 p = uv.apply(st);
  const double fs = std::floor(double(p.x) + 0.5), ft = std::floor(double(p.y) + 0.5);
  if (!(std::fabs(fs) < 1e7 && std::fabs(ft) < 1e7)) return outside;
  const float s = float(fs), t = float(ft);
  // Noise at points off the lattice (where it is 0): whether the square has a dot, and its shift.
  if (perlin_noise(Vec3(s + 0.5f, t + 0.5f, 0.5f)) > 0) {
    constexpr float kRadius = 0.35f, kShift = 0.5f - kRadius;
    const float cs = s + kShift * perlin_noise(Vec3(s + 1.5f, t + 2.8f, 0.5f));
    const float ct = t + kShift * perlin_noise(Vec3(s + 4.5f, t + 9.8f, 0.5f));
    const float ds = p.x - cs, dt = p.y - ct;
    if (ds * ds + dt * dt < kRadius * kRadius) return inside;
  }
  return outside;
}

Rgb Checkerboard3DTexture::eval(const TexturePoint& q) const {
  const Vec3 p = to_texture.point(q.p);
  const double f[3] = {std::floor(double(p.x)), std::floor(double(p.y)), std::floor(double(p.z))};
  long parity = 0;
  for (double x : f) {
    if (!std::isfinite(x)) return a;
    parity += long(std::fmod(x, 2.0));  // as the 2D checkerboard: no conversion of a huge floor
  }
  return (parity & 1) ? b : a;
}

Rgb NoiseTexture::eval(const TexturePoint& q) const {
  const Vec3 p = to_texture.point(q.p);
  Rgb v(0.0f);
  switch (pattern) {
    case Pattern::kFbm:
      v = Rgb(fbm(p, omega, octaves));
      break;
    case Pattern::kWrinkled:
      v = Rgb(turbulence(p, omega, octaves));
      break;
    case Pattern::kWindy:
      v = Rgb(std::fabs(fbm(p * 0.1f, 0.5f, 3)) * fbm(p, 0.5f, 6));
      break;
    case Pattern::kMarble: {
      // pbrt's nine colours of marble: t picks four consecutive ones, the control points of a cubic Bezier.
      static constexpr float kColours[9][3] = {{.58f, .58f, .6f}, {.58f, .58f, .6f}, {.58f, .58f, .6f},
                                               {.5f, .5f, .5f},   {.6f, .59f, .58f}, {.58f, .58f, .6f},
                                               {.58f, .58f, .6f}, {.2f, .2f, .33f},  {.58f, .58f, .6f}};
      const Vec3 ps = p * scale;
      float t = 0.5f + 0.5f * std::sin(ps.y + variation * fbm(ps, omega, octaves));
      if (!std::isfinite(t)) t = 0.5f;
      constexpr int kSegments = 6;
      const int first = std::clamp(int(t * kSegments), 0, kSegments - 1);
      t = t * kSegments - float(first);
      auto c = [&](int i) { return Rgb(kColours[first + i][0], kColours[first + i][1], kColours[first + i][2]); };
      auto lerp = [&](const Rgb& x, const Rgb& y) { return x * (1 - t) + y * t; };
      // de Casteljau's algorithm on the four control colours from `first`.
      Rgb s0 = lerp(c(0), c(1)), s1 = lerp(c(1), c(2)), s2 = lerp(c(2), c(3));
      s0 = lerp(s0, s1);
      s1 = lerp(s1, s2);
      v = lerp(s0, s1) * 1.5f;  // pbrt's extra contrast
      break;
    }
  }
  v = v * gain;
  if (clamp) v = Rgb(std::clamp(v.r, 0.0f, 1.0f), std::clamp(v.g, 0.0f, 1.0f), std::clamp(v.b, 0.0f, 1.0f));
  return v;
}

namespace {

// The bound before the gain.
float noise_pattern_bound(const NoiseTexture& t) {
  if (t.pattern == NoiseTexture::Pattern::kMarble) return 0.9f;
  auto sum = [](float omega, int octaves) {
    float s = 0, o = 1;
    for (int i = 0; i < octaves; ++i) s += o, o *= std::fabs(omega);
    return s + o;  // and turbulence's last term
  };
  if (t.pattern == NoiseTexture::Pattern::kWindy) return 1.05f * sum(0.5f, 3) * 1.05f * sum(0.5f, 6);
  return 1.05f * sum(t.omega, t.octaves);
}

}  // namespace

float noise_texture_bound(const NoiseTexture& t) { return std::fabs(t.gain) * noise_pattern_bound(t); }

namespace {

Rgb clamp01(Rgb v) { return Rgb(std::clamp(v.r, 0.0f, 1.0f), std::clamp(v.g, 0.0f, 1.0f), std::clamp(v.b, 0.0f, 1.0f)); }

}  // namespace

std::optional<CompositeTexture> make_composite(CompositeTexture::Op op, Texture a, Texture b, std::optional<Texture> amount, bool clamp) {
  const uint64_t cost = 1 + uint64_t(texture_cost(a)) + texture_cost(b) + (amount ? texture_cost(*amount) : 0);
  if (cost > kMaxCompositeCost) return std::nullopt;
  CompositeTexture c;
  c.op = op;
  c.a = std::make_shared<const TextureNode>(TextureNode{std::move(a)});
  c.b = std::make_shared<const TextureNode>(TextureNode{std::move(b)});
  if (op == CompositeTexture::Op::kMix)
    c.amount = std::make_shared<const TextureNode>(TextureNode{amount ? std::move(*amount) : Texture(ConstantTexture{Rgb(0.5f)})});
  c.clamp = clamp;
  c.cost = uint32_t(cost);
  return c;
}

Rgb CompositeTexture::eval(const TexturePoint& q) const {
  Rgb v;
  if (op == Op::kScale) {
    v = eval_texture(a->texture, q) * eval_texture(b->texture, q);
  } else if (op == Op::kDirectionMix) {
    const float t = std::fabs(dot(q.n, dir));
    if (t == 0)
      v = eval_texture(b->texture, q);
    else if (t == 1)
      v = eval_texture(a->texture, q);
    else
      v = eval_texture(a->texture, q) * t + eval_texture(b->texture, q) * (1 - t);
  } else {
    // The amount first: where it is 0 or 1 (a checkerboard's squares) one texture is enough.
    const float t = eval_texture(amount->texture, q).average();
    if (t == 0)
      v = eval_texture(a->texture, q);
    else if (t == 1)
      v = eval_texture(b->texture, q);
    else
      v = eval_texture(a->texture, q) * (1 - t) + eval_texture(b->texture, q) * t;
  }
  return clamp ? clamp01(v) : v;
}

Rgb texture_mean(const Texture& t) {
  if (const auto* c = std::get_if<ConstantTexture>(&t)) return c->value;
  if (const auto* c = std::get_if<CompositeTexture>(&t)) {
    // From the means of its textures: exact where they vary independently of each other.
    Rgb v;
    if (c->op == CompositeTexture::Op::kScale) {
      v = texture_mean(c->a->texture) * texture_mean(c->b->texture);
    } else if (c->op == CompositeTexture::Op::kDirectionMix) {
      v = (texture_mean(c->a->texture) + texture_mean(c->b->texture)) * 0.5f;  // |n . dir| averages 1/2 over directions
    } else {
      const float k = texture_mean(c->amount->texture).average();
      v = texture_mean(c->a->texture) * (1 - k) + texture_mean(c->b->texture) * k;
    }
    return c->clamp ? clamp01(v) : v;
  }
  if (const auto* k = std::get_if<CheckerboardTexture>(&t)) return (k->a + k->b) * 0.5f;
  if (const auto* k = std::get_if<Checkerboard3DTexture>(&t)) return (k->a + k->b) * 0.5f;
  if (std::holds_alternative<NoiseTexture>(t) || std::holds_alternative<DotsTexture>(t)) {
    // Procedural patterns: their mean over 4096 points of a span of 64 units (noise's features
    // are a unit across), from a fixed seed so that every load gets the same mean.
    Texture at_identity = t;
    if (auto* n = std::get_if<NoiseTexture>(&at_identity)) n->to_texture = Transform();
    if (auto* d = std::get_if<DotsTexture>(&at_identity)) d->uv = UvTransform{};
    // A noise's mean takes 4096 lookups of up to 32 octaves (milliseconds), and scenes define
    // the same pattern many times: each mean is kept, by the pattern's parameters (the
    // placement does not change it).
    const auto* n = std::get_if<NoiseTexture>(&at_identity);
    using Key = std::tuple<int, int, uint32_t, uint32_t, uint32_t, uint32_t, bool>;
    thread_local std::map<Key, Rgb> noise_means;
    Key key;
    if (n) {
      key = {int(n->pattern), n->octaves, std::bit_cast<uint32_t>(n->omega), std::bit_cast<uint32_t>(n->scale),
             std::bit_cast<uint32_t>(n->variation), std::bit_cast<uint32_t>(n->gain), n->clamp};
      if (auto it = noise_means.find(key); it != noise_means.end()) return it->second;
    }
    Pcg32 rng(0x5eed, 1);
    Rgb sum(0.0f);
    for (int i = 0; i < 4096; ++i) {
      const Vec3 p(64 * rng.next_float(), 64 * rng.next_float(), 64 * rng.next_float());
      sum += eval_texture(at_identity, TexturePoint{Vec2(p.x, p.y), p});
    }
    const Rgb mean = sum * (1.0f / 4096);
    if (n) {
      if (noise_means.size() >= 4096) noise_means.clear();  // bounded, whatever a scene defines
      noise_means[key] = mean;
    }
    return mean;
  }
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
