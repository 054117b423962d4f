// Spectrum and float parameters of pbrt scenes, and the Texture directive. Image maps (uv
// mapping) and 2D checkerboards become tray textures bound to the colour parameters that use
// them; constants, and scales and mixes of constants, become the constant they are; every
// other texture, and any texture of a parameter tray cannot texture (roughness, a mix amount),
// is replaced by its average, with a warning.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/image_io.h"
#include "io/pbrt_builder.h"
#include "io/pbrt_spectrum.h"

namespace tray {

namespace {

// Reads "lambda value" pairs from a spectrum file (whitespace separated, '#' comments).
std::optional<SampledSpectrum> read_spectrum_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  std::vector<double> v;
  std::string line;
  while (std::getline(f, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream in(line);
    double x;
    while (in >> x) v.push_back(x);
    if (!in.eof()) return std::nullopt;
  }
  if (v.size() < 2 || v.size() % 2) return std::nullopt;
  SampledSpectrum s;
  for (size_t i = 0; i < v.size(); i += 2) {
    if (!s.lambda.empty() && v[i] <= s.lambda.back()) return std::nullopt;
    s.lambda.push_back(v[i]);
    s.value.push_back(v[i + 1]);
  }
  return s;
}

}  // namespace

Rgb PbrtBuilder::spectrum_of(const Param& p, SpectrumUse use, const std::string& what) {
  Rgb c;
  switch (p.type) {
    case ParamType::kRgb:
      if (p.numbers.size() != 3) pbrt_error(p.loc, fmt::format("\"{}\" needs 3 numbers, not {}", p.declaration(), p.numbers.size()));
      c = Rgb(float(p.numbers[0]), float(p.numbers[1]), float(p.numbers[2]));
      if (m_gs.color_space != "srgb") {
        // Given in the ColorSpace of the graphics state; tray works in linear sRGB.
        c = to_linear_srgb(c, *rgb_color_space(m_gs.color_space), use == SpectrumUse::kIlluminant);
        if (use != SpectrumUse::kAlbedo && std::min({c.r, c.g, c.b}) < 0 && std::min({p.numbers[0], p.numbers[1], p.numbers[2]}) >= 0) {
          m_diag.warn(p.loc, fmt::format("{}: \"{}\" in {} lies outside sRGB's gamut; its negative channels are clamped to 0", what, p.name,
                                         m_gs.color_space));
          c = Rgb(std::max(c.r, 0.0f), std::max(c.g, 0.0f), std::max(c.b, 0.0f));
        }
      }
      break;
    case ParamType::kBlackbody:
      if (!(p.numbers[0] > 0)) pbrt_error(p.loc, "a blackbody temperature must be positive (in kelvin)");
      c = use == SpectrumUse::kIlluminant ? blackbody_light_rgb(p.numbers[0]) : blackbody_reflectance_rgb(p.numbers[0]);
      break;
    case ParamType::kSpectrum: {
      std::optional<SampledSpectrum> s;
      if (!p.strings.empty()) {
        if (auto named = named_spectrum(p.strings[0])) {
          if (named->dispersive)
            m_diag.warn(p.loc, fmt::format("{}: \"{}\" varies with wavelength; tray uses its index at 587.6 nm (no dispersion)", what, p.strings[0]));
          return named->rgb;
        }
        std::string path = resolve_path(p.strings[0], p.loc);
        s = read_spectrum_file(path);
        if (!s) pbrt_error(p.loc, fmt::format("\"{}\" is neither a named spectrum nor a readable spectrum file", p.strings[0]));
        m_diag.warn(p.loc, fmt::format("{}: the spectrum in \"{}\" is converted to RGB", what, p.strings[0]));
      } else {
        s.emplace();
        for (size_t i = 0; i < p.numbers.size(); i += 2) {
          if (!s->lambda.empty() && p.numbers[i] <= s->lambda.back())
            pbrt_error(p.loc, "the wavelengths of a spectrum must increase");
          s->lambda.push_back(p.numbers[i]);
          s->value.push_back(p.numbers[i + 1]);
        }
      }
      c = use == SpectrumUse::kIlluminant ? light_rgb(sampled_xyz(*s)) : reflectance_rgb(*s);
      // The colour of an unbounded or emission spectrum may fall outside sRGB.
      c = Rgb(std::max(c.r, 0.0f), std::max(c.g, 0.0f), std::max(c.b, 0.0f));
      break;
    }
    case ParamType::kFloat:
      c = Rgb(float(p.numbers.at(0)));
      break;
    case ParamType::kTexture: {
      const std::string& name = p.strings.at(0);
      auto it = m_spectrum_textures.find(name);
      if (it == m_spectrum_textures.end()) it = m_float_textures.find(name);
      if (it == m_float_textures.end()) pbrt_error(p.loc, fmt::format("{}: no texture named \"{}\"", what, name));
      if (!it->second.constant) m_unbound.emplace_back(p.loc, fmt::format("texture \"{}\" of \"{}\"", name, p.name));
      c = it->second.average;
      break;
    }
    default: pbrt_error(p.loc, fmt::format("{}: \"{}\" must be a spectrum (rgb, blackbody or spectrum) or a texture", what, p.name));
  }
  if (p.type != ParamType::kTexture && p.numbers.size() > 3 && p.type != ParamType::kSpectrum)
    pbrt_error(p.loc, fmt::format("{}: \"{}\" takes one value", what, p.name));
  // Negative emission or indices of refraction have no meaning (reflectances are clamped below).
  if (use != SpectrumUse::kAlbedo && std::min({c.r, c.g, c.b}) < 0)
    pbrt_error(p.loc, fmt::format("{}: \"{}\" must not be negative", what, p.declaration()));
  if (use == SpectrumUse::kAlbedo && (c.max() > 1 || std::min({c.r, c.g, c.b}) < 0)) {
    m_diag.warn(p.loc, fmt::format("{}: the reflectance of \"{}\" is clamped to [0, 1]", what, p.name));
    c = Rgb(std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f));
  }
  return c;
}

