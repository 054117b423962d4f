// Textures: colour values that vary over a surface with its (u, v) coordinates or, for solid
// textures, with the position in space. A constant, an image (bilinearly filtered, repeating,
// with a scale and offset of the coordinates), a procedural checkerboard (of squares or of
// cubes), four corner colours interpolated bilinearly, polka dots, and patterns of Perlin noise
// (pbrt's fbm, wrinkled, windy and marble). Images are stored linear (sRGB files are decoded
// when loaded).
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "core/transform.h"
#include "core/vec.h"

namespace tray {

// Where a texture is looked up: the surface coordinates, the point in world space and the
// surface's unit geometric normal there (0 where a lookup has none). From coordinates alone
// (for surface textures; solid ones then see the origin).
struct TexturePoint {
  Vec2 uv;
  Vec3 p{0.0f};
  Vec3 n{0.0f};
  TexturePoint(Vec2 uv_, Vec3 p_, Vec3 n_ = Vec3(0.0f)) : uv(uv_), p(p_), n(n_) {}
  TexturePoint(Vec2 uv_) : uv(uv_) {}  // NOLINT: implicit, for surface textures
};

struct UvTransform {
  Vec2 scale{1, 1}, offset{0, 0};
  Vec2 apply(Vec2 uv) const { return {uv.x * scale.x + offset.x, uv.y * scale.y + offset.y}; }
};

// pbrt-v4's other 2D mappings: (s, t) from the point in texture space (`to_texture` maps world
// space there) instead of the surface's (u, v). Spherical: (theta / pi, phi / 2 pi) of the
// direction from the origin; cylindrical: ((pi + atan2(y, x)) / 2 pi, z); planar: the point's
// dot products with vs and vt, plus `delta`.
struct PointMapping {
  enum class Kind : uint8_t { kSpherical, kCylindrical, kPlanar };
  Kind kind = Kind::kSpherical;
  Transform to_texture;
  Vec3 vs{1, 0, 0}, vt{0, 1, 0};
  Vec2 delta{0, 0};
  Vec2 map(Vec3 p) const;
};

// A surface texture's coordinates at q: its point mapping's, or the surface's (u, v).
inline Vec2 surface_coordinates(const std::shared_ptr<const PointMapping>& m, const TexturePoint& q) {
  return m ? m->map(q.p) : q.uv;
}

struct ConstantTexture {
  Rgb value;
  Rgb eval(Vec2) const { return value; }
  float eval_alpha(Vec2) const { return value.average(); }
};

// What an image texture holds outside the unit square of its coordinates: the image again,
// its edge texels, or black (decals).
enum class TextureWrap : uint8_t { kRepeat, kClamp, kBlack };

struct ImageTexture {
  int width = 0, height = 0;
  std::shared_ptr<const std::vector<Rgb>> texels;  // row-major, row 0 at v = 1 (the image's top)
  UvTransform uv;
  // The image's alpha channel, in the same layout; null when it has none or when every alpha
  // is 1 (then `opaque`).
  std::shared_ptr<const std::vector<float>> alpha{};
  bool opaque{false};
  TextureWrap wrap{TextureWrap::kRepeat};
  std::shared_ptr<const PointMapping> mapping{};  // null: the surface's (u, v)

  Rgb texel(int x, int y) const;
  Rgb eval(const TexturePoint& q) const { return eval(surface_coordinates(mapping, q)); }
  float eval_alpha(const TexturePoint& q) const { return eval_alpha(surface_coordinates(mapping, q)); }
  // Bilinear interpolation between texel centres, wrapped as `wrap` says.
  Rgb eval(Vec2 st) const;
  // The alpha channel at st, bilinear as eval; the average of the colour for images without one.
  float eval_alpha(Vec2 st) const;

