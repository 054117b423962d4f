// A material is a linear combination sum_i w_i f_i of BRDFs (as in t-ray), with RGB weights
// whose sum does not exceed one per channel. Sampling picks a component with probability
// proportional to its average weight times its albedo, then samples it; the density is the
// mixture density, so the estimator is unbiased whatever the choice of probabilities.
#pragma once
#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/frame.h"
#include "materials/brdf.h"
#include "textures/texture.h"

namespace tray {

struct MaterialComponent {
  Rgb weight{1.0f};
  Brdf brdf;
};

// A texture that sets one parameter of one component at each surface point: the component's
// weight, its BRDF's colour (the member named albedo, reflectance, specular or transmittance), or the widths
// of its microfacet distribution (both, or the one along x or y) from the texture's value (the
// average of its colour) as a roughness (alpha = sqrt(roughness), with remap) or as alpha; or
// it scales the weight by the value's average a in [0, 1], or by 1 - a (a mix's amount).
// kFibreOffset reads no texture: it sets a fibre's offset h = -1 + 2 v from the point's v
// (materials/hair.h), on surfaces that are not fibre tubes (Scene::prepare binds it).
struct TextureBinding {
  enum Param : uint8_t { kWeight, kAlbedo, kReflectance, kSpecular, kTransmittance, kRoughness, kRoughnessX, kRoughnessY, kWeightScale,
                         kFibreOffset };
  uint8_t component = 0;
  Param param = kAlbedo;
  uint32_t texture = 0;
  bool remap = true;        // roughness params: the value is a roughness, not alpha
  bool complement = false;  // kWeightScale: the weight times 1 - a
  bool base = false;        // roughness params: of a coated model's base, not of its coating
};

class Material {
 public:
  static constexpr int kMaxComponents = 8;

  Material() = default;
  // A material of one component with weight 1.
  explicit Material(Brdf b) { add(Rgb(1.0f), b); }
  void add(Rgb weight, Brdf b);

  int size() const { return m_count; }
  const MaterialComponent& component(int i) const { return m_components[i]; }
  // True when every component is a Dirac lobe (no light sampling is useful).
  bool is_delta() const { return m_all_delta; }
  // True when every component is a diffuse lobe (for the diffuse-bounce account).
  bool is_diffuse() const { return m_all_diffuse; }
  // True when some component's microfacets have different widths along the two tangent axes,
  // or some component is a fibre: its BRDF then depends on the frame's orientation around the
  // normal, which follows the surface's dp/du (Scene::tangent).
  bool is_anisotropic() const { return m_anisotropic; }
  // True when some component is a fibre (Hair): the frame's first axis is then the fibre's
  // direction, dp/du, as for anisotropic models, and on the closed tubes that stand for curves
  // rays pass the back faces (SceneGeometry), so that light crossing a fibre leaves it at once;
  // elsewhere the offset across the fibre comes from v (Scene::bind_fibre_offsets).
  bool is_fibre() const { return m_fibre; }
  // Directional albedo estimate of the whole material, sum_i w_i a_i.
  Rgb albedo_estimate() const;
  // True when the material reflects nothing (a pure emitter, say).
  bool is_black() const { return m_count == 0; }
  // The boundary of a medium, which rays pass through unchanged (pbrt's "interface"). It has
  // no components: an integrator without media sees a black surface.
  static Material interface() {
    Material m;
    m.m_interface = true;
    return m;
  }
  bool is_interface() const { return m_interface; }

  // Cut-out (pbrt-v4's alpha, MTL's d): the fraction of the surface that is there, `alpha`
  // times the texture's alpha (Texture's eval_alpha) when it has one. Where it is below 1, rays
  // pass through the surface with probability 1 - alpha (SceneGeometry::intersect).
  void set_alpha(float alpha, int32_t texture = -1) {
    m_alpha = alpha;
    m_alpha_texture = texture;
  }
  float alpha() const { return m_alpha; }
  int32_t alpha_texture() const { return m_alpha_texture; }
  bool has_alpha() const { return m_alpha < 1 || m_alpha_texture >= 0; }

