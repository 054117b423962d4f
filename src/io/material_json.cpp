#include "io/material_json.h"

#include <fmt/core.h>

#include "io/measured_file.h"
#include "materials/metal_ior.h"

namespace tray {

namespace {

// Every type read_brdf knows, for the message about an unknown one ("mix" is read by the scene).
constexpr const char* kTypes =
    "lambertian, phong, oren_nayar, mirror, dielectric, conductor, rough_dielectric, plastic, coated, diffuse_transmission, hair, measured, "
    "mix or interface";

// Fails at the second of two keys that must not both be given.
void exclusive(JsonObject& o, const char* a, const char* b) {
  if (o.has(a) && o.has(b)) o.at(b).fail(fmt::format("give either \"{}\" or \"{}\", not both", a, b));
}

// A width alpha from "alpha" (in [0, 1]) or "roughness" (in [0, 1], alpha = sqrt(roughness)).
float read_alpha(JsonObject& o, const char* roughness_key, const char* alpha_key, float default_alpha) {
  exclusive(o, roughness_key, alpha_key);
  if (o.has(alpha_key)) return float(o.number(alpha_key, 0, 0, 1));
  if (o.has(roughness_key)) return TrowbridgeReitz::roughness_to_alpha(float(o.number(roughness_key, 0, 0, 1)));
  return default_alpha;
}

// The microfacet widths: isotropic "roughness" or "alpha", or anisotropic "roughness_u" and
// "roughness_v" (or "alpha_u" and "alpha_v") along the shading frame's tangent and bitangent.
TrowbridgeReitz read_distribution(JsonObject& o, float default_alpha) {
  bool iso = o.has("roughness") || o.has("alpha");
  bool aniso = o.has("roughness_u") || o.has("roughness_v") || o.has("alpha_u") || o.has("alpha_v");
  if (iso && aniso)
    o.at(o.has("roughness") ? "roughness" : "alpha")
        .fail("give an isotropic roughness or the anisotropic roughness_u and roughness_v, not both");
  if (!aniso) {
    float a = read_alpha(o, "roughness", "alpha", default_alpha);
    return {a, a};
  }
  bool has_u = o.has("roughness_u") || o.has("alpha_u"), has_v = o.has("roughness_v") || o.has("alpha_v");
  if (!has_u || !has_v) o.path().fail("anisotropic roughness needs both a _u and a _v value");
  float u = read_alpha(o, "roughness_u", "alpha_u", default_alpha);
  float v = read_alpha(o, "roughness_v", "alpha_v", default_alpha);
  return {u, v};
}

// The index of refraction "eta" of a dielectric, in (0, 10].
float read_eta(JsonObject& o) {
  float eta = float(o.number("eta", 1.5, 0, 10));
  if (eta <= 0) o.at("eta").fail("the index of refraction must be positive");
  return eta;
}

// A conductor's complex index: its normal-incidence "reflectance", a "metal" preset, or its
// index given by eta_key and k_key; copper when none is given.
void read_conductor_index(JsonObject& o, Conductor& c, const char* eta_key, const char* k_key) {
  bool has_metal = o.has("metal"), has_eta = o.has(eta_key), has_k = o.has(k_key), has_r = o.has("reflectance");
  if (has_metal && (has_eta || has_k))
    o.at(has_eta ? eta_key : k_key).fail(fmt::format("give either \"metal\" or \"{}\" and \"{}\", not both", eta_key, k_key));
  if (has_r && (has_metal || has_eta || has_k))
    o.at("reflectance").fail(fmt::format("give one of \"reflectance\", \"metal\", or \"{}\" and \"{}\"", eta_key, k_key));
  if (has_r) {
    c.set_reflectance(o.rgb("reflectance", 0, 1));
  } else if (has_metal) {
    std::string name = o.string("metal");
    const MetalIor* m = find_metal(name);
    if (!m) o.at("metal").fail(fmt::format("unknown metal \"{}\" (expected one of {})", name, metal_names()));
    c.eta = m->eta;
    c.k = m->k;
  } else if (has_eta || has_k) {
    if (!has_eta || !has_k) o.path().fail(fmt::format("a conductor needs both \"{}\" and \"{}\" (or a \"metal\")", eta_key, k_key));
    c.eta = o.rgb(eta_key, 0, 100);
    c.k = o.rgb(k_key, 0, 100);
    for (int i = 0; i < 3; ++i)
      if (c.eta[i] == 0 && c.k[i] == 0) o.at(eta_key).fail("eta and k must not both be zero in a channel");
  }
}

Brdf read_conductor(JsonObject& o) {
  Conductor c;
  read_conductor_index(o, c, "eta", "k");
  c.distribution = read_distribution(o, 0);
  return c;
}

// A base under a coating (materials/coated.h): the coating's eta and roughness, a "diffuse" base
// of "albedo" or a "conductor" base (its "metal", "conductor_eta" and "conductor_k", or its
// "reflectance", all in air; "base_roughness"), and the layer.
Brdf read_coated(JsonObject& o) {
  Coated c;
  c.eta = read_eta(o);
  c.distribution = read_distribution(o, 0);
  const std::string base = o.string("base", "diffuse");
  if (base == "diffuse") {
    for (const char* k : {"metal", "conductor_eta", "conductor_k", "reflectance", "base_roughness", "base_alpha"})
      if (o.has(k)) o.at(k).fail("only a \"conductor\" base takes this (the diffuse base has an \"albedo\")");
    c.base = Lambertian{o.rgb("albedo", Rgb(0.5f), 0, 1)};
  } else if (base == "conductor") {
    if (o.has("albedo")) o.at("albedo").fail("a conductor base has no albedo (give its \"metal\", \"conductor_eta\" and \"conductor_k\", or \"reflectance\")");
    Conductor m;
    read_conductor_index(o, m, "conductor_eta", "conductor_k");
    // Seen from inside the coating, as pbrt-v4 sees it.
    m.eta = m.eta * (1 / c.eta);
    m.k = m.k * (1 / c.eta);
    const float a = read_alpha(o, "base_roughness", "base_alpha", 0);
    m.distribution = {a, a};
    c.base = m;
  } else {
    o.at("base").fail(fmt::format("unknown base \"{}\" (expected diffuse or conductor)", base));
  }
  c.thickness = float(o.number("thickness", 0.01, 0, 1e6));
  if (!(c.thickness > 0)) o.at("thickness").fail("the thickness must be positive");
  c.layer_albedo = o.rgb("layer_albedo", Rgb(0.0f), 0, 1);
  c.g = float(o.number("g", 0, -1, 1));
  if (std::fabs(c.g) >= 1) o.at("g").fail("g must lie strictly between -1 and 1");
  c.max_depth = uint8_t(o.integer("max_depth", 10, 0, 255));
  c.samples = uint8_t(o.integer("samples", 1, 1, 255));
  return c;
}

// A fibre (materials/hair.h): its absorption given as "sigma_a", as the colour "reflectance",
// or as melanin concentrations ("eumelanin", "pheomelanin"; by default eumelanin 1.3, brown).
Hair read_hair(JsonObject& o) {
  const float eta = float(o.number("eta", 1.55, 0, 10));
  if (!(eta > 0)) o.at("eta").fail("the index of refraction must be positive");
  auto roughness = [&](const char* key) {
    const float b = float(o.number(key, 0.3, 0, 1));
    if (!(b > 0)) o.at(key).fail(fmt::format("{} must be positive (at most 1)", key));
    return b;
  };
  const float beta_m = roughness("beta_m"), beta_n = roughness("beta_n");
  const float alpha = float(o.number("alpha", 2, -90, 90));
  const bool melanin = o.has("eumelanin") || o.has("pheomelanin");
  if (int(o.has("sigma_a")) + int(o.has("reflectance")) + int(melanin) > 1)
    o.path().fail("give one of \"sigma_a\", \"reflectance\", or \"eumelanin\" and \"pheomelanin\"");
  Rgb sigma_a;
  if (o.has("sigma_a")) {
    sigma_a = o.rgb("sigma_a", 0, 1e30f);
  } else if (o.has("reflectance")) {
    sigma_a = Hair::sigma_a_from_colour(o.rgb("reflectance", 0, 1), beta_n);
  } else {
    const float eu = float(o.number("eumelanin", melanin ? 0 : 1.3, 0, 1e6));
    const float pheo = float(o.number("pheomelanin", 0, 0, 1e6));
    sigma_a = Hair::sigma_a_from_melanin(eu, pheo);
  }
  return Hair(sigma_a, eta, beta_m, beta_n, alpha);
}

}  // namespace

Brdf read_brdf(JsonObject& o, const std::string& type, const ResolvePath& resolve) {
  if (type == "lambertian") return Lambertian{o.rgb("albedo", Rgb(0.5f), 0, 1)};
  if (type == "phong") {
    exclusive(o, "specular", "ks");
    Phong p;
    p.specular = o.rgb(o.has("ks") ? "ks" : "specular", p.specular, 0, 1);
    p.exponent = float(o.number("exponent", p.exponent, 0, 1e6));
    if (p.exponent <= 0) o.at("exponent").fail("the exponent must be positive");
    return p;
  }
  if (type == "oren_nayar") {
    OrenNayar b;
    b.albedo = o.rgb("albedo", b.albedo, 0, 1);
    b.sigma = radians(float(o.number("sigma", 20, 0, 90)));
    return b;
  }
  if (type == "mirror") return Mirror{o.rgb("reflectance", Rgb(1.0f), 0, 1)};
  if (type == "dielectric") {
    float eta = read_eta(o);
    bool thin = o.boolean("thin", false);
    return Dielectric{eta, thin, o.rgb("transmittance", Rgb(1.0f), 0, 1)};
  }
  if (type == "conductor") return read_conductor(o);
  if (type == "rough_dielectric") {
    float eta = read_eta(o);
    TrowbridgeReitz d = read_distribution(o, TrowbridgeReitz::roughness_to_alpha(0.01f));
    return RoughDielectric{eta, d, o.rgb("transmittance", Rgb(1.0f), 0, 1)};
  }
  if (type == "plastic") {
    Rgb albedo = o.rgb("albedo", Rgb(0.5f), 0, 1);
    float eta = read_eta(o);
    return Plastic(albedo, eta, read_distribution(o, 0));
  }
  if (type == "coated") return read_coated(o);
  if (type == "hair") return read_hair(o);
  if (type == "measured") {
    // A tabulated BRDF of the RGL database (materials/measured.h); errors in the file name it.
    const std::string file = o.string("file");
    return Measured{load_measured_bsdf(resolve ? resolve(file) : file)};
  }
  if (type == "diffuse_transmission") {
    DiffuseTransmission d;
    d.reflectance = o.rgb("reflectance", d.reflectance, 0, 1);
    d.transmittance = o.rgb("transmittance", d.transmittance, 0, 1);
    const Rgb sum = d.reflectance + d.transmittance;
    if (sum.max() > 1) o.at("transmittance").fail("reflectance + transmittance exceeds 1 (the sheet would make light)");
    return d;
  }
  o.at("type").fail(fmt::format("unknown material type \"{}\" (expected {})", type, kTypes));
}

}  // namespace tray
