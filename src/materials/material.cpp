#include "materials/material.h"

#include <algorithm>
#include <stdexcept>

#include "core/math.h"

namespace tray {

void Material::add(Rgb weight, Brdf b) {
  if (m_count == kMaxComponents) throw std::length_error("a material holds at most 8 BRDFs");
  m_components[m_count++] = {weight, b};
  update_selection();
}

void Material::bind(TextureBinding b) {
  if (m_binding_count == kMaxBindings) throw std::length_error("a material holds at most 8 textures");
  m_bindings[m_binding_count++] = b;
}

void Material::update_selection() {
  float total = 0;
  bool all_delta = true, all_diffuse = m_count > 0;
  for (int i = 0; i < m_count; ++i) {
    const auto& c = m_components[i];
    all_diffuse = all_diffuse && (std::visit([](const auto& m) { return m.flags(); }, c.brdf) & kLobeDiffuse) &&
                  !(std::visit([](const auto& m) { return m.flags(); }, c.brdf) & (kLobeGlossy | kLobeDelta));
    Rgb a = c.weight * std::visit([](const auto& m) { return m.albedo_estimate(); }, c.brdf);
    m_select[i] = std::max(a.average(), 1e-4f);
    total += m_select[i];
    all_delta = all_delta && tray::is_delta(c.brdf);
  }
  for (int i = 0; i < m_count; ++i) m_select[i] /= total;
  m_all_delta = all_delta;
  m_all_diffuse = all_diffuse;
  m_anisotropic = false;
  for (int i = 0; i < m_count; ++i) {
    const TrowbridgeReitz* d = std::visit(
        [](const auto& m) -> const TrowbridgeReitz* {
          if constexpr (requires { m.distribution(); }) return &m.distribution();
          else if constexpr (requires { m.distribution; }) return &m.distribution;
          else return nullptr;
        },
        m_components[i].brdf);
    if (d && d->alpha_x != d->alpha_y) m_anisotropic = true;
  }
  // A fibre's model reads its direction from the frame's first axis (materials/hair.h).
  m_fibre = std::any_of(m_components.begin(), m_components.begin() + m_count,
                        [](const MaterialComponent& c) { return std::holds_alternative<Hair>(c.brdf); });
  if (m_fibre) m_anisotropic = true;
  // So does a measured BRDF tabulated over wo's azimuth.
  for (int i = 0; i < m_count; ++i)
    if (const auto* m = std::get_if<Measured>(&m_components[i].brdf); m && m->data && !m->data->isotropic) m_anisotropic = true;
}

Rgb Material::albedo_estimate() const {
  Rgb a(0.0f);
  for (int i = 0; i < m_count; ++i)
    a += m_components[i].weight * std::visit([](const auto& m) { return m.albedo_estimate(); }, m_components[i].brdf);
  return a;
}

}  // namespace tray