  // A tangent-space normal map (textures/normal_map.h): a texture of the scene, or -1.
  void set_normal_map(int32_t texture) { m_normal_map = texture; }
  int32_t normal_map() const { return m_normal_map; }
  // A bump map (textures/bump_map.h): heights `scale` times the texture's value (the average
  // of its colour), or texture -1.
  void set_bump_map(int32_t texture, float scale = 1) {
    m_bump_map = texture;
    m_bump_scale = scale;
  }
  int32_t bump_map() const { return m_bump_map; }
  float bump_scale() const { return m_bump_scale; }

  // Local-frame evaluation of the mixture, sum_i w_i f_i(wo, wi), without delta lobes.
  Rgb eval(Vec3 wo, Vec3 wi) const;
  // Mixture density of the non-delta lobes.
  float pdf(Vec3 wo, Vec3 wi) const;
  // u_select picks the component, u the direction.
  std::optional<BsdfSample> sample(Vec3 wo, float u_select, Vec2 u) const;

  static constexpr int kMaxBindings = 8;
  // Throws std::length_error past kMaxBindings.
  void bind(TextureBinding b);
  bool textured() const { return m_binding_count > 0; }
  int binding_count() const { return m_binding_count; }
  const TextureBinding& binding(int i) const { return m_bindings[i]; }
  // This material with its textured parameters set to the textures' values at q.
  template <typename Textures>
  Material at(const TexturePoint& q, const Textures& textures) const;

 private:
  // What every path vertex reads comes first, so that a one-component material is read from
  // its first two cache lines.
  int m_count = 0;
  bool m_all_delta = false;
  bool m_all_diffuse = false;
  bool m_anisotropic = false;
  bool m_fibre = false;
  bool m_interface = false;
  int m_binding_count = 0;
  int32_t m_normal_map = -1;
  int32_t m_bump_map = -1;
  std::array<MaterialComponent, kMaxComponents> m_components{};
  std::array<float, kMaxComponents> m_select{};  // selection probabilities (sum to 1)
  // Fixed-size, so that resolving textures per hit copies and never allocates.
  std::array<TextureBinding, kMaxBindings> m_bindings{};
  float m_alpha = 1;
  int32_t m_alpha_texture = -1;
  float m_bump_scale = 1;