 private:
  // Bilinear interpolation of get(x, y) (already wrapped into the image) at st.
  template <typename T, typename Get>
  T bilinear(Vec2 st, Get get) const;
};

struct CheckerboardTexture {
  Rgb a{0.8f}, b{0.2f};
  UvTransform uv;  // the checks are the unit squares of the transformed coordinates
  std::shared_ptr<const PointMapping> mapping{};
  Rgb eval(const TexturePoint& q) const { return eval(surface_coordinates(mapping, q)); }
  float eval_alpha(const TexturePoint& q) const { return eval(q).average(); }
  Rgb eval(Vec2 st) const {
    Vec2 p = uv.apply(st);
    // The parity of floor(x) + floor(y), from each floor's remainder by 2: converting a floor
    // beyond the range of long (a large scale, a far uv) would be undefined.
    double fx = std::floor(double(p.x)), fy = std::floor(double(p.y));
    if (!std::isfinite(fx) || !std::isfinite(fy)) return a;
    long i = long(std::fmod(fx, 2.0)) + long(std::fmod(fy, 2.0));
    return (i & 1) ? b : a;
  }
  float eval_alpha(Vec2 st) const { return eval(st).average(); }
};

// Four colours at the corners of the unit square of the transformed coordinates, bilinearly
// interpolated (pbrt-v4's "bilerp"): v00 at (0, 0), v10 at (1, 0), v01 at (0, 1), v11 at
// (1, 1). Outside the square, the value at its nearest point (no extrapolation).
struct BilerpTexture {
  Rgb v00{0.0f}, v10{1.0f}, v01{0.0f}, v11{1.0f};
  UvTransform uv;
  std::shared_ptr<const PointMapping> mapping{};
  Rgb eval(const TexturePoint& q) const { return eval(surface_coordinates(mapping, q)); }
  float eval_alpha(const TexturePoint& q) const { return eval(q).average(); }
  Rgb eval(Vec2 st) const {
    const Vec2 p = uv.apply(st);
    const float s = p.x >= 0 ? std::min(p.x, 1.0f) : 0.0f, t = p.y >= 0 ? std::min(p.y, 1.0f) : 0.0f;  // NaN: 0
    return v00 * ((1 - s) * (1 - t)) + v10 * (s * (1 - t)) + v01 * ((1 - s) * t) + v11 * (s * t);
  }
  float eval_alpha(Vec2 st) const { return eval(st).average(); }
};

// Polka dots on the unit squares of the transformed coordinates (pbrt's "dots"): a square
// holds a dot where noise at its centre is positive, of radius 0.35, shifted by noise.
struct DotsTexture {
  Rgb inside{1.0f}, outside{0.0f};
  UvTransform uv;
  std::shared_ptr<const PointMapping> mapping{};
  Rgb eval(const TexturePoint& q) const { return eval(surface_coordinates(mapping, q)); }
  float eval_alpha(const TexturePoint& q) const { return eval(q).average(); }
  Rgb eval(Vec2 st) const;
  float eval_alpha(Vec2 st) const { return eval(st).average(); }
};

// Solid textures: functions of the point in texture space (`to_texture` maps world space there,
// the space where the texture was defined). Unit cubes of alternating colours, a 3D
// checkerboard:
struct Checkerboard3DTexture {
  Rgb a{1.0f}, b{0.0f};
  Transform to_texture;
  Rgb eval(const TexturePoint& q) const;
  float eval_alpha(const TexturePoint& q) const { return eval(q).average(); }
};

// Patterns of Perlin noise (textures/noise.h), as pbrt-v4 defines them (section 10.6):
// fbm(p); wrinkled, turbulence(p); windy, |fbm(p / 10, 3 octaves)| fbm(p, 6 octaves); marble,
// veins of sin(y + variation fbm(p)) coloured by pbrt's spline of nine greys and blues, p
// scaled by `scale`; all times `gain`. Values are grey but marble's; `clamp` keeps them in
// [0, 1] (reflectances and weights), off for heights of bump maps, which noise makes negative
// half the time.
struct NoiseTexture {
  enum class Pattern : uint8_t { kFbm, kWrinkled, kWindy, kMarble };
  Pattern pattern = Pattern::kFbm;
  Transform to_texture;
  int octaves = 8;
  float omega = 0.5f;  // pbrt's "roughness": each octave's weight relative to the one before
  float scale = 1, variation = 0.2f;  // marble
  float gain = 1;  // multiplies the value (pbrt's "scale" texture of a noise texture)
  bool clamp = true;
  Rgb eval(const TexturePoint& q) const;
  float eval_alpha(const TexturePoint& q) const { return eval(q).average(); }
};

// A bound on |value| of an unclamped noise texture: improved noise stays within about 1.04 (and
// the marble's colours within 1.5 x 0.6).
float noise_texture_bound(const NoiseTexture& t);

struct TextureNode;  // a texture that a composite texture combines (defined below)

// Textures of textures, as pbrt-v4's texture graphs: the product of two textures (pbrt's
// "scale"), a mix of two by the value of a third, (1 - t) a + t b with t the amount's
// channels' mean (pbrt's "mix"; checkerboards, dots and bilinear corners of textures are mixes
// by a pattern of 0 and 1), or a mix by the surface's direction, t a + (1 - t) b with
// t = |n . dir| (pbrt's "directionmix", n the geometric normal). `clamp` keeps the value in [0, 1], as pbrt clamps reflectances;
// off for heights of bump maps. `cost` counts the textures one lookup evaluates, which a
// scene's reader bounds (kMaxCompositeCost), so that a chain of composites that names one
// texture twice at every step cannot make a lookup take exponential time or a deep recursion.
struct CompositeTexture {
  enum class Op : uint8_t { kScale, kMix, kDirectionMix };
  Op op = Op::kScale;
  std::shared_ptr<const TextureNode> a, b, amount;  // amount: kMix only
  Vec3 dir{0, 1, 0};                                 // kDirectionMix: a unit vector in world space
  bool clamp = true;
  uint32_t cost = 1;
  Rgb eval(const TexturePoint& q) const;
  float eval_alpha(const TexturePoint& q) const { return eval(q).average(); }
};
constexpr uint32_t kMaxCompositeCost = 64;

using Texture = std::variant<ConstantTexture, ImageTexture, CheckerboardTexture, BilerpTexture, DotsTexture, Checkerboard3DTexture,
                             NoiseTexture, CompositeTexture>;

struct TextureNode {
  Texture texture;
};

// A composite of op over a, b (and amount), its cost set: null when the cost would exceed
// kMaxCompositeCost.
std::optional<CompositeTexture> make_composite(CompositeTexture::Op op, Texture a, Texture b, std::optional<Texture> amount = std::nullopt,
                                               bool clamp = true);
// The number of textures a lookup of t evaluates (1 for every texture but composites).
inline uint32_t texture_cost(const Texture& t) {
  const auto* c = std::get_if<CompositeTexture>(&t);
  return c ? c->cost : 1;
}

// The texture's mean over the unit square of (u, v): the texels' mean for images.
Rgb texture_mean(const Texture& t);
// The mean of eval_texture_alpha over the texture (an image's alpha channel when it has one).
float texture_alpha_mean(const Texture& t);

// Solid textures read the point, the others the surface coordinates.
inline Rgb eval_texture(const Texture& t, const TexturePoint& q) {
  return std::visit(
      [&](const auto& x) {
        if constexpr (requires { x.eval(q); })
          return x.eval(q);
        else
          return x.eval(q.uv);
      },
      t);
}
// A texture as a cut-out mask: an image's alpha channel, or else the average of its colour
// (grey masks, pbrt's float textures).
inline float eval_texture_alpha(const Texture& t, const TexturePoint& q) {
  return std::visit(
      [&](const auto& x) {
        if constexpr (requires { x.eval_alpha(q); })
          return x.eval_alpha(q);
        else
          return x.eval_alpha(q.uv);
      },
      t);
}

}  // namespace tray
