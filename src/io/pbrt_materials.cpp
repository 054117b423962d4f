// Material, MakeNamedMaterial and NamedMaterial: pbrt-v4's materials as tray's BRDF models.
// Each pbrt material type maps to the closest model of materials/; docs/pbrt-import.md lists
// the mapping and the approximations, each of which is also a warning at load time.
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/math.h"
#include "io/pbrt_builder.h"
#include "io/pbrt_spectrum.h"
#include "io/measured_file.h"
#include "media/measured_media.h"

namespace tray {

uint32_t PbrtBuilder::material_index(PbrtMaterialRef& ref) {
  if (ref.index >= 0) return uint32_t(ref.index);
  if (m_default_material == UINT32_MAX) {
    // pbrt's default material: diffuse, reflectance 0.5.
    m_default_material = uint32_t(m_scene.materials.size());
    m_scene.materials.push_back(Material(Lambertian{Rgb(0.5f)}));
  }
  return m_default_material;
}

PbrtMaterialRef PbrtBuilder::build_material(const std::string& type, const ParamList& p, const FileLoc& loc,
                                             const std::string& what) {
  auto approx = [&](const std::string& how) { m_diag.warn(loc, fmt::format("{}: {}", what, how)); };
  // "displacement" bumps the surface by a float texture's heights; a constant has no effect.
  int32_t bump_map = -1;
  if (const Param* q = p.find("displacement")) {
    auto named = q->type == ParamType::kTexture ? m_float_textures.find(q->strings.at(0)) : m_float_textures.end();
    if (named != m_float_textures.end() && named->second.scene_texture >= 0)
      bump_map = named->second.height_texture >= 0 ? named->second.height_texture : named->second.scene_texture;
    else
      float_value(p, "displacement", what);
  }
  // pbrt-v4 reads normal maps as linear images and applies them without a uv transform.
  int32_t normal_map = -1;
  if (const Param* q = p.find("normalmap")) {
    const std::string file = p.get_string("normalmap", "");
    const std::string key = resolve_path(file, q->loc);
    if (auto it = m_normal_maps.find(key); it != m_normal_maps.end()) {
      normal_map = it->second;
    } else {
      Image img = read_pbrt_image(file, q->loc, "linear");
      auto texels = std::make_shared<std::vector<Rgb>>(size_t(img.width) * size_t(img.height));
      for (size_t i = 0; i < texels->size(); ++i) (*texels)[i] = Rgb(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]);
      normal_map = m_normal_maps[key] = int32_t(m_scene.textures.size());
      m_scene.textures.push_back(ImageTexture{img.width, img.height, texels, UvTransform{}});
    }
  }
  // A microfacet distribution from roughness or uroughness/vroughness (with pbrt's remapping
  // alpha = sqrt(roughness) unless remaproughness is false). Roughness textures that tray
  // evaluates per hit are left in `roughness_bindings` for the component the distribution
  // goes to (bind_roughness); the distribution holds their averages.
  const bool remap = p.get_bool("remaproughness", true);
  std::vector<TextureBinding> roughness_bindings;
  auto distribution = [&](const std::string& prefix) {
    roughness_bindings.clear();
    // The value of one width's parameter, and its texture (UINT32_MAX: none).
    struct Width {
      float value;
      uint32_t texture = UINT32_MAX;
    };
    auto width = [&](const std::string& name, Width def) -> Width {
      if (auto t = float_scene_texture(p, name)) return {t->average, t->texture};
      if (auto v = float_value(p, name, what)) return {*v};
      return def;
    };
    Width r = width(prefix + "roughness", {0.0f});
    Width u = width(prefix + "uroughness", r), v = width(prefix + "vroughness", r);
    if (u.texture != UINT32_MAX && u.texture == v.texture) {
      roughness_bindings.push_back({0, TextureBinding::kRoughness, u.texture, remap});
    } else {
      if (u.texture != UINT32_MAX) roughness_bindings.push_back({0, TextureBinding::kRoughnessX, u.texture, remap});
      if (v.texture != UINT32_MAX) roughness_bindings.push_back({0, TextureBinding::kRoughnessY, v.texture, remap});
    }
    auto alpha = [&](float x) { return remap ? TrowbridgeReitz::roughness_to_alpha(x) : std::max(x, 0.0f); };
    return TrowbridgeReitz{alpha(u.value), alpha(v.value)};
  };
  // Binds the roughness textures of the last distribution to component c.
  auto bind_roughness = [&](Material& m, int c, const std::vector<TextureBinding>& bindings) {
    for (TextureBinding b : bindings) {
      b.component = uint8_t(c);
      m.bind(b);
    }
  };
  auto eta_of = [&](const std::string& name, float def) {
    const Param* q = p.find(name);
    if (!q) return def;
    if (q->type == ParamType::kFloat || q->type == ParamType::kInteger || q->type == ParamType::kTexture)
      return float_value(p, name, what).value_or(def);
    Rgb e = spectrum_of(*q, SpectrumUse::kUnbounded, what);
    if (e.max() - std::min({e.r, e.g, e.b}) > 1e-3f * e.max())
      approx(fmt::format("\"{}\" varies with wavelength; its mean over the visible is used (no dispersion)", name));
    return e.average();
  };
  // A colour parameter of component c given by an image or checkerboard texture is bound to it.
  auto bind = [&](Material& m, int c, TextureBinding::Param param, const std::string& name) {
    if (auto t = scene_texture(p, name)) m.bind(TextureBinding{uint8_t(c), param, *t});
  };
  auto add = [&](Material m) {
    m.set_normal_map(normal_map);
    m.set_bump_map(bump_map);
    PbrtMaterialRef ref;
    ref.index = int(m_scene.materials.size());
    m_scene.materials.push_back(m);
    p.report_unused(m_diag, what);
    report_unbound_textures(what);
    return ref;
  };
  // A conductor of complex index eta + i k, or of a normal-incidence reflectance.
  auto conductor = [&](const std::string& prefix) {
    Conductor c;
    c.distribution = distribution(prefix);
    if (auto r = spectrum(p, prefix + "reflectance", SpectrumUse::kAlbedo, what)) {
      c.set_reflectance(*r);  // a texture that tray evaluates is bound by the caller
    } else {
      c.eta = spectrum(p, prefix + "eta", SpectrumUse::kUnbounded, what).value_or(named_spectrum("metal-Cu-eta")->rgb);
      c.k = spectrum(p, prefix + "k", SpectrumUse::kUnbounded, what).value_or(named_spectrum("metal-Cu-k")->rgb);
    }
    return c;
  };

