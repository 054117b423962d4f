// LightSource and AreaLightSource. pbrt-v4 scales every light's spectrum to luminance 1 before
// its "scale" (an RGB value is taken relative to the colour space's white, so it stays as
// given; a blackbody or a sampled spectrum becomes a colour of luminance 1), and "power" /
// "illuminance" then set the total emitted power of the light (for an RGB light, of its white:
// pbrt leaves the RGB out of that normalisation, and so does tray).
//
// pbrt-v4's environment maps are square images in the equal-area octahedral parameterisation
// (Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD"): tray resamples
// them into its latitude-longitude environment light. A 2:1 image is read as pbrt-v3's
// latitude-longitude map instead (phi from +x toward +y across, theta from +z down).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "core/warp.h"
#include "io/pbrt_builder.h"

namespace tray {

namespace {

// Bilinear lookup of an image at (s, t) in [0, 1]^2, (0, 0) the top-left corner; clamped.
Rgb bilinear(const Image& img, Vec2 st) {
  float x = st.x * float(img.width) - 0.5f, y = st.y * float(img.height) - 0.5f;
  int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  float fx = x - float(x0), fy = y - float(y0);
  auto at = [&](int i, int j) {
    i = std::clamp(i, 0, img.width - 1);
    j = std::clamp(j, 0, img.height - 1);
    const float* p = &img.rgb[3 * (size_t(j) * img.width + i)];
    return Rgb(p[0], p[1], p[2]);
  };
  return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) + (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

// A light's scale: negative light has no meaning.
float light_scale(const ParamList& p, const std::string& what) {
  float scale = float(p.get_float("scale", 1));
  if (scale < 0) pbrt_error(p.find("scale")->loc, fmt::format("{}: \"scale\" must not be negative", what));
  return scale;
}

// Emission that overflows 32-bit floats (a large value times a large scale or power).
void check_emission(Rgb v, const FileLoc& loc, const std::string& what) {
  if (!v.is_finite()) pbrt_error(loc, fmt::format("{}: the emitted light is beyond the range of 32-bit floats", what));
  if (std::min({v.r, v.g, v.b}) < 0) pbrt_error(loc, fmt::format("{}: the emitted light is negative", what));
}

}  // namespace

void PbrtBuilder::light_source(Directive& d) {
  const std::string& type = d.strings[0];
  ParamList& p = d.params;
  auto at = m_gs.attributes.find("light");
  if (at != m_gs.attributes.end()) p.defaults = &at->second;
  const std::string what = fmt::format("LightSource \"{}\"", type);
  const Transform& t = m_gs.ctm;
  float scale = light_scale(p, what) * m_emission_scale;
  if (type == "point" || type == "spot") {
    Rgb I = spectrum_or(p, "I", Rgb(1.0f), SpectrumUse::kIlluminant, what);
    Vec3 from = p.get_vec3("from").value_or(Vec3(0.0f));
    float power = float(p.get_float("power", -1));
    if (type == "point") {
      if (power > 0) scale *= power / (4 * kPi);
      check_emission(I * scale, d.loc, what);
      m_scene.lights.push_back(PointLight{t.point(from), I * scale});
    } else {
      Vec3 to = p.get_vec3("to").value_or(Vec3(0, 0, 1));
      float cone = float(p.get_float("coneangle", 30)), delta = float(p.get_float("conedelta", 5));
      float cos_end = std::cos(radians(cone)), cos_start = std::cos(radians(cone - delta));
      // The falloff integrates to 2 pi ((1 - cos_start) + (cos_start - cos_end) / 2).
      if (power > 0) scale *= power / (2 * kPi * ((1 - cos_start) + (cos_start - cos_end) / 2));
      Vec3 dir = t.vector(to - from);
      if (!(length(dir) > 0)) pbrt_error(d.loc, fmt::format("{}: \"from\" and \"to\" coincide", what));
      check_emission(I * scale, d.loc, what);
      m_scene.lights.push_back(SpotLight{t.point(from), normalize(dir), I * scale, cos_start, cos_end});
    }
  } else if (type == "distant") {
    Rgb L = spectrum_or(p, "L", Rgb(1.0f), SpectrumUse::kIlluminant, what);
    Vec3 from = p.get_vec3("from").value_or(Vec3(0.0f)), to = p.get_vec3("to").value_or(Vec3(0, 0, 1));
    float illuminance = float(p.get_float("illuminance", -1));
    if (illuminance > 0) scale *= illuminance;
    Vec3 dir = t.vector(to - from);
    if (!(length(dir) > 0)) pbrt_error(d.loc, fmt::format("{}: \"from\" and \"to\" coincide", what));
    check_emission(L * scale, d.loc, what);
    m_scene.lights.push_back(DirectionalLight{normalize(dir), L * scale});
  } else if (type == "infinite") {
    std::string file = p.get_string("filename", "");
    std::optional<Rgb> L = spectrum(p, "L", SpectrumUse::kIlluminant, what);
    if (L && !file.empty()) pbrt_error(d.loc, fmt::format("{}: give either \"L\" or \"filename\", not both", what));
    if (const Param* q = p.find("portal")) m_diag.warn(q->loc, fmt::format("{}: portals are not supported and were ignored", what));
    float illuminance = float(p.get_float("illuminance", -1));
    if (file.empty()) {
      // A uniform sky of radiance L gives the illuminance pi L on any upward surface.
      if (illuminance > 0) scale *= illuminance / kPi;
      check_emission(L.value_or(Rgb(1.0f)) * scale, d.loc, what);
      m_scene.lights.push_back(ConstantInfiniteLight{L.value_or(Rgb(1.0f)) * scale});
    } else {
      Image img = read_pbrt_image(file, p.find("filename")->loc, "linear");
      bool octahedral = img.width == img.height;
      if (!octahedral && img.width != 2 * img.height)
        pbrt_error(p.find("filename")->loc, fmt::format("{}: the environment map must be square (pbrt-v4's equal-area map) "
                                                        "or 2:1 (latitude-longitude), not {}x{}", what, img.width, img.height));
      if (!octahedral) m_diag.warn(d.loc, fmt::format("{}: a 2:1 image is read as pbrt-v3's latitude-longitude map", what));
      // Resampled into tray's latitude-longitude map, direction by direction of the light's frame.
      int h = img.height, w = 2 * h;
      std::vector<Rgb> texels(size_t(w) * h);
      double upper = 0;  // illuminance from the upper (+z) hemisphere, for "illuminance"
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          Vec3 dir = EnvironmentLight::uv_to_direction(Vec2((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)));
          Vec2 st;
          if (octahedral) {
            st = sphere_to_square_equal_area(dir);
          } else {
            float phi = std::atan2(dir.y, dir.x);
            if (phi < 0) phi += 2 * kPi;
            st = Vec2(phi * kInv2Pi, safe_acos(dir.z) * kInvPi);
          }
          Rgb v = bilinear(img, st);
          texels[size_t(y) * w + x] = v;
          if (dir.z > 0) {
            float sin_t = std::sin(kPi * (float(y) + 0.5f) / float(h));
            upper += double(v.luminance()) * dir.z * sin_t;
          }
        }
      upper *= 2.0 * kPi * kPi / (double(w) * h);  // d omega = 2 pi^2 sin(theta) du dv
      if (illuminance > 0 && upper > 0) scale *= float(illuminance / upper);
      float brightest = 0, darkest = 0;
      for (const Rgb& v : texels) {
        brightest = std::max(brightest, v.max());
        darkest = std::min({darkest, v.r, v.g, v.b});
      }
      check_emission(Rgb(brightest * scale, darkest, 0), d.loc, what);
      EnvironmentLight env;
      env.map = EnvironmentLight::make_map(w, h, std::move(texels));
      env.to_world = t;
      env.to_local = t.inverse();
      env.scale = scale;
      m_scene.lights.push_back(std::move(env));
    }
  } else if (type == "goniometric" || type == "projection") {
    image_point_light(d, type == "goniometric", scale, what);
  } else {
    pbrt_error(d.loc, fmt::format("unknown light \"{}\"", type));
  }
  p.report_unused(m_diag, what);
  report_unbound_textures(what);
}

// "goniometric": a point light at the origin of the current transformation, of intensity I
// (default 1) times the grey value of the square equal-area image `filename` toward each
// direction (the light's y and z swapped, as pbrt does); "projection": the image `filename`
// projected along +z through a window `fov` degrees (default 90) across its shorter side.
// "power" sets the emitted power (for an RGB image, of its luminance).
void PbrtBuilder::image_point_light(Directive& d, bool goniometric, float scale, const std::string& what) {
  const ParamList& p = d.params;
  const Transform& t = m_gs.ctm;
  ImagePointLight l;
  l.kind = goniometric ? ImagePointLight::Kind::kGoniometric : ImagePointLight::Kind::kProjection;
  l.p = t.point(Vec3(0.0f));
  const std::string file = p.get_string("filename", "");
  if (file.empty()) pbrt_error(d.loc, fmt::format("{}: \"string filename\" is required", what));
  Image img = read_pbrt_image(file, p.find("filename")->loc, "linear");
  auto texels = std::make_shared<std::vector<Rgb>>(size_t(img.width) * size_t(img.height));
  for (size_t i = 0; i < texels->size(); ++i) {
    Rgb v(std::max(img.rgb[3 * i], 0.0f), std::max(img.rgb[3 * i + 1], 0.0f), std::max(img.rgb[3 * i + 2], 0.0f));
    (*texels)[i] = goniometric ? Rgb(v.average()) : v;  // pbrt keeps a goniometric image's mean channel
  }
  l.width = img.width, l.height = img.height;
  l.texels = texels;
  if (goniometric) {
    if (img.width != img.height)
      pbrt_error(p.find("filename")->loc, fmt::format("{}: the image must be square (an equal-area map of the sphere), not {}x{}", what,
                                                      img.width, img.height));
    l.scale = spectrum_or(p, "I", Rgb(1.0f), SpectrumUse::kIlluminant, what) * scale;
    const Transform swap_yz(Matrix4{{{{1, 0, 0, 0}, {0, 0, 1, 0}, {0, 1, 0, 0}, {0, 0, 0, 1}}}});
    l.to_light = swap_yz * t.inverse();
  } else {
    const float fov = float(p.get_float("fov", 90));
    if (!(fov > 0 && fov < 180)) pbrt_error(d.loc, fmt::format("{}: fov must lie strictly between 0 and 180 degrees", what));
    const float aspect = float(img.width) / float(img.height), tan_half = std::tan(radians(fov) / 2);
    l.window_x = aspect > 1 ? aspect * tan_half : tan_half;
    l.window_y = aspect > 1 ? tan_half : tan_half / aspect;
    l.scale = Rgb(scale);
    l.to_light = t.inverse();
  }
  const float power = float(p.get_float("power", -1));
  if (power > 0) {
    ImagePointLight unit = l;  // the image's own power, without I or scale
    unit.scale = Rgb(1.0f);
    const double k = unit.power();
    if (k > 0) l.scale = l.scale * float(double(power) / k);
  }
  check_emission(l.max_intensity(), d.loc, what);
  m_scene.lights.push_back(std::move(l));
}

void PbrtBuilder::area_light_source(Directive& d) {
  const std::string& type = d.strings[0];
  ParamList& p = d.params;
  auto at = m_gs.attributes.find("light");
  if (at != m_gs.attributes.end()) p.defaults = &at->second;
  const std::string what = fmt::format("AreaLightSource \"{}\"", type);
  if (type != "diffuse") {
    m_diag.warn(d.loc, fmt::format("{}: only \"diffuse\" area lights exist; the shapes that follow do not emit", what));
    m_gs.area_light.reset();
    return;
  }
  PbrtAreaLight a;
  a.loc = d.loc;
  a.L = spectrum_or(p, "L", Rgb(1.0f), SpectrumUse::kIlluminant, what);
  std::string file = p.get_string("filename", "");
  if (!file.empty()) {
    // An emission image: its RGB (negative values as 0) is the radiance at each (u, v), as
    // an imagemap texture maps it; "power" then counts with its mean luminance, as in pbrt.
    if (p.find("L")) pbrt_error(p.find("L")->loc, fmt::format("{}: give either \"L\" or \"filename\", not both", what));
    const Image img = read_pbrt_image(file, p.find("filename")->loc, "sRGB");
    auto texels = std::make_shared<std::vector<Rgb>>(size_t(img.width) * size_t(img.height));
    for (size_t i = 0; i < texels->size(); ++i)
      (*texels)[i] = Rgb(std::max(img.rgb[3 * i], 0.0f), std::max(img.rgb[3 * i + 1], 0.0f), std::max(img.rgb[3 * i + 2], 0.0f));
    ImageTexture tex{img.width, img.height, texels, UvTransform{}};
    a.texture_mean = texture_mean(tex);
    a.texture_max = Rgb(0.0f);
    for (const Rgb& c : *texels) a.texture_max = Rgb(std::max(a.texture_max.r, c.r), std::max(a.texture_max.g, c.g), std::max(a.texture_max.b, c.b));
    a.texture = int32_t(m_scene.textures.size());
    m_scene.textures.push_back(std::move(tex));
  }
  a.L = a.L * (light_scale(p, what) * m_emission_scale);
  check_emission(a.L * a.texture_max, d.loc, what);
  a.two_sided = p.get_bool("twosided", false);
  a.power = float(p.get_float("power", -1));
  p.report_unused(m_diag, what);
  report_unbound_textures(what);
  m_gs.area_light = a;
}

}  // namespace tray
