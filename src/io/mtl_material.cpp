#include "io/mtl_material.h"

#include <fmt/core.h>

#include <algorithm>

namespace tray {

namespace {

Rgb clamp01(Rgb c) { return {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f)}; }

bool is_glass(int illum) { return illum == 4 || illum == 6 || illum == 7 || illum == 9; }
bool is_mirror(int illum) { return illum == 3 || illum == 5 || illum == 8; }

}  // namespace

MtlMaterial mtl_material(const ObjMaterial& m, bool textured, bool roughness_map, bool specular_map) {
  MtlMaterial out;
  const Rgb kd = clamp01(m.kd), ks = clamp01(m.ks);
  // With a roughness map, Pr only says that the rough lobes exist; the map sets their width.
  const float rough = roughness_map && m.roughness <= 0 ? 0.5f : std::clamp(m.roughness, 0.0f, 1.0f);
  const float metal = std::clamp(m.metallic, 0.0f, 1.0f);
  const float alpha = TrowbridgeReitz::roughness_to_alpha(rough);
  const TrowbridgeReitz dist{alpha, alpha};
  auto note = [&](std::string s) { out.notes.push_back(fmt::format("material \"{}\": {}", m.name, s)); };

  if (!m.unused_maps.empty()) {
    std::string keys;
    for (const std::string& k : m.unused_maps) keys += (keys.empty() ? "" : ", ") + k;
    note(fmt::format("{} {} not supported; the material is made without {}", keys, m.unused_maps.size() == 1 ? "is" : "are",
                     m.unused_maps.size() == 1 ? "it" : "them"));
  }
  if (is_glass(m.illum)) {
    float eta = m.ior > 1 ? m.ior : 1.5f;
    if (m.ior <= 1) note(fmt::format("illum {} is glass, but Ni {} is not above 1; an index of 1.5 is used", m.illum, m.ior));
    if (eta > 10) {
      // The range of JSON scenes' dielectrics; no transparent material comes near it.
      note(fmt::format("Ni {} is above 10; 10 is used", eta));
      eta = 10;
    }
    // Tf tints the light each refraction passes; a black Tf (which some exporters write for
    // every material) would make the glass opaque and is taken as clear.
    const Rgb tint = m.tf.is_black() ? Rgb(1.0f) : clamp01(m.tf);
    if (rough > 0) {
      out.material = Material(RoughDielectric{eta, dist, tint});
      out.rough.push_back(0);
    } else {
      out.material = Material(Dielectric{eta, false, tint});
    }
    if (textured) note("map_Kd does not apply to glass");
    return out;
  }
  // A cut-out, emitters included: an emitter's light samples then carry its opacity.
  out.cut_out = true;
  if (m.dissolve <= 0 && m.map_d.empty())
    note("d 0 (or Tr 1) would make the surface invisible; it is taken as opaque, as the exporters that write it mean");

  // The non-metallic part: diffuse and specular, scaled together to conserve energy.
  const bool mirror = is_mirror(m.illum);
  bool specular = !ks.is_black() && m.illum != 0 && m.illum != 1;
  if (specular && !mirror && m.ns <= 0) {
    note("Ks without a positive Ns exponent has no Phong lobe; only Kd is used");
    specular = false;
  }
  // The exponent's range in JSON scenes: narrower lobes than 1e6 are mirrors for all purposes.
  float ns = m.ns;
  if (specular && !mirror && ns > 1e6f) {
    note(fmt::format("Ns {} is above 1e6; 1e6 is used", ns));
    ns = 1e6f;
  }
  float scale = 1;
  if (specular) {
    float peak = std::max({kd.r + ks.r, kd.g + ks.g, kd.b + ks.b});
    if (peak > 1) {
      scale = 1 / peak;
      note(fmt::format("Kd + Ks reaches {:.3g}, more light than arrives; both are scaled by {:.3g}", peak, scale));
    }
  }
  const float base = 1 - metal;
  Material& mat = out.material;
  if (base > 0) {
    if (!specular && metal == 0 && !textured) {
      mat = Material(Lambertian{kd});
      out.diffuse = 0;
    } else if (!kd.is_black() || textured) {
      out.diffuse = mat.size();
      mat.add(kd * (scale * base), Lambertian{Rgb(1.0f)});
    }
    if (specular) {
      // With map_Ks the lobe's weight carries Ks and the texture sets its colour at each hit.
      if (!mirror) {
        if (specular_map) {
          out.specular = mat.size();
          mat.add(ks * (scale * base), Phong{Rgb(1.0f), ns});
        } else {
          mat.add(Rgb(scale * base), Phong{ks, ns});
        }
      } else if (rough > 0) {
        out.rough.push_back(mat.size());
        mat.add(Rgb(scale * base), Conductor{Rgb(1.0f), conductor_k_of_reflectance(ks), dist});
      } else if (specular_map) {
        out.specular = mat.size();
        out.specular_param = TextureBinding::kReflectance;
        mat.add(ks * (scale * base), Mirror{Rgb(1.0f)});
      } else {
        mat.add(Rgb(scale * base), Mirror{ks});
      }
    }
  }
  if (specular_map && out.specular < 0)
    note(specular ? "map_Ks does not apply to rough mirrors (their Ks sets a conductor's index); Ks is used"
                  : "map_Ks has no specular lobe to colour here (it needs Ks and a model with a highlight)");
  if (metal > 0) {
    Rgb r = ks.is_black() ? kd : ks;
    out.rough.push_back(mat.size());
    mat.add(Rgb(metal), Conductor{Rgb(1.0f), conductor_k_of_reflectance(r), dist});
  }
  if (rough > 0 && metal == 0 && !mirror)
    note(fmt::format("{} applies to metals (Pm), mirrors (illum 3, 5, 8) and glass; here it is not used", roughness_map ? "map_Pr" : "Pr"));
  if (out.cut_out && m.dissolve > 0 && m.dissolve < 1) mat.set_alpha(m.dissolve);
  return out;
}

}  // namespace tray