  if (type == "interface") {
    p.report_unused(m_diag, what);
    report_unbound_textures(what);
    return {-1, true};
  }
  if (type == "diffuse") {
    Material m(Lambertian{spectrum_or(p, "reflectance", Rgb(0.5f), SpectrumUse::kAlbedo, what)});
    bind(m, 0, TextureBinding::kAlbedo, "reflectance");
    return add(m);
  }
  // The layer between coating and base of pbrt-v4's coated materials: its thickness (of unit
  // extinction), the albedo and asymmetry of a medium in it, and the walks' depth and count.
  auto layer = [&](Coated& c) {
    c.thickness = float(p.get_float("thickness", 0.01));
    if (!(c.thickness > 0) || !std::isfinite(c.thickness))
      pbrt_error(p.find("thickness")->loc, fmt::format("{}: thickness must be a positive number", what));
    c.layer_albedo = spectrum_or(p, "albedo", Rgb(0.0f), SpectrumUse::kAlbedo, what);
    c.g = float(p.get_float("g", 0));
    if (!(std::fabs(c.g) < 1)) pbrt_error(p.find("g")->loc, fmt::format("{}: g must lie between -1 and 1", what));
    auto count = [&](const char* name, int def, int lo) {
      const int v = p.get_int(name, def);
      if (v < lo) pbrt_error(p.find(name)->loc, fmt::format("{}: {} must be at least {}", what, name, lo));
      if (v > 255) approx(fmt::format("{} {} is taken as 255", name, v));
      return uint8_t(std::min(v, 255));
    };
    c.max_depth = count("maxdepth", 10, 0);
    c.samples = count("nsamples", 1, 1);
  };
  if (type == "coateddiffuse") {
    Rgb rho = spectrum_or(p, "reflectance", Rgb(0.5f), SpectrumUse::kAlbedo, what);
    TrowbridgeReitz d = distribution("");
    float eta = eta_of("eta", 1.5f);
    if (!(eta > 0)) pbrt_error(loc, fmt::format("{}: eta must be positive", what));
    // pbrt-v4's random walks through the layer (materials/coated.h), not tray's plastic, whose
    // closed form leaves out the layer's absorption and the walks' depth limit (for a red of
    // 0.7 under the default layer, 3.5 % of the light).
    Coated c;
    c.eta = eta;
    c.distribution = d;
    c.base = Lambertian{rho};
    layer(c);
    Material m(c);
    bind_roughness(m, 0, roughness_bindings);
    bind(m, 0, TextureBinding::kAlbedo, "reflectance");
    return add(m);
  }
  if (type == "conductor") {
    Material m(conductor(""));
    bind_roughness(m, 0, roughness_bindings);
    bind(m, 0, TextureBinding::kReflectance, "reflectance");
    return add(m);
  }
  if (type == "coatedconductor") {
    // The conductor's indices (or those of its reflectance in air) are taken relative to the
    // coating's, as in pbrt-v4.
    Coated c;
    c.eta = eta_of("interface.eta", 1.5f);
    if (!(c.eta > 0)) pbrt_error(loc, fmt::format("{}: interface.eta must be positive", what));
    c.distribution = distribution("interface.");
    const std::vector<TextureBinding> coat_roughness = roughness_bindings;
    Conductor metal = conductor("conductor.");
    std::vector<TextureBinding> metal_roughness = roughness_bindings;
    for (TextureBinding& b : metal_roughness) b.base = true;
    metal.eta = metal.eta * (1 / c.eta);
    metal.k = metal.k * (1 / c.eta);
    c.base = metal;
    layer(c);
    Material m(c);
    bind_roughness(m, 0, coat_roughness);
    bind_roughness(m, 0, metal_roughness);
    bind(m, 0, TextureBinding::kReflectance, "conductor.reflectance");
    return add(m);
  }
  if (type == "dielectric" || type == "thindielectric") {
    float eta = eta_of("eta", 1.5f);
    if (!(eta > 0)) pbrt_error(loc, fmt::format("{}: eta must be positive", what));
    if (type == "thindielectric") return add(Material(Dielectric{eta, true}));
    TrowbridgeReitz d = distribution("");
    if (d.is_smooth() && roughness_bindings.empty()) return add(Material(Dielectric{eta, false}));
    Material m(RoughDielectric{eta, d});
    bind_roughness(m, 0, roughness_bindings);
    return add(m);
  }
  if (type == "diffusetransmission") {
    // pbrt-v4 scales both colours and clamps each to [0, 1].
    const float s = float(p.get_float("scale", 1));
    if (!(s >= 0) || !std::isfinite(s)) pbrt_error(p.find("scale")->loc, fmt::format("{}: scale must be a finite number >= 0", what));
    auto scaled = [&](Rgb c) { return Rgb(std::clamp(c.r * s, 0.0f, 1.0f), std::clamp(c.g * s, 0.0f, 1.0f), std::clamp(c.b * s, 0.0f, 1.0f)); };
    DiffuseTransmission d;
    d.reflectance = scaled(spectrum_or(p, "reflectance", Rgb(0.25f), SpectrumUse::kAlbedo, what));
    d.transmittance = scaled(spectrum_or(p, "transmittance", Rgb(0.25f), SpectrumUse::kAlbedo, what));
    Material m(d);
    if (s == 1) {  // with another scale a texture is averaged (and reported so)
      bind(m, 0, TextureBinding::kReflectance, "reflectance");
      bind(m, 0, TextureBinding::kTransmittance, "transmittance");
    }
    return add(m);
  }
  if (type == "mix") {
    auto names = p.get_strings("materials");
    if (names.size() != 2) pbrt_error(loc, fmt::format("{}: \"materials\" must name two materials", what));
    // A textured amount that tray evaluates per hit scales the two materials' weights at every
    // hit (by 1 - amount and amount); otherwise the amount is a constant (or an average).
    int32_t amount_texture = -1;
    if (const Param* q = p.find("amount"); q && q->type == ParamType::kTexture) {
      auto named = m_float_textures.find(q->strings.at(0));
      if (named != m_float_textures.end() && named->second.scene_texture >= 0) amount_texture = named->second.scene_texture;
    }
    // Texture bindings: the parts' own (pbrt's materials set no weights, which a mix's constant
    // scale would not survive), and one per BRDF for a textured amount. Past tray's limit, the
    // amount is averaged first, then the parts' textures that do not fit.
    std::array<const Material*, 2> parts{};
    size_t needed = 0;
    for (int i = 0; i < 2; ++i) {
      auto it = m_named_materials.find(names[size_t(i)]);
      if (it == m_named_materials.end()) pbrt_error(p.find("materials")->loc, fmt::format("{}: no material named \"{}\"", what, names[size_t(i)]));
      if (it->second.interface) continue;
      parts[size_t(i)] = &m_scene.materials[material_index(it->second)];
      needed += size_t(parts[size_t(i)]->binding_count()) + (amount_texture >= 0 ? size_t(parts[size_t(i)]->size()) : 0);
    }
    if (amount_texture >= 0 && needed > size_t(Material::kMaxBindings)) {
      approx(fmt::format("the mix would need more than {} textures; its amount is replaced by its average", Material::kMaxBindings));
      amount_texture = -1;
    }
    const float amount = amount_texture >= 0 ? 0.5f : std::clamp(float_value(p, "amount", what).value_or(0.5f), 0.0f, 1.0f);
    Material m;
    std::vector<TextureBinding> bindings;
    bool dropped_textures = false;
    for (int i = 0; i < 2; ++i) {
      const float w = amount_texture >= 0 ? 1.0f : i == 0 ? 1 - amount : amount;
      if (!parts[size_t(i)]) {
        approx("mixing with \"interface\" is not supported; that part absorbs instead of letting light through");
        continue;
      }
      if (w == 0) continue;
      const Material& src = *parts[size_t(i)];
      const int first = m.size();
      if (first + src.size() > Material::kMaxComponents)
        pbrt_error(loc, fmt::format("{}: the mix has more than {} BRDFs", what, Material::kMaxComponents));
      for (int c = 0; c < src.size(); ++c) m.add(src.component(c).weight * w, src.component(c).brdf);
      // The mixed material's own textures, then the amount's, on its components.
      std::vector<TextureBinding> own;
      for (int b = 0; b < src.binding_count(); ++b) {
        TextureBinding t = src.binding(b);
        t.component = uint8_t(t.component + first);
        own.push_back(t);
      }
      if (amount_texture >= 0)
        for (int c = 0; c < src.size(); ++c)
          own.push_back(TextureBinding{uint8_t(first + c), TextureBinding::kWeightScale, uint32_t(amount_texture), false, i == 0});
      if (bindings.size() + own.size() <= size_t(Material::kMaxBindings)) {
        bindings.insert(bindings.end(), own.begin(), own.end());
      } else {
        dropped_textures = true;
      }
    }
    if (dropped_textures)
      approx(fmt::format("the mix would need more than {} textures; the textures of \"{}\" are replaced by their averages",
                         Material::kMaxBindings, names[1]));
    for (const TextureBinding& b : bindings) m.bind(b);
    return add(m);
  }
  // tray's own types, for scenes written for tray.
  if (type == "phong") {
    Rgb kd = spectrum_or(p, "reflectance", Rgb(0.0f), SpectrumUse::kAlbedo, what);
    Rgb ks = spectrum_or(p, "specular", Rgb(0.5f), SpectrumUse::kAlbedo, what);
    float n = float(p.get_float("exponent", 20));
    if (!(n > 0)) pbrt_error(loc, fmt::format("{}: the exponent must be positive", what));
    if ((kd + ks).max() > 1) approx("reflectance + specular exceeds 1: the material reflects more than it receives");
    Material m;
    if (!kd.is_black() || scene_texture(p, "reflectance")) {
      m.add(Rgb(1.0f), Lambertian{kd});
      bind(m, 0, TextureBinding::kAlbedo, "reflectance");
    }
    m.add(Rgb(1.0f), Phong{ks, n});
    bind(m, m.size() - 1, TextureBinding::kSpecular, "specular");
    return add(m);
  }
  if (type == "orennayar") {
    Rgb kd = spectrum_or(p, "reflectance", Rgb(0.5f), SpectrumUse::kAlbedo, what);
    float sigma = float_value(p, "sigma", what).value_or(0.0f);
    if (sigma < 0 || sigma > 90) pbrt_error(loc, fmt::format("{}: sigma must be in [0, 90] degrees", what));
    Material m(OrenNayar{kd, radians(sigma)});
    bind(m, 0, TextureBinding::kAlbedo, "reflectance");
    return add(m);
  }
  if (type == "hair") {
    // pbrt-v4's hair BSDF (materials/hair.h), on the tubes that tray makes of curves.
    const float beta_m = float_value(p, "beta_m", what).value_or(0.3f);
    const float beta_n = float_value(p, "beta_n", what).value_or(0.3f);
    if (!(beta_m > 0 && beta_m <= 1)) pbrt_error(loc, fmt::format("{}: beta_m must lie in (0, 1]", what));
    if (!(beta_n > 0 && beta_n <= 1)) pbrt_error(loc, fmt::format("{}: beta_n must lie in (0, 1]", what));
    const float eta = float_value(p, "eta", what).value_or(1.55f);
    if (!(eta > 0) || !std::isfinite(eta)) pbrt_error(loc, fmt::format("{}: eta must be positive", what));
    const float alpha = float_value(p, "alpha", what).value_or(2.0f);
    if (!(std::fabs(alpha) <= 90)) pbrt_error(loc, fmt::format("{}: alpha must lie in [-90, 90] degrees", what));
    Rgb sigma_a;  // never negative: spectrum() refuses negative absorption
    bool from_colour = false;
    if (std::optional<Rgb> given = spectrum(p, "sigma_a", SpectrumUse::kUnbounded, what)) {
      sigma_a = *given;
    } else if (p.find("reflectance")) {
      sigma_a = Hair::sigma_a_from_colour(spectrum_or(p, "reflectance", Rgb(0.5f), SpectrumUse::kAlbedo, what), beta_n);
      from_colour = true;
    } else {
      const bool given = p.find("eumelanin") || p.find("pheomelanin");
      const float eu = float_value(p, "eumelanin", what).value_or(given ? 0.0f : 1.3f);
      const float pheo = float_value(p, "pheomelanin", what).value_or(0.0f);
      if (!(eu >= 0 && pheo >= 0) || !std::isfinite(eu + pheo)) pbrt_error(loc, fmt::format("{}: melanin concentrations must not be negative", what));
      sigma_a = Hair::sigma_a_from_melanin(eu, pheo);
    }
    Material m(Hair(sigma_a, eta, beta_m, beta_n, alpha));
    if (from_colour) bind(m, 0, TextureBinding::kReflectance, "reflectance");  // when it is a texture
    return add(m);
  }
  if (type == "subsurface") {
    // A dielectric boundary around a homogeneous medium, traced by the volumetric path tracer:
    // the random walk that pbrt's BSSRDF approximates.
    Medium medium;
    const float scale = float(p.get_float("scale", 1));
    if (!(scale >= 0) || !std::isfinite(scale)) pbrt_error(loc, fmt::format("{}: scale must be a non-negative number", what));
    const float eta = eta_of("eta", 1.33f);
    if (!(eta > 0)) pbrt_error(loc, fmt::format("{}: eta must be positive", what));
    medium.phase.g = float(p.get_float("g", 0));
    const std::string name = p.get_string("name", "");
    if (!name.empty()) {
      const auto measured = measured_medium(name);
      if (!measured) pbrt_error(p.find("name")->loc, fmt::format("{}: no measured medium is named \"{}\"", what, name));
      if (medium.phase.g != 0) approx("\"g\" is ignored with named coefficients (they are reduced scattering coefficients, for g = 0)");
      medium.phase.g = 0;
      medium.sigma_a = measured->sigma_a;
      medium.sigma_s = measured->sigma_s;
    } else if (p.find("sigma_a") || p.find("sigma_s")) {
      if (!p.find("sigma_a") || !p.find("sigma_s")) pbrt_error(loc, fmt::format("{}: \"sigma_a\" and \"sigma_s\" go together", what));
      medium.sigma_a = spectrum_or(p, "sigma_a", Rgb(0.0f), SpectrumUse::kUnbounded, what);
      medium.sigma_s = spectrum_or(p, "sigma_s", Rgb(0.0f), SpectrumUse::kUnbounded, what);
    } else if (p.find("reflectance")) {
      // The albedo whose diffusion reflectance is the colour asked for, the mean free path mfp.
      const Rgb r = spectrum_or(p, "reflectance", Rgb(0.5f), SpectrumUse::kAlbedo, what);
      const Rgb mfp = spectrum_or(p, "mfp", Rgb(1.0f), SpectrumUse::kUnbounded, what);
      for (int c = 0; c < 3; ++c) {
        if (!(mfp[c] > 0)) pbrt_error(loc, fmt::format("{}: \"mfp\" must be positive", what));
        const float a = albedo_for_diffuse_reflectance(std::clamp(r[c], 0.0f, 1.0f), eta);
        (c == 0 ? medium.sigma_s.r : c == 1 ? medium.sigma_s.g : medium.sigma_s.b) = a / mfp[c];
        (c == 0 ? medium.sigma_a.r : c == 1 ? medium.sigma_a.g : medium.sigma_a.b) = (1 - a) / mfp[c];
      }
      approx("\"reflectance\" is turned into coefficients by the diffusion dipole's reflectance (Jensen et al. 2001); "
             "the random walk's reflectance is close to it, not equal");
    } else {
      const MeasuredMedium milk = *measured_medium("Wholemilk");  // pbrt-v4's default coefficients
      medium.sigma_a = milk.sigma_a;
      medium.sigma_s = milk.sigma_s;
    }
    medium.sigma_a *= scale;
    medium.sigma_s *= scale;
    for (const Rgb& c : {medium.sigma_a, medium.sigma_s})
      if (!c.is_finite() || c.max() > 1e30f || std::min({c.r, c.g, c.b}) < 0)
        pbrt_error(loc, fmt::format("{}: sigma_a and sigma_s times scale must lie in [0, 1e30]", what));
    if (!(std::fabs(medium.phase.g) < 1)) pbrt_error(loc, fmt::format("{}: g must lie strictly between -1 and 1", what));
    TrowbridgeReitz d = distribution("");
    Material m = d.is_smooth() && roughness_bindings.empty() ? Material(Dielectric{eta, false}) : Material(RoughDielectric{eta, d});
    if (!d.is_smooth() || !roughness_bindings.empty()) bind_roughness(m, 0, roughness_bindings);
    PbrtMaterialRef ref = add(m);
    ref.interior_medium = int32_t(m_scene.media.size());
    m_scene.media.push_back(medium);
    return ref;
  }
  if (type == "measured") {
    // The RGL database's tensor files (materials/measured.h); a file's errors name it.
    const Param* file = p.find("filename");
    if (!file || file->strings.empty()) pbrt_error(loc, fmt::format("{}: \"filename\" is required (a measured BRDF, .bsdf)", what));
    const std::string path = resolve_path(p.get_string("filename", ""), file->loc);
    return add(Material(Measured{load_measured_bsdf(path)}));
  }
  pbrt_error(loc, fmt::format("unknown material type \"{}\"", type));
}