std::optional<Rgb> PbrtBuilder::spectrum(const ParamList& params, std::string_view name, SpectrumUse use, const std::string& what) {
  const Param* p = params.find(name);
  if (!p) return std::nullopt;
  return spectrum_of(*p, use, what);
}

Rgb PbrtBuilder::spectrum_or(const ParamList& params, std::string_view name, Rgb def, SpectrumUse use, const std::string& what) {
  return spectrum(params, name, use, what).value_or(def);
}

std::optional<float> PbrtBuilder::float_value(const ParamList& params, std::string_view name, const std::string& what) {
  const Param* p = params.find(name);
  if (!p) return std::nullopt;
  if (p->type == ParamType::kFloat || p->type == ParamType::kInteger) {
    if (p->numbers.size() != 1) pbrt_error(p->loc, fmt::format("{}: \"{}\" takes one value", what, p->name));
    return float(p->numbers[0]);
  }
  if (p->type == ParamType::kTexture) {
    const std::string& tex = p->strings.at(0);
    const NamedTexture* named = nullptr;
    if (auto f = m_float_textures.find(tex); f != m_float_textures.end())
      named = &f->second;
    else if (auto s = m_spectrum_textures.find(tex); s != m_spectrum_textures.end())
      named = &s->second;
    if (!named) pbrt_error(p->loc, fmt::format("{}: no texture named \"{}\"", what, tex));
    if (!named->constant)
      m_diag.warn(p->loc, fmt::format("{}: the texture \"{}\" of \"{}\" is replaced by its average", what, tex, p->name));
    return named->average.average();
  }
  pbrt_error(p->loc, fmt::format("{}: \"{}\" must be a float or a texture, not {}", what, p->name, param_type_name(p->type)));
}