  void update_selection();
};

// Inline: evaluated at every path vertex.
inline Rgb Material::eval(Vec3 wo, Vec3 wi) const {
  Rgb f(0.0f);
  for (int i = 0; i < m_count; ++i) f += m_components[i].weight * tray::eval(m_components[i].brdf, wo, wi);
  return f;
}

inline float Material::pdf(Vec3 wo, Vec3 wi) const {
  float p = 0;
  for (int i = 0; i < m_count; ++i) p += m_select[i] * tray::pdf(m_components[i].brdf, wo, wi);
  return p;
}

inline std::optional<BsdfSample> Material::sample(Vec3 wo, float u_select, Vec2 u) const {
  if (m_count == 0) return std::nullopt;
  if (m_count == 1) {
    // One component: its selection probability is 1 and u_select is its own number.
    auto s = tray::sample(m_components[0].brdf, wo, u_select, u);
    if (!s) return std::nullopt;
    if (s->pdf_is_proportional) [[unlikely]] {
      // A random walk's weight f / pdf, kept, with the density MIS needs (bsdf_sample.h).
      const float p = tray::pdf(m_components[0].brdf, wo, s->wi);
      if (!(p > 0)) return std::nullopt;
      return BsdfSample{s->wi, s->f * m_components[0].weight * (p / s->pdf), p, s->flags};
    }
    // A new value rather than s changed in place: copying a partly rewritten s out would
    // load across its separate stores, which the CPU cannot forward.
    return BsdfSample{s->wi, s->f * m_components[0].weight, s->pdf, s->flags};
  }
  int k = 0;
  float acc = m_select[0];
  while (k + 1 < m_count && u_select >= acc) acc += m_select[++k];
  const MaterialComponent& chosen = m_components[k];
  // The position of u_select within the chosen component's interval is a fresh uniform number.
  float lo = acc - m_select[k];
  float uc = m_select[k] > 0 ? std::min((u_select - lo) / m_select[k], kOneMinusEpsilon) : 0.5f;
  auto s = tray::sample(chosen.brdf, wo, std::max(uc, 0.0f), u);
  if (!s) return std::nullopt;
  if (s->is_delta()) {
    // A Dirac lobe cannot be combined with densities; its weight is w_k / P(k).
    s->f = s->f * chosen.weight;
    s->pdf *= m_select[k];
    return s;
  }
  s->f = eval(wo, s->wi);
  s->pdf = pdf(wo, s->wi);
  s->pdf_is_proportional = false;
  if (s->pdf == 0) return std::nullopt;
  return s;
}


// Sets a colour member of a BRDF model by name, when the model has it.
template <typename M>
bool set_colour(M& m, TextureBinding::Param p, Rgb v) {
  if constexpr (requires { m.albedo = v; }) {
    if (p == TextureBinding::kAlbedo) return m.albedo = v, true;
  }
  if constexpr (requires { m.reflectance = v; }) {
    if (p == TextureBinding::kReflectance) return m.reflectance = v, true;
  }
  if constexpr (requires { m.specular = v; }) {
    if (p == TextureBinding::kSpecular) return m.specular = v, true;
  }
  if constexpr (requires { m.transmittance = v; }) {
    if (p == TextureBinding::kTransmittance) return m.transmittance = v, true;
  }
  if constexpr (requires { m.set_albedo(v); }) {
    if (p == TextureBinding::kAlbedo) return m.set_albedo(v), true;
  }
  if constexpr (requires { m.set_reflectance(v); }) {
    if (p == TextureBinding::kReflectance) return m.set_reflectance(v), true;
  }
  return false;
}

// Sets the widths of a BRDF model's microfacet distribution, when the model has one.
template <typename M>
bool set_roughness(M& m, TextureBinding::Param p, float alpha, bool base = false) {
  auto apply = [&](TrowbridgeReitz& d) {
    if (p != TextureBinding::kRoughnessY) d.alpha_x = alpha;
    if (p != TextureBinding::kRoughnessX) d.alpha_y = alpha;
  };
  if (base) {
    if constexpr (requires { m.base_distribution(); }) {
      if (TrowbridgeReitz* d = m.base_distribution()) {
        apply(*d);
        return true;
      }
    }
    return false;
  }
  if constexpr (requires { m.distribution.alpha_x; }) {
    apply(m.distribution);
    return true;
  } else if constexpr (requires { m.set_distribution(m.distribution()); }) {
    TrowbridgeReitz d = m.distribution();
    apply(d);
    m.set_distribution(d);
    return true;
  }
  return false;
}

template <typename Textures>
Material Material::at(const TexturePoint& q, const Textures& textures) const {
  Material m = *this;
  m.m_binding_count = 0;
  for (int i = 0; i < m_binding_count; ++i) {
    const TextureBinding& b = m_bindings[i];
    MaterialComponent& c = m.m_components[b.component];
    if (b.param == TextureBinding::kFibreOffset) {
      if (auto* h = std::get_if<Hair>(&c.brdf)) h->set_offset(-1 + 2 * q.uv.y);
      continue;
    }
    Rgb v = eval_texture(textures[b.texture], q);
    if (b.param == TextureBinding::kWeight) {
      c.weight = v;
    } else if (b.param == TextureBinding::kWeightScale) {
      const float a = std::clamp(v.average(), 0.0f, 1.0f);
      c.weight = c.weight * (b.complement ? 1 - a : a);
    } else if (b.param >= TextureBinding::kRoughness) {
      const float r = std::clamp(v.average(), 0.0f, 1.0f);
      const float alpha = b.remap ? TrowbridgeReitz::roughness_to_alpha(r) : r;
      std::visit([&](auto& model) { set_roughness(model, b.param, alpha, b.base); }, c.brdf);
    } else {
      std::visit([&](auto& model) { set_colour(model, b.param, v); }, c.brdf);
    }
  }
  m.update_selection();
  return m;
}

}  // namespace tray