void PbrtBuilder::material(Directive& d) {
  auto at = m_gs.attributes.find("material");
  if (at != m_gs.attributes.end()) d.params.defaults = &at->second;
  m_gs.material = build_material(d.strings[0], d.params, d.loc, fmt::format("Material \"{}\"", d.strings[0]));
}

void PbrtBuilder::make_named_material(Directive& d) {
  const std::string& name = d.strings[0];
  auto at = m_gs.attributes.find("material");
  if (at != m_gs.attributes.end()) d.params.defaults = &at->second;
  std::string type = d.params.get_string("type", "");
  if (type.empty()) pbrt_error(d.loc, fmt::format("MakeNamedMaterial \"{}\": the \"string type\" parameter is required", name));
  if (m_named_materials.count(name)) m_diag.warn(d.loc, fmt::format("material \"{}\" is defined again; the new one replaces it", name));
  m_named_materials[name] = build_material(type, d.params, d.loc, fmt::format("MakeNamedMaterial \"{}\" (\"{}\")", name, type));
}

void PbrtBuilder::named_material(Directive& d) {
  auto it = m_named_materials.find(d.strings[0]);
  if (it == m_named_materials.end()) pbrt_error(d.loc, fmt::format("NamedMaterial: no material named \"{}\"", d.strings[0]));
  m_gs.material = it->second;
}

}  // namespace tray