Image PbrtBuilder::read_pbrt_image(const std::string& file, const FileLoc& loc, const std::string& encoding) {
  std::string path = resolve_path(file, loc);
  bool gamma = encoding.rfind("gamma ", 0) == 0;
  if (encoding != "sRGB" && encoding != "linear" && !gamma)
    pbrt_error(loc, fmt::format("unknown image encoding \"{}\" (expected sRGB, linear or \"gamma <value>\")", encoding));
  Image img;
  try {
    img = read_image(path, encoding == "sRGB");
  } catch (const InputError& e) {
    pbrt_error(loc, e.what());
  }
  // Every read counts, so that a small scene naming one large image many times stops here.
  m_image_pixels += size_t(img.width) * size_t(img.height);
  if (m_image_pixels > kMaxImagePixels)
    pbrt_error(loc, fmt::format("the scene's images hold more than {} pixels in all (2^30)", kMaxImagePixels));
  if (gamma) {
    float g = float(std::atof(encoding.c_str() + 6));
    std::string ext = std::filesystem::path(path).extension().string();
    for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    // The encoding applies to 8-bit images only; floating-point images are linear.
    if (ext != ".exr" && ext != ".hdr")
      for (float& v : img.rgb) v = std::pow(std::max(v, 0.0f), g);
  }
  return img;
}

std::optional<uint32_t> PbrtBuilder::scene_texture(const ParamList& params, const std::string& name) {
  const Param* p = params.find(name);
  if (!p || p->type != ParamType::kTexture) return std::nullopt;
  auto it = m_spectrum_textures.find(p->strings.at(0));
  if (it == m_spectrum_textures.end() || it->second.scene_texture < 0) return std::nullopt;
  std::erase_if(m_unbound, [&](const auto& u) { return u.first.line == p->loc.line && u.first.col == p->loc.col && u.first.file == p->loc.file; });
  return uint32_t(it->second.scene_texture);
}

std::optional<PbrtBuilder::FloatTexture> PbrtBuilder::float_scene_texture(const ParamList& params, const std::string& name) {
  const Param* p = params.find(name);
  if (!p || p->type != ParamType::kTexture) return std::nullopt;
  auto it = m_float_textures.find(p->strings.at(0));
  if (it == m_float_textures.end() || it->second.scene_texture < 0) return std::nullopt;
  return FloatTexture{uint32_t(it->second.scene_texture), it->second.average.average()};
}

void PbrtBuilder::report_unbound_textures(const std::string& what) {
  for (const auto& [loc, text] : m_unbound) m_diag.warn(loc, fmt::format("{}: the {} is replaced by its average", what, text));
  m_unbound.clear();
}

void PbrtBuilder::texture(Directive& d) {
  const std::string& name = d.strings[0];
  std::string type = d.strings[1];
  const std::string& cls = d.strings[2];
  ParamList& p = d.params;
  auto at = m_gs.attributes.find("texture");
  if (at != m_gs.attributes.end()) p.defaults = &at->second;
  const std::string what = fmt::format("Texture \"{}\" (\"{}\")", name, cls);
  if (type == "color") type = "spectrum";  // pbrt-v3
  if (type != "float" && type != "spectrum")
    pbrt_error(d.loc, fmt::format("{}: the texture type must be \"float\" or \"spectrum\", not \"{}\"", what, type));
  bool is_float = type == "float";
  // The value of a parameter that may itself be a texture: its average, its scene texture (and
  // a noise's heights) when tray has one. Float parameters (`amount`, `scale`) take float
  // textures whatever the texture's type.
  struct Value {
    Rgb average;
    int texture = -1;
    bool constant = true;
    int height = -1;
  };
  auto value = [&](std::string_view param, float def, bool float_param = false) -> Value {
    const bool as_float = is_float || float_param;
    const Param* q = p.find(param);
    if (q && q->type == ParamType::kTexture) {
      // A texture of the other type, which pbrt would refuse, is taken as it is.
      auto& table = as_float ? m_float_textures : m_spectrum_textures;
      auto& other = as_float ? m_spectrum_textures : m_float_textures;
      const NamedTexture* named = nullptr;
      if (auto it = table.find(q->strings.at(0)); it != table.end())
        named = &it->second;
      else if (auto o = other.find(q->strings.at(0)); o != other.end())
        named = &o->second;
      if (!named) pbrt_error(q->loc, fmt::format("{}: no {} texture named \"{}\"", what, as_float ? "float" : "spectrum", q->strings.at(0)));
      return {named->average, named->scene_texture, named->constant, named->height_texture};
    }
    if (as_float) return {Rgb(float_value(p, param, what).value_or(def))};
    return {spectrum_or(p, param, Rgb(def), SpectrumUse::kUnbounded, what)};
  };
  // pbrt's 2D mappings: "uv", s = su u + du, t = sv v + dv; or "spherical", "cylindrical" and
  // "planar" (v1, v2, udelta, vdelta) of the point in the space where the texture is defined,
  // kept in `point_mapping`.
  std::shared_ptr<const PointMapping> point_mapping;
  auto uv_mapping = [&](UvTransform& uv) {
    std::string mapping = p.get_string("mapping", "uv");
    if (mapping == "uv") {
      uv.scale = Vec2(float(p.get_float("uscale", 1)), float(p.get_float("vscale", 1)));
      uv.offset = Vec2(float(p.get_float("udelta", 0)), float(p.get_float("vdelta", 0)));
      return true;
    }
    auto pm = std::make_shared<PointMapping>();
    pm->to_texture = m_gs.ctm.inverse();
    if (mapping == "spherical") {
      pm->kind = PointMapping::Kind::kSpherical;
    } else if (mapping == "cylindrical") {
      pm->kind = PointMapping::Kind::kCylindrical;
    } else if (mapping == "planar") {
      pm->kind = PointMapping::Kind::kPlanar;
      pm->vs = p.get_vec3("v1").value_or(Vec3(1, 0, 0));
      pm->vt = p.get_vec3("v2").value_or(Vec3(0, 1, 0));
      pm->delta = Vec2(float(p.get_float("udelta", 0)), float(p.get_float("vdelta", 0)));
      if (!is_finite(pm->vs) || !is_finite(pm->vt) || !std::isfinite(pm->delta.x) || !std::isfinite(pm->delta.y))
        pbrt_error(d.loc, fmt::format("{}: v1, v2, udelta and vdelta must be finite", what));
    } else {
      m_diag.warn(d.loc, fmt::format("{}: the \"{}\" mapping is not supported; the texture is replaced by its average", what, mapping));
      return false;
    }
    point_mapping = pm;
    return true;
  };
  auto averaged = [&](const char* how) {
    m_diag.warn(d.loc, fmt::format("{}: this texture is not supported; it is replaced by {}", what, how));
  };
  NamedTexture out;
  // A noise texture: clamped for colours and weights, and a copy of unclamped heights for
  // displacement; its average is the clamped one's.
  auto add_noise = [&](NoiseTexture n) {
    n.clamp = true;
    out.scene_texture = int(m_scene.textures.size());
    m_scene.textures.push_back(n);
    out.average = texture_mean(m_scene.textures.back());
    n.clamp = false;
    out.height_texture = int(m_scene.textures.size());
    m_scene.textures.push_back(n);
  };
  // What a composite takes for a value: its scene texture (or heights), else a constant of its
  // average (constants, and textures that tray replaced by their averages).
  auto as_texture = [&](const Value& v, bool heights) -> Texture {
    const int i = heights && v.height >= 0 ? v.height : v.texture;
    if (i >= 0) return m_scene.textures[size_t(i)];
    return ConstantTexture{v.average};
  };
  // A texture of textures (textures/texture.h), and a copy of unclamped heights when one of
  // a and b has them; the amount of a mix is a weight, always clamped. Past
  // kMaxCompositeCost textures in one lookup, the average of what it combines instead.
  auto add_composite = [&](CompositeTexture::Op op, const Value& a, const Value& b, const std::optional<Texture>& amount, Vec3 dir = Vec3(0, 1, 0)) {
    const bool constant_weight = op != CompositeTexture::Op::kDirectionMix && (!amount || std::holds_alternative<ConstantTexture>(*amount));
    if (a.texture < 0 && b.texture < 0 && constant_weight) return;  // averages alone
    auto make = [&](bool heights) {
      auto c = make_composite(op, as_texture(a, heights), as_texture(b, heights), amount, !heights);
      if (c) c->dir = dir;
      return c;
    };
    auto c = make(false);
    if (!c) {
      m_diag.warn(d.loc, fmt::format("{}: a lookup would evaluate more than {} textures; it is replaced by its average", what, kMaxCompositeCost));
      return;
    }
    out.scene_texture = int(m_scene.textures.size());
    m_scene.textures.push_back(std::move(*c));
    out.average = texture_mean(m_scene.textures.back());
    if (a.height >= 0 || b.height >= 0)
      if (auto h = make(true)) {
        out.height_texture = int(m_scene.textures.size());
        m_scene.textures.push_back(std::move(*h));
      }
  };
  // A pattern of 0 and 1 (a checkerboard, dots) choosing between two textured values.
  auto add_choice = [&](const Value& zero, const Value& one, Texture pattern) { add_composite(CompositeTexture::Op::kMix, zero, one, pattern); };
  if (cls == "constant") {
    out.average = value("value", 1).average;
  } else if (cls == "scale") {
    // pbrt-v3 names the two tex1 and tex2, both of the texture's type.
    const bool v3 = p.find("tex1") || p.find("tex2");
    Value t = value(v3 ? "tex1" : "tex", 1), s = v3 ? value("tex2", 1) : value("scale", 1, true);
    out.average = t.average * s.average;
    out.constant = t.constant && s.constant;
    // An image or a noise scaled by a constant stays one; other products are composites.
    const Value& img = t.constant ? s : t;
    float k = (t.constant ? t : s).average.average();
    const Texture* scaled_texture = img.texture >= 0 && (t.constant || s.constant) ? &m_scene.textures[size_t(img.texture)] : nullptr;
    if (const auto* n = scaled_texture ? std::get_if<NoiseTexture>(scaled_texture) : nullptr) {
      // Noise times a constant: the same pattern with a gain.
      NoiseTexture scaled = *n;
      scaled.gain *= k;
      add_noise(scaled);
    } else if (const auto* it = scaled_texture ? std::get_if<ImageTexture>(scaled_texture) : nullptr) {
      ImageTexture scaled = *it;
      auto texels = std::make_shared<std::vector<Rgb>>(*it->texels);
      for (Rgb& v : *texels) v = v * k;
      scaled.texels = texels;
      out.scene_texture = int(m_scene.textures.size());
      m_scene.textures.push_back(scaled);
    } else if (!out.constant) {
      add_composite(CompositeTexture::Op::kScale, t, s, std::nullopt);
    }
  } else if (cls == "mix") {
    Value a = value("tex1", 0), b = value("tex2", 1), amount = value("amount", 0.5f, true);
    const float k = amount.average.average();
    out.average = a.average * (1 - k) + b.average * k;
    out.constant = a.constant && b.constant && amount.constant;
    if (!out.constant) add_composite(CompositeTexture::Op::kMix, a, b, as_texture(amount, false));
  } else if (cls == "checkerboard") {
    Value a = value("tex1", 1), b = value("tex2", 0);
    int dim = p.get_int("dimension", 2);
    if (dim != 2 && dim != 3) pbrt_error(d.loc, fmt::format("{}: dimension {}; a checkerboard has 2 or 3", what, dim));
    out.average = (a.average + b.average) * 0.5f;
    out.constant = false;
    if (dim == 3) {
      // Unit cubes of the space where the texture is defined (pbrt's 3D mapping).
      if (a.constant && b.constant) {
        out.scene_texture = int(m_scene.textures.size());
        m_scene.textures.push_back(Checkerboard3DTexture{a.average, b.average, m_gs.ctm.inverse()});
      } else {
        add_choice(a, b, Checkerboard3DTexture{Rgb(0.0f), Rgb(1.0f), m_gs.ctm.inverse()});
      }
    } else {
      UvTransform uv;
      bool mapped = uv_mapping(uv);
      if (mapped && a.constant && b.constant) {
        out.scene_texture = int(m_scene.textures.size());
        m_scene.textures.push_back(CheckerboardTexture{a.average, b.average, uv, point_mapping});
      } else if (mapped) {
        add_choice(a, b, CheckerboardTexture{Rgb(0.0f), Rgb(1.0f), uv, point_mapping});
      }
    }
  } else if (cls == "imagemap") {
    std::string file = p.get_string("filename", "");
    if (file.empty()) pbrt_error(d.loc, fmt::format("{}: \"filename\" is required", what));
    Image img = read_pbrt_image(file, p.find("filename")->loc, p.get_string("encoding", "sRGB"));
    float k = float(p.get_float("scale", 1));
    bool invert = p.get_bool("invert", false);
    auto texels = std::make_shared<std::vector<Rgb>>(size_t(img.width) * img.height);
    Rgb sum(0.0f);
    size_t above_one = 0;
    for (size_t i = 0; i < texels->size(); ++i) {
      Rgb v = Rgb(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]) * k;
      if (invert) v = Rgb(1.0f) - v;
      v = Rgb(std::max(v.r, 0.0f), std::max(v.g, 0.0f), std::max(v.b, 0.0f));
      if (is_float) v = Rgb(v.average());
      if (!v.is_finite()) pbrt_error(d.loc, fmt::format("{}: the scale makes texel values beyond the range of 32-bit floats", what));
      sum += v;
      // A bound texture gives reflectances and weights, which pbrt clamps to [0, 1] too.
      if (v.max() > 1) {
        ++above_one;
        v = Rgb(std::min(v.r, 1.0f), std::min(v.g, 1.0f), std::min(v.b, 1.0f));
      }
      (*texels)[i] = v;
    }
    if (above_one > 0)
      m_diag.warn(d.loc, fmt::format("{}: {} texels above 1 are clamped to 1 where the image gives a colour (as pbrt clamps reflectances)", what, above_one));
    out.average = texels->empty() ? Rgb(0.0f) : sum / float(texels->size());
    out.constant = false;
    const std::string wrap = p.get_string("wrap", "repeat");
    TextureWrap tw = TextureWrap::kRepeat;
    if (wrap == "clamp") {
      tw = TextureWrap::kClamp;
    } else if (wrap == "black") {
      tw = TextureWrap::kBlack;
    } else if (wrap != "repeat") {
      m_diag.warn(p.find("wrap")->loc, fmt::format("{}: wrap \"{}\" is not supported; the image repeats", what, wrap));
    }
    for (const char* q : {"filter", "maxanisotropy"}) p.find(q);  // tray filters bilinearly
    UvTransform uv;
    if (uv_mapping(uv)) {
      out.scene_texture = int(m_scene.textures.size());
      ImageTexture tex{img.width, img.height, texels, uv};
      tex.wrap = tw;
      tex.mapping = point_mapping;
      m_scene.textures.push_back(std::move(tex));
    }
  } else if (cls == "directionmix") {
    Value a = value("tex1", 0), b = value("tex2", 1);
    // dir in the space where the texture is defined, as pbrt-v4 transforms it.
    const Vec3 dir = m_gs.ctm.vector(p.get_vec3("dir").value_or(Vec3(0, 1, 0)));
    if (!is_finite(dir) || !(length(dir) > 0)) pbrt_error(d.loc, fmt::format("{}: \"dir\" must be a finite vector other than 0", what));
    out.average = (a.average + b.average) * 0.5f;
    out.constant = false;
    add_composite(CompositeTexture::Op::kDirectionMix, a, b, std::nullopt, normalize(dir));
  } else if (cls == "bilerp") {
    Value v00 = value("v00", 0), v01 = value("v01", 1), v10 = value("v10", 0), v11 = value("v11", 1);
    out.average = (v00.average + v01.average + v10.average + v11.average) * 0.25f;
    out.constant = false;
    UvTransform uv;
    const bool mapped = uv_mapping(uv);
    if (mapped && v00.constant && v01.constant && v10.constant && v11.constant) {
      out.scene_texture = int(m_scene.textures.size());
      m_scene.textures.push_back(BilerpTexture{v00.average, v10.average, v01.average, v11.average, uv, point_mapping});
      out.average = texture_mean(m_scene.textures.back());
    } else if (mapped) {
      // Between textured corners: a mix along s of each edge of constant t, then along t.
      const Texture s_of = BilerpTexture{Rgb(0.0f), Rgb(1.0f), Rgb(0.0f), Rgb(1.0f), uv, point_mapping};
      const Texture t_of = BilerpTexture{Rgb(0.0f), Rgb(0.0f), Rgb(1.0f), Rgb(1.0f), uv, point_mapping};
      auto bottom = make_composite(CompositeTexture::Op::kMix, as_texture(v00, false), as_texture(v10, false), s_of);
      auto top = make_composite(CompositeTexture::Op::kMix, as_texture(v01, false), as_texture(v11, false), s_of);
      std::optional<CompositeTexture> both;
      if (bottom && top) both = make_composite(CompositeTexture::Op::kMix, *bottom, *top, t_of);
      if (both) {
        out.scene_texture = int(m_scene.textures.size());
        m_scene.textures.push_back(std::move(*both));
        out.average = texture_mean(m_scene.textures.back());
      } else {
        m_diag.warn(d.loc, fmt::format("{}: a lookup would evaluate more than {} textures; it is replaced by its average", what, kMaxCompositeCost));
      }
    }
  } else if (cls == "dots") {
    Value in = value("inside", 1), outside = value("outside", 0);
    out.average = (in.average + outside.average) * 0.5f;
    out.constant = false;
    UvTransform uv;
    const bool mapped = uv_mapping(uv);
    if (mapped && in.constant && outside.constant) {
      out.scene_texture = int(m_scene.textures.size());
      m_scene.textures.push_back(DotsTexture{in.average, outside.average, uv, point_mapping});
      out.average = texture_mean(m_scene.textures.back());
    } else if (mapped) {
      add_choice(outside, in, DotsTexture{Rgb(1.0f), Rgb(0.0f), uv, point_mapping});
    }
  } else if (cls == "fbm" || cls == "wrinkled" || cls == "windy" || cls == "marble") {
    // Noise in the space where the texture is defined (pbrt's 3D mapping).
    NoiseTexture n;
    n.pattern = cls == "fbm" ? NoiseTexture::Pattern::kFbm
                : cls == "wrinkled" ? NoiseTexture::Pattern::kWrinkled
                : cls == "windy" ? NoiseTexture::Pattern::kWindy
                                 : NoiseTexture::Pattern::kMarble;
    n.to_texture = m_gs.ctm.inverse();
    if (cls != "windy") {
      n.octaves = p.get_int("octaves", 8);
      n.omega = float(p.get_float("roughness", 0.5));
      if (n.octaves < 1 || n.octaves > 32) pbrt_error(d.loc, fmt::format("{}: octaves must lie in 1..32", what));
      if (!(std::fabs(n.omega) <= 1)) pbrt_error(d.loc, fmt::format("{}: roughness must lie in [-1, 1]", what));
    }
    if (cls == "marble") {
      n.scale = float(p.get_float("scale", 1));
      n.variation = float(p.get_float("variation", 0.2));
      if (!std::isfinite(n.scale) || !std::isfinite(n.variation)) pbrt_error(d.loc, fmt::format("{}: scale and variation must be finite", what));
    }
    out.constant = false;
    add_noise(n);
  } else if (cls == "ptex") {
    for (const Param& q : p.params) q.used = true;
    out.average = Rgb(0.5f);
    out.constant = false;
    averaged("0.5");
  } else {
    pbrt_error(d.loc, fmt::format("unknown texture class \"{}\"", cls));
  }
  if (is_float) out.average = Rgb(out.average.average());
  auto& table = is_float ? m_float_textures : m_spectrum_textures;
  if (table.count(name)) m_diag.warn(d.loc, fmt::format("{} texture \"{}\" is defined again; the new one replaces it", type, name));
  table[name] = out;
  p.report_unused(m_diag, what);
}

}  // namespace tray
