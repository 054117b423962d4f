#include "io/scene_json.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/huge_pages.h"
#include "io/gzip.h"
#include "core/math.h"
#include "geometry/curve.h"
#include "io/image_io.h"
#include "io/lens_file.h"
#include "io/material_json.h"
#include "io/mtl_material.h"
#include "io/obj.h"
#include "io/ply.h"
#include "io/transform_json.h"
#include "io/nanovdb_io.h"
#include "io/volume_io.h"

namespace fs = std::filesystem;

namespace tray {

namespace {

// Documented limits (docs/scene-format.md), checked before anything is allocated.
constexpr long long kMaxResolution = 16384;
constexpr long long kMaxPixels = 1ll << 27;
constexpr long long kMaxSpp = 1ll << 24;
constexpr long long kMaxDepth = 1024;
// The BVH's limit, enforced while loading so that repeated meshes cannot fill the memory first.
constexpr size_t kMaxPrimitives = size_t(1) << 27;
// The pixels of every image a scene reads, in all: a small scene naming one large image many
// times would otherwise hold a copy for each.
constexpr size_t kMaxImagePixels = size_t(1) << 30;

// v scaled to unit length, or false when it has none (zero or not finite). Scaling by the largest
// component first keeps the squared length from overflowing for long vectors.
bool unit_vector(Vec3 v, Vec3& out) {
  float m = max_component(abs(v));
  if (!(m > 0) || !std::isfinite(m)) return false;
  out = normalize(v / m);
  return is_finite(out);
}

bool within_limit(Vec3 p) {
  Bounds3 b;
  b.expand(p);
  return within_coordinate_limit(b);
}

// An emitter's area must have a finite reciprocal (its sampling density) and its power, radiance
// times area, must be finite for the choice among lights.
void check_emitter(float area, Rgb Le, const JsonPath& shape, const JsonPath& emission) {
  if (!(area >= std::numeric_limits<float>::min())) shape.fail(fmt::format("the light has zero area ({})", area));
  if (!std::isfinite(area) || !std::isfinite(Le.max() * area * 2 * kPi))
    emission.key("radiance").fail("the light's power (radiance times area) is beyond the range of 32-bit floats");
}

struct Loader {
  const std::string& file;
  const std::string& file_path = file;
  Scene scene;
  std::map<std::string, uint32_t> material_ids;
  std::map<std::string, uint32_t> object_ids;
  std::map<std::string, int32_t> medium_ids;
  bool in_object = false;  // reading an object's shapes, which neither emit nor hold instances
  size_t primitives = 0;
  size_t image_pixels = 0;

  Image image(const std::string& path, bool srgb, const JsonPath& at) {
    Image img = read_image(path, srgb);
    image_pixels += size_t(img.width) * size_t(img.height);
    if (image_pixels > kMaxImagePixels) at.fail(fmt::format("the scene's images hold more than {} pixels in all (2^30)", kMaxImagePixels));
    return img;
  }

  void count_primitives(size_t n, const JsonPath& at) {
    primitives += n;
    if (primitives > kMaxPrimitives) at.fail(fmt::format("the scene has more than {} primitives (2^27, the BVH's limit)", kMaxPrimitives));
  }

  JsonPath root() const { return {&file, ""}; }

  void camera(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    std::string type = o.string("type", "pinhole");
    if (type != "pinhole" && type != "thin_lens" && type != "orthographic" && type != "spherical" && type != "realistic")
      o.at("type").fail("expected \"pinhole\", \"thin_lens\", \"orthographic\", \"spherical\" or \"realistic\"");
    CameraDesc& c = scene.camera_desc;
    const bool perspective = type == "pinhole" || type == "thin_lens", lens = type == "thin_lens" || type == "orthographic";
    const bool realistic = type == "realistic";
    // The fields of the other kinds of camera are errors that say so.
    for (const char* key : {"fov", "aperture_radius", "focus_distance", "view_size", "lens", "aperture_diameter", "aperture", "film_diagonal"}) {
      const std::string k = key;
      bool applies = k == "fov"                 ? perspective
                     : k == "view_size"         ? type == "orthographic"
                     : k == "focus_distance"    ? lens || realistic
                     : k == "aperture_radius"   ? lens
                                                : realistic;
      if (o.has(k) && !applies) o.at(k).fail(fmt::format("not used by a camera of type \"{}\"", type));
    }
    c.projection = perspective ? Projection::kPerspective
                   : type == "orthographic" ? Projection::kOrthographic
                   : realistic              ? Projection::kRealistic
                                            : Projection::kSpherical;
    if (perspective) c.fov = float(o.number("fov", 40, 1e-3, 179.9));
    if (type == "orthographic") c.view_size = float(o.number("view_size", 2, 1e-20, 1e30));
    const Json* la = o.optional("look_at");
    const Json* tr = o.optional("transform");
    float target_distance = 1;
    if (la && tr) at.fail("give either \"look_at\" or \"transform\", not both");
    if (la) {
      JsonObject l(*la, o.at("look_at"));
      Vec3 eye = l.vec3("eye"), target = l.vec3("target"), up = l.vec3("up", Vec3(0, 1, 0));
      l.finish();
      // The focus default; a distance beyond the coordinate limit is as good as infinite.
      target_distance = std::min(length(target - eye), kMaxCoordinate);
      try {
        c.camera_to_world = Transform::look_at(eye, target, up);
      } catch (const std::domain_error& e) {
        o.at("look_at").fail(e.what());
      }
    } else if (tr) {
      c.camera_to_world = read_transform(*tr, o.at("transform"));
    } else {
      at.fail("missing required field \"look_at\" (or \"transform\")");
    }
    if (!within_limit(c.camera_to_world.point(Vec3(0.0f))))
      at.fail("the camera lies beyond the coordinate limit of 1e30");
    if (lens) {
      c.lens_radius = float(o.number("aperture_radius", 0, 0, 1e30));
      c.focus_distance = float(o.number("focus_distance", target_distance, 1e-6, 1e30));
    }
    if (realistic) {
      // A lens file of pbrt's format, its stop opened to aperture_diameter (millimetres; the
      // stop's own when not given or wider), focused at focus_distance (scene units, taken as
      // metres, the lens's own unit), in front of a film of film_diagonal millimetres.
      const std::string file = resolve_path(o.string("lens"));
      const double diameter = o.number("aperture_diameter", 1e30, 1e-6, 1e30);
      const double focus = o.number("focus_distance", target_distance, 1e-6, 1e30);
      const double diagonal = o.number("film_diagonal", 35, 1e-3, 1e6);
      // An image's errors name the image, as a texture's do.
      std::optional<Aperture> aperture;
      if (o.has("aperture")) aperture = read_aperture(o.string("aperture"), [&](const std::string& f) { return resolve_path(f); });
      LensFile lf;
      try {
        lf = read_lens_file(file, diameter);
      } catch (const InputError& e) {
        o.at("lens").fail(e.what());
      }
      try {
        c.lens = std::make_shared<const LensSystem>(lf.interfaces, focus, diagonal * 0.001, std::move(aperture));
      } catch (const std::invalid_argument& e) {
        at.fail(e.what());
      }
    }
    if (o.has("medium")) scene.camera_medium = medium_id(o, "medium");
    o.finish();
  }

  // "gaussian", or {"type": "gaussian", "radius": 1.5 or [rx, ry], "sigma": 0.5}: the
  // defaults of each kind are pbrt-v4's.
  FilterDesc filter(const Json& j, const JsonPath& at) {
    FilterDesc d;
    auto kind_of = [&](const std::string& name, const JsonPath& p) {
      try {
        return parse_filter_kind(name);
      } catch (const std::invalid_argument& e) {
        p.fail(e.what());
      }
    };
    if (j.is_string()) {
      d.kind = kind_of(j.get<std::string>(), at);
      float r = default_filter_radius(d.kind);
      d.radius = Vec2(r, r);
    } else {
      JsonObject o(j, at);
      d.kind = kind_of(o.string("type"), o.at("type"));
      const std::string type = filter_name(d.kind);
      float r = default_filter_radius(d.kind);
      d.radius = Vec2(r, r);
      if (const Json* rj = o.optional("radius")) {
        JsonPath rp = o.at("radius");
        if (rj->is_array()) {
          if (rj->size() != 2) rp.fail("expected a number or 2 numbers [x, y] of pixels");
          d.radius = Vec2(float(read_number((*rj)[0], rp.index(0), 1e-3, 16)), float(read_number((*rj)[1], rp.index(1), 1e-3, 16)));
        } else {
          float v = float(read_number(*rj, rp, 1e-3, 16));
          d.radius = Vec2(v, v);
        }
      }
      for (const char* key : {"sigma", "b", "c", "tau"}) {
        const std::string k = key;
        bool applies = k == "sigma" ? d.kind == FilterKind::kGaussian : k == "tau" ? d.kind == FilterKind::kLanczos : d.kind == FilterKind::kMitchell;
        if (o.has(k) && !applies) o.at(k).fail(fmt::format("not used by a filter of type \"{}\"", type));
      }
      d.sigma = float(o.number("sigma", d.sigma, 1e-3, 16));
      d.b = float(o.number("b", d.b, -10, 10));
      d.c = float(o.number("c", d.c, -10, 10));
      d.tau = float(o.number("tau", d.tau, 1e-3, 100));
      o.finish();
    }
    try {
      PixelFilter check(d);
    } catch (const std::invalid_argument& e) {
      at.fail(e.what());
    }
    return d;
  }

  void render(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    RenderSettings& s = scene.settings;
    if (const Json* r = o.optional("resolution")) {
      JsonPath rp = o.at("resolution");
      if (!r->is_array() || r->size() != 2) rp.fail("expected 2 integers [width, height]");
      s.width = int(read_integer((*r)[0], rp.index(0), 1, kMaxResolution));
      s.height = int(read_integer((*r)[1], rp.index(1), 1, kMaxResolution));
      if ((long long)s.width * s.height > kMaxPixels) rp.fail(fmt::format("more than {} pixels", kMaxPixels));
    }
    s.spp = int(o.integer("spp", s.spp, 1, kMaxSpp));
    s.max_depth = int(o.integer("max_depth", s.max_depth, 0, kMaxDepth));
    s.seed = uint64_t(o.integer("seed", 0, 0, std::numeric_limits<long long>::max()));
    s.rr_depth = int(o.integer("rr_depth", s.rr_depth, 1, kMaxDepth));
    s.rr_probability = float(o.number("rr_probability", s.rr_probability, 0, 0.99));
    s.light_samples = int(o.integer("light_samples", s.light_samples, 1, 1024));
    std::string integrator = o.string("integrator", "path");
    if (integrator == "path") s.integrator = RenderSettings::Integrator::kPath;
    else if (integrator == "direct") s.integrator = RenderSettings::Integrator::kDirect;
    else if (integrator == "ambient_occlusion") s.integrator = RenderSettings::Integrator::kAmbientOcclusion;
    else o.at("integrator").fail("expected \"path\", \"direct\" or \"ambient_occlusion\"");
    if (o.has("ao_distance")) {
      if (s.integrator != RenderSettings::Integrator::kAmbientOcclusion)
        o.at("ao_distance").fail("used only by the \"ambient_occlusion\" integrator");
      s.ao_distance = float(o.number("ao_distance", 0, 1e-30, 1e30));
    }
    s.mis = o.boolean("mis", true);
    if (const Json* sm = o.optional("sampler")) {
      try {
        s.sampler = parse_sampler_kind(read_string(*sm, o.at("sampler")));
      } catch (const std::invalid_argument& e) {
        o.at("sampler").fail(e.what());
      }
    }
    s.clamp = float(o.number("clamp", 0, 0, 1e30));
    if (const Json* f = o.optional("filter")) s.filter = filter(*f, o.at("filter"));
    if (const Json* out = o.optional("output")) {
      s.output = read_string(*out, o.at("output"));
      try {
        image_format_for(s.output);
      } catch (const InputError&) {
        o.at("output").fail(fmt::format("\"{}\" is not an image tray writes (.exr, .png, .jpg, .hdr or .pfm)", s.output));
      }
    }
    const Json* cw = o.optional("crop_window");
    const Json* pb = o.optional("pixel_bounds");
    if (cw && pb) o.at("pixel_bounds").fail("give crop_window or pixel_bounds, not both");
    if (cw) {
      JsonPath cp = o.at("crop_window");
      if (!cw->is_array() || cw->size() != 4) cp.fail("expected 4 numbers [x0, x1, y0, y1] in [0, 1]");
      for (int k = 0; k < 4; ++k) s.crop_window[size_t(k)] = read_number((*cw)[size_t(k)], cp.index(size_t(k)), 0, 1);
      if (!(s.crop_window[0] < s.crop_window[1] && s.crop_window[2] < s.crop_window[3])) cp.fail("the window is empty (x0 < x1 and y0 < y1 are needed)");
    }
    if (pb) {
      JsonPath pp = o.at("pixel_bounds");
      if (!pb->is_array() || pb->size() != 4) pp.fail("expected 4 integers [x0, x1, y0, y1]");
      int v[4];
      for (int k = 0; k < 4; ++k) v[k] = int(read_integer((*pb)[size_t(k)], pp.index(size_t(k)), 0, kMaxResolution));
      if (!(v[0] < v[1] && v[2] < v[3])) pp.fail("the bounds are empty (x0 < x1 and y0 < y1 are needed)");
      if (v[1] > s.width || v[3] > s.height) pp.fail(fmt::format("the bounds reach past the {}x{} image", s.width, s.height));
      s.pixel_bounds = PixelBounds{v[0], v[1], v[2], v[3]};
    }
    if (const Json* ls = o.optional("light_selection")) {
      try {
        s.light_selection = parse_light_selection(read_string(*ls, o.at("light_selection")));
      } catch (const std::invalid_argument& e) {
        o.at("light_selection").fail(e.what());
      }
    }
    s.display.exposure = float(o.number("exposure", 0, -64, 64));
    if (const Json* cs = o.optional("color_space")) {
      try {
        s.display.space = parse_output_space(read_string(*cs, o.at("color_space")));
      } catch (const std::invalid_argument& e) {
        o.at("color_space").fail(e.what());
      }
    }
    if (const Json* tm = o.optional("tonemap")) {
      try {
        s.display.curve = parse_tone_curve(read_string(*tm, o.at("tonemap")));
      } catch (const std::invalid_argument& e) {
        o.at("tonemap").fail(e.what());
      }
    }
    if (const Json* a = o.optional("accel")) {
      std::string name = read_string(*a, o.at("accel"));
      try {
        s.accel = parse_accel_kind(name);
      } catch (const std::invalid_argument& e) {
        o.at("accel").fail(e.what());
      }
    }
    o.finish();
  }

  std::map<std::string, uint32_t> texture_ids;

  // A texture definition: {"type": "image", "file", "scale", "offset", "srgb"} or
  // {"type": "checkerboard", "colors": [a, b], "scale", "offset"} or {"type": "constant", "value"}.
  // An image's "srgb" defaults to srgb_default: true for colours, false for data (masks,
  // normal maps).
  uint32_t texture(const Json& j, const JsonPath& at, std::string* name_out = nullptr, bool srgb_default = true) {
    JsonObject o(j, at);
    if (name_out) *name_out = o.string("name");
    std::string type = o.string("type");
    const bool solid = type == "noise" || type == "solid_checkerboard";
    if (solid)
      for (const char* key : {"scale", "offset"})
        if (o.has(key)) o.at(key).fail("a solid texture takes a \"transform\" (of its pattern into the scene), not a (u, v) scale or offset");
    // A solid texture's pattern is placed in the scene by its transform: world to texture space
    // is the inverse.
    Transform to_texture;
    if (solid)
      if (const Json* tr = o.optional("transform")) to_texture = read_transform(*tr, o.at("transform")).inverse();
    UvTransform uv;
    if (const Json* sc = o.optional("scale")) {
      if (sc->is_number()) {
        float k = float(read_number(*sc, o.at("scale")));
        uv.scale = Vec2(k, k);
      } else {
        auto v = read_numbers(*sc, o.at("scale"), 2);
        uv.scale = Vec2(float(v[0]), float(v[1]));
      }
    }
    if (const Json* of = o.optional("offset")) {
      auto v = read_numbers(*of, o.at("offset"), 2);
      uv.offset = Vec2(float(v[0]), float(v[1]));
    }
    // "colors": [a, b], two colours in [0, 1].
    auto two_colours = [&](Rgb& a, Rgb& b) {
      if (const Json* cs = o.optional("colors")) {
        JsonPath cp = o.at("colors");
        if (!cs->is_array() || cs->size() != 2) cp.fail("expected 2 colours");
        a = read_rgb((*cs)[0], cp.index(0), 0, 1);
        b = read_rgb((*cs)[1], cp.index(1), 0, 1);
      }
    };
    Texture t;
    if (type == "image") {
      std::string path = resolve_path(o.string("file"));
      bool srgb = o.boolean("srgb", srgb_default);
      ImageTexture img = image_texture(path, srgb, uv, o.at("file"), at.path);
      const std::string wrap = o.string("wrap", "repeat");
      if (wrap == "clamp") img.wrap = TextureWrap::kClamp;
      else if (wrap == "black") img.wrap = TextureWrap::kBlack;
      else if (wrap != "repeat") o.at("wrap").fail(fmt::format("unknown wrap \"{}\" (expected \"repeat\", \"clamp\" or \"black\")", wrap));
      t = std::move(img);
    } else if (type == "checkerboard") {
      CheckerboardTexture c;
      two_colours(c.a, c.b);
      c.uv = uv;
      t = c;
    } else if (type == "bilerp") {
      BilerpTexture b;
      JsonPath cp = o.at("colors");
      const Json& cs = o.required("colors");
      if (!cs.is_array() || cs.size() != 4) cp.fail("expected 4 colours [at (0, 0), at (1, 0), at (0, 1), at (1, 1)]");
      b.v00 = read_rgb(cs[0], cp.index(0), 0, 1);
      b.v10 = read_rgb(cs[1], cp.index(1), 0, 1);
      b.v01 = read_rgb(cs[2], cp.index(2), 0, 1);
      b.v11 = read_rgb(cs[3], cp.index(3), 0, 1);
      b.uv = uv;
      t = b;
    } else if (type == "constant") {
      t = ConstantTexture{o.rgb("value", 0, 1)};
    } else if (type == "dots" || type == "solid_checkerboard") {
      // Inside and outside the dots, or the two kinds of cube.
      Rgb a(1.0f), b(0.0f);
      two_colours(a, b);
      if (type == "dots")
        t = DotsTexture{a, b, uv};
      else
        t = Checkerboard3DTexture{a, b, to_texture};
    } else if (type == "noise") {
      NoiseTexture n;
      const std::string pattern = o.string("pattern", "fbm");
      if (pattern == "fbm") n.pattern = NoiseTexture::Pattern::kFbm;
      else if (pattern == "wrinkled") n.pattern = NoiseTexture::Pattern::kWrinkled;
      else if (pattern == "windy") n.pattern = NoiseTexture::Pattern::kWindy;
      else if (pattern == "marble") n.pattern = NoiseTexture::Pattern::kMarble;
      else o.at("pattern").fail(fmt::format("unknown pattern \"{}\" (expected fbm, wrinkled, windy or marble)", pattern));
      n.to_texture = to_texture;
      n.octaves = int(o.integer("octaves", 8, 1, 32));
      n.omega = float(o.number("roughness", 0.5, 0, 1));
      n.variation = float(o.number("variation", 0.2, 0, 1e6));
      t = n;
    } else if (type == "scale" || type == "mix" || type == "direction_mix") {
      // Textures of textures: two operands, each a texture field or a constant colour.
      auto operand = [&](const Json& v, const JsonPath& p) -> Texture {
        if (v.is_object()) return scene.textures[texture_field(v, p, srgb_default)];
        return ConstantTexture{read_rgb(v, p, 0, std::numeric_limits<float>::max())};
      };
      const JsonPath tp = o.at("textures");
      const Json& ts = o.required("textures");
      if (!ts.is_array() || ts.size() != 2) tp.fail("expected 2 textures or colours");
      Texture a = operand(ts[0], tp.index(0)), b = operand(ts[1], tp.index(1));
      std::optional<Texture> amount;
      if (type == "mix") {
        const Json* am = o.optional("amount");
        if (am && am->is_object())
          amount = scene.textures[texture_field(*am, o.at("amount"), false)];
        else
          amount = ConstantTexture{Rgb(float(o.number("amount", 0.5, 0, 1)))};
      }
      const auto op = type == "scale" ? CompositeTexture::Op::kScale : type == "mix" ? CompositeTexture::Op::kMix : CompositeTexture::Op::kDirectionMix;
      auto c = make_composite(op, std::move(a), std::move(b), std::move(amount));
      if (!c) at.fail(fmt::format("a lookup of this texture would evaluate more than {} textures", kMaxCompositeCost));
      if (op == CompositeTexture::Op::kDirectionMix) {
        const Vec3 dir = o.vec3("direction", Vec3(0, 1, 0));
        if (!(length(dir) > 0)) o.at("direction").fail("expected a vector other than 0");
        c->dir = normalize(dir);
      }
      t = std::move(*c);
    } else {
      o.at("type").fail(fmt::format("unknown texture type \"{}\" (expected image, checkerboard, bilerp, constant, dots, solid_checkerboard, noise, scale, mix or direction_mix)", type));
    }
    o.finish();
    scene.textures.push_back(std::move(t));
    return uint32_t(scene.textures.size() - 1);
  }

  // An image texture of the file at `path`, named by `file_at` in errors; `where` starts the
  // warning about clamped texels.
  ImageTexture image_texture(const std::string& path, bool srgb, UvTransform uv, const JsonPath& file_at, const std::string& where) {
    Image img = image(path, srgb, file_at);
    // Textures give albedos, reflectances and weights, all within [0, 1]; HDR and EXR texels
    // outside it would make a material create or take negative energy.
    size_t clamped = 0;
    for (float& v : img.rgb)
      if (v < 0 || v > 1) {
        v = std::clamp(v, 0.0f, 1.0f);
        ++clamped;
      }
    if (clamped) warn(file_path, 0, fmt::format("{}: {} texel values of {} outside [0, 1] were clamped", where, clamped, path));
    auto texels = std::make_shared<std::vector<Rgb>>(size_t(img.width) * img.height);
    for (size_t i = 0; i < texels->size(); ++i) (*texels)[i] = Rgb(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]);
    ImageTexture it{img.width, img.height, texels, uv};
    if (!img.alpha.empty()) it.alpha = std::make_shared<const std::vector<float>>(std::move(img.alpha));
    return it;
  }

  // Whether an image texture's mean colour is that of a tangent-space normal map: blue near 1,
  // red and green near 0.5 (a height map is grey).
  static bool looks_like_normal_map(const Texture& t) {
    const auto* img = std::get_if<ImageTexture>(&t);
    if (!img || img->texels->empty()) return false;
    double r = 0, g = 0, b = 0;
    for (Rgb c : *img->texels) r += c.r, g += c.g, b += c.b;
    const double n = double(img->texels->size());
    r /= n, g /= n, b /= n;
    return b > 0.7 && std::fabs(r - 0.5) < 0.15 && std::fabs(g - 0.5) < 0.15;
  }

  // The largest value of each channel anywhere on the texture.
  static Rgb texture_max(const Texture& t) {
    auto larger = [](Rgb a, Rgb b) { return Rgb(std::max(a.r, b.r), std::max(a.g, b.g), std::max(a.b, b.b)); };
    return std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, ConstantTexture>) return x.value;
          if constexpr (std::is_same_v<T, CheckerboardTexture> || std::is_same_v<T, Checkerboard3DTexture>) return larger(x.a, x.b);
          if constexpr (std::is_same_v<T, BilerpTexture>) return larger(larger(x.v00, x.v10), larger(x.v01, x.v11));
          if constexpr (std::is_same_v<T, ImageTexture>) {
            Rgb m(0.0f);
            for (Rgb v : *x.texels) m = larger(m, v);
            return m;
          }
          if constexpr (std::is_same_v<T, DotsTexture>) return larger(x.inside, x.outside);
          if constexpr (std::is_same_v<T, NoiseTexture>) return Rgb(x.clamp ? 1.0f : noise_texture_bound(x));
          if constexpr (std::is_same_v<T, CompositeTexture>) {
            const Rgb a = texture_max(x.a->texture), b = texture_max(x.b->texture);
            Rgb m = x.op == CompositeTexture::Op::kScale ? a * b : larger(a, b);  // mixes by amounts in [0, 1]
            return x.clamp ? Rgb(std::min(m.r, 1.0f), std::min(m.g, 1.0f), std::min(m.b, 1.0f)) : m;
          }
        },
        t);
  }

  void named_texture(const Json& j, const JsonPath& at) {
    std::string name;
    uint32_t id = texture(j, at, &name);
    if (texture_ids.count(name)) at.key("name").fail(fmt::format("a texture named \"{}\" exists already", name));
    texture_ids[name] = id;
  }

  // Colour and roughness fields given as textures ({"texture": "name"} or an inline texture
  // object) become bindings; the field is replaced by a placeholder so the BRDF reader sees a
  // plain value (a roughness of 0.5, so that the model has a rough lobe). Inline images of
  // roughness are read as data unless "srgb" says otherwise.
  Json bind_textures(const Json& j, const JsonPath& at, uint8_t component, std::vector<TextureBinding>& out) {
    Json patched = j;
    if (!j.is_object()) return patched;
    const std::pair<const char*, TextureBinding::Param> params[] = {
        {"albedo", TextureBinding::kAlbedo},       {"reflectance", TextureBinding::kReflectance},
        {"specular", TextureBinding::kSpecular},   {"transmittance", TextureBinding::kTransmittance},
        {"weight", TextureBinding::kWeight},
        {"roughness", TextureBinding::kRoughness}, {"roughness_u", TextureBinding::kRoughnessX},
        {"roughness_v", TextureBinding::kRoughnessY}};
    for (auto [key, param] : params) {
      auto it = j.find(key);
      if (it == j.end() || !it->is_object()) continue;
      const bool roughness = param >= TextureBinding::kRoughness;
      out.push_back({component, param, texture_field(*it, at.key(key), !roughness)});
      // A sheet's textured colour stands aside from its check that R + T <= 1, which only
      // plain colours can be held to.
      const auto type = j.find("type");
      const bool sheet = type != j.end() && type->is_string() && *type == "diffuse_transmission";
      patched[key] = roughness ? 0.5 : sheet ? 0.0 : 1.0;
    }
    return patched;
  }

  // A texture field: {"texture": "name"} of a top-level texture, or an inline texture object.
  uint32_t texture_field(const Json& j, const JsonPath& at, bool srgb_default = true) {
    if (!j.contains("texture")) return texture(j, at, nullptr, srgb_default);
    JsonObject r(j, at);
    std::string name = r.string("texture");
    r.finish();
    auto t = texture_ids.find(name);
    if (t == texture_ids.end()) at.fail(fmt::format("no texture named \"{}\"", name));
    return t->second;
  }

  // A shape's "emission": radiance (a colour, or 1 with a texture), optionally times a texture
  // at each point's (u, v), from one side or both.
  struct Emission {
    Rgb Le;
    bool two_sided = false;
    int32_t texture = -1;
    Rgb mean{1.0f}, max{1.0f};  // of the texture
  };
  Emission emission(const Json& j, const JsonPath& at) {
    JsonObject e(j, at);
    Emission out;
    if (const Json* t = e.optional("texture")) {
      out.texture = int32_t(texture_field(*t, at.key("texture")));
      out.mean = texture_mean(scene.textures[size_t(out.texture)]);
      out.max = texture_max(scene.textures[size_t(out.texture)]);
      out.Le = e.rgb("radiance", Rgb(1.0f), 0, 1e30f);
    } else {
      out.Le = e.rgb("radiance", 0, 1e30f);
    }
    out.two_sided = e.boolean("two_sided", false);
    e.finish();
    return out;
  }

  void material(const Json& j_in, const JsonPath& at) {
    std::vector<TextureBinding> bindings;
    Json j = bind_textures(j_in, at, 0, bindings);
    // A cut-out: "opacity", a number or a texture whose alpha (or grey value) is the opacity.
    int32_t opacity_texture = -1;
    if (auto it = j.find("opacity"); it != j.end() && it->is_object()) {
      opacity_texture = int32_t(texture_field(*it, at.key("opacity"), false));
      j["opacity"] = 1.0;
    }
    // A tangent-space normal map: a texture, whose image is read as data unless told otherwise.
    int32_t normal_map = -1;
    if (auto it = j.find("normal_map"); it != j.end()) {
      normal_map = int32_t(texture_field(*it, at.key("normal_map"), false));
      j.erase("normal_map");
    }
    // A bump map: heights in scene units, bump_scale times the texture's value.
    int32_t bump_map = -1;
    if (auto it = j.find("bump_map"); it != j.end()) {
      bump_map = int32_t(texture_field(*it, at.key("bump_map"), false));
      j.erase("bump_map");
      // Noise heights go below 0: a bump map reads them unclamped (a copy of a named texture).
      if (const auto* n = std::get_if<NoiseTexture>(&scene.textures[size_t(bump_map)]); n && n->clamp) {
        NoiseTexture heights = *n;
        heights.clamp = false;
        bump_map = int32_t(scene.textures.size());
        scene.textures.push_back(heights);
      }
    }
    if (bump_map < 0 && j.contains("bump_scale")) at.key("bump_scale").fail("bump_scale needs a bump_map");
    JsonObject o(j, at);
    std::string name = o.string("name");
    if (material_ids.count(name)) o.at("name").fail(fmt::format("a material named \"{}\" exists already", name));
    std::string type = o.string("type");
    Material m;
    if (type == "mix") {
      const Json& comps = o.required("components");
      JsonPath cp = o.at("components");
      if (!comps.is_array() || comps.empty()) cp.fail("expected a non-empty array of components");
      if (comps.size() > size_t(Material::kMaxComponents)) cp.fail(fmt::format("at most {} components", Material::kMaxComponents));
      Rgb total(0.0f);
      for (size_t i = 0; i < comps.size(); ++i) {
        Json cj = bind_textures(comps[i], cp.index(i), uint8_t(i), bindings);
        JsonObject c(cj, cp.index(i));
        Rgb w = c.rgb("weight", 0, 1);
        Brdf b = read_brdf(c, c.string("type"), [&](const std::string& f) { return resolve_path(f); });
        c.finish();
        m.add(w, b);
        // A textured weight counts with its largest value, not with the placeholder 1.
        for (const TextureBinding& t : bindings)
          if (t.component == i && t.param == TextureBinding::kWeight) w = texture_max(scene.textures[t.texture]);
        total += w;
      }
      if (total.max() > 1.0f + 1e-6f) cp.fail("the weights add up to more than 1 (textured ones with their largest values; the material would create energy)");
    } else if (type == "interface") {
      // The boundary of media, which light passes through: nothing of a surface applies.
      if (normal_map >= 0 || bump_map >= 0 || opacity_texture >= 0 || !bindings.empty())
        at.fail("the interface material takes no textures, normal map, bump map or opacity");
      o.finish();
      material_ids[name] = uint32_t(scene.materials.size());
      scene.materials.push_back(Material::interface());
      return;
    } else {
      m = Material(read_brdf(o, type, [&](const std::string& f) { return resolve_path(f); }));
    }
    m.set_alpha(float(o.number("opacity", 1, 0, 1)), opacity_texture);
    m.set_normal_map(normal_map);
    if (bump_map >= 0) m.set_bump_map(bump_map, float(o.number("bump_scale", 1, -1e6, 1e6)));
    o.finish();
    try {
      for (const auto& b : bindings) m.bind(b);
    } catch (const std::length_error& e) {
      at.fail(e.what());
    }
    material_ids[name] = uint32_t(scene.materials.size());
    scene.materials.push_back(m);
  }

  ShapeGeometry geometry(JsonObject& o, const std::string& type, const Transform& t) {
    if (type == "sphere") {
      Vec3 c = o.vec3("center", Vec3(0.0f));
      float r = float(o.number("radius", 1, 0, 1e30));
      if (r <= 0) o.at("radius").fail("the radius must be positive");
      double s;
      if (!t.is_similarity(s)) o.at("transform").fail("a sphere's transform must scale all axes equally");
      if (!(float(r * s) > 0)) o.at("radius").fail("the radius is 0 after the transform");
      return Sphere{t.point(c), float(r * s), false};
    }
    if (type == "disc") {
      Vec3 c = o.vec3("center", Vec3(0.0f));
      Vec3 n = o.vec3("normal", Vec3(0, 0, 1));
      float r = float(o.number("radius", 1, 0, 1e30));
      if (r <= 0) o.at("radius").fail("the radius must be positive");
      Vec3 un, wn;
      if (!unit_vector(n, un)) o.at("normal").fail("the normal has zero length");
      double s;
      if (!t.is_similarity(s)) o.at("transform").fail("a disc's transform must scale all axes equally");
      if (!(float(r * s) > 0)) o.at("radius").fail("the radius is 0 after the transform");
      if (!unit_vector(t.normal(un), wn)) o.at("transform").fail("the transform leaves the normal no direction");
      return Disc(t.point(c), wn, float(r * s));
    }
    if (type == "quad") {
      Vec3 p = o.vec3("corner", Vec3(-1, -1, 0));
      Vec3 u = o.vec3("edge_u", Vec3(2, 0, 0));
      Vec3 v = o.vec3("edge_v", Vec3(0, 2, 0));
      Quad q(t.point(p), t.vector(u), t.vector(v));
      switch (triangle_fault(Vec3(0.0f), q.eu, q.ev)) {
        case TriangleFault::kNone: break;
        case TriangleFault::kDegenerate: o.path().fail("the quad's edges are parallel (zero area)");
        case TriangleFault::kTooLarge: o.path().fail("the quad is too large for single precision (edges beyond about 4e9)");
      }
      return q;
    }
    if (type == "triangle") {
      Triangle tri;
      const Json& vs = o.required("vertices");
      JsonPath vp = o.at("vertices");
      if (!vs.is_array() || vs.size() != 3) vp.fail("expected 3 points");
      for (int i = 0; i < 3; ++i) tri.p[i] = t.point(read_vec3(vs[i], vp.index(i)));
      if (const Json* ns = o.optional("normals")) {
        JsonPath np = o.at("normals");
        if (!ns->is_array() || ns->size() != 3) np.fail("expected 3 vectors");
        for (int i = 0; i < 3; ++i) {
          Vec3 n = read_vec3((*ns)[i], np.index(i)), un;
          if (!unit_vector(n, un)) np.index(i).fail("the normal has zero length");
          if (!unit_vector(t.normal(un), tri.n[i])) o.at("transform").fail("the transform leaves a normal no direction");
        }
        tri.has_normals = true;
      }
      if (const Json* uvs = o.optional("uvs")) {
        JsonPath up = o.at("uvs");
        if (!uvs->is_array() || uvs->size() != 3) up.fail("expected 3 pairs of numbers");
        for (int i = 0; i < 3; ++i) {
          auto v = read_numbers((*uvs)[i], up.index(i), 2);
          tri.t[i] = Vec2(float(v[0]), float(v[1]));
        }
      }
      switch (triangle_fault(tri.p[0], tri.p[1], tri.p[2])) {
        case TriangleFault::kNone: break;
        case TriangleFault::kDegenerate: vp.fail("the triangle is degenerate (zero area)");
        case TriangleFault::kTooLarge: vp.fail("the triangle is too large for single precision (edges beyond about 4e9)");
      }
      return tri;
    }
    o.at("type").fail(fmt::format("unknown shape type \"{}\" (expected sphere, disc, quad, triangle, mesh, curves or instance)", type));
  }

  // A mirroring transform turns a triangle's winding and a quad's edges around, and so their
  // front side (spheres and discs take their normals through the transform): they are turned
  // back, as mesh triangles are, without changing a point's texture coordinates.
  static void keep_front(ShapeGeometry& g) {
    if (Triangle* tri = std::get_if<Triangle>(&g)) {
      std::swap(tri->p[1], tri->p[2]);
      std::swap(tri->n[1], tri->n[2]);
      std::swap(tri->t[1], tri->t[2]);
    } else if (Quad* q = std::get_if<Quad>(&g)) {
      q->n = -q->n;
    }
  }

  static void flip(ShapeGeometry& g) {
    std::visit(
        [](auto& s) {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, Sphere>) s.flip = !s.flip;
          if constexpr (std::is_same_v<S, Disc>) s = Disc(s.c, -s.frame.n, s.r);
          if constexpr (std::is_same_v<S, Quad>) s = Quad(s.p, s.ev, s.eu);
          if constexpr (std::is_same_v<S, Triangle>) {
            std::swap(s.p[1], s.p[2]);
            std::swap(s.n[1], s.n[2]);
            std::swap(s.t[1], s.t[2]);
            for (auto& n : s.n) n = -n;
          }
        },
        g);
  }

  // {"type": "mesh", "file": "bunny.ply" | "model.obj", ...}: the file's triangles in world
  // space, with the scene's material or, for OBJ files without one, the file's own materials.
  // "curves": strands of cubic (or quadratic) Bézier or B-spline segments as tubes
  // (geometry/curve.h), one mesh for the whole shape.
  TriangleMesh curves(JsonObject& o, const JsonPath& at) {
    const std::string basis = o.string("basis", "bezier");
    if (basis != "bezier" && basis != "bspline") o.at("basis").fail(fmt::format("unknown basis \"{}\" (expected \"bezier\" or \"bspline\")", basis));
    const int degree = int(o.integer("degree", 3, 2, 3));
    float w0 = 0.01f, w1 = 0.01f;
    if (const Json* w = o.optional("width")) {
      if (w->is_array()) {
        auto v = read_numbers(*w, o.at("width"), 2);
        w0 = float(v[0]), w1 = float(v[1]);
      } else {
        w0 = w1 = float(read_number(*w, o.at("width")));
      }
      if (!(w0 > 0 && w1 > 0 && w0 <= 1e30f && w1 <= 1e30f)) o.at("width").fail("the widths must be positive (and at most 1e30)");
    }
    const Json& strands = o.required("strands");
    const JsonPath sp = o.at("strands");
    if (!strands.is_array() || strands.empty()) sp.fail("expected an array of strands, each an array of control points");
    TriangleMesh out;
    out.fibres = true;
    for (size_t i = 0; i < strands.size(); ++i) {
      const Json& pts = strands[i];
      if (!pts.is_array()) sp.index(i).fail("expected an array of control points");
      std::vector<Vec3> p;
      for (size_t k = 0; k < pts.size(); ++k) p.push_back(read_vec3(pts[k], sp.index(i).index(k)));
      if (curve_segment_count(p.size(), basis == "bspline", degree) == 0)
        sp.index(i).fail(fmt::format("{} control points do not make {} segments of degree {} ({})", p.size(), basis == "bspline" ? "B-spline" : "Bézier", degree,
                                     basis == "bspline" ? fmt::format("at least {}", degree + 1) : fmt::format("1 + {} n, n >= 1", degree)));
      CurveDesc c;
      c.bezier = cubic_bezier_points(p, basis == "bspline", degree);
      c.width0 = w0, c.width1 = w1;
      const std::vector<CurveRing> rings = curve_rings(c);
      count_primitives(curve_triangle_count(c, rings.size()), sp.index(i));  // before the memory is taken
      TriangleMesh m = tessellate_curve(c, rings);
      const uint32_t base = uint32_t(out.positions.size());
      out.positions.insert(out.positions.end(), m.positions.begin(), m.positions.end());
      out.normals.insert(out.normals.end(), m.normals.begin(), m.normals.end());
      out.uvs.insert(out.uvs.end(), m.uvs.begin(), m.uvs.end());
      for (uint32_t v : m.indices) out.indices.push_back(base + v);
    }
    primitives -= out.triangle_count();  // mesh() counts them again once they are in place
    return out;
  }

  void mesh(JsonObject& o, const JsonPath& at, bool curve_shape = false) {
    Transform t;
    if (const Json* tr = o.optional("transform")) t = read_transform(*tr, o.at("transform"));
    bool flip = o.boolean("flip_normals", false);
    Mesh m;
    std::vector<ObjMaterial> file_materials;
    if (curve_shape) {
      m.geom = curves(o, at);
    } else {
      std::string file = o.string("file");
      std::string path = resolve_path(file);
      std::string ext = fs::path(has_gzip_extension(path) ? path.substr(0, path.size() - 3) : path).extension().string();
      for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
      if (has_gzip_extension(path) && ext != ".ply") ext += " (compressed)";
      if (ext == ".ply") {
        m.geom = load_ply(path);
      } else if (ext == ".obj") {
        ObjMesh om = load_obj(path);
        m.geom = std::move(om.mesh);
        file_materials = std::move(om.materials);
      } else {
        o.at("file").fail(fmt::format("unsupported mesh format \"{}\" (expected .obj, .ply or .ply.gz)", ext));
      }
    }
    // To world space; a mirroring transform would turn the triangles inside out, so their
    // winding is reversed to keep the front side.
    Bounds3 box;
    for (Vec3& p : m.geom.positions) box.expand(p = t.point(p));
    if (!m.geom.positions.empty() && !within_coordinate_limit(box))
      at.fail("the mesh reaches beyond the coordinate limit of 1e30 after its transform");
    for (Vec3& n : m.geom.normals) {
      n = t.normal(n);
      float l = length(n);
      n = l > 0 ? n / l : n;
      if (flip) n = -n;
    }
    if (t.swaps_handedness() != flip)
      for (size_t i = 0; i + 2 < m.geom.indices.size(); i += 3) std::swap(m.geom.indices[i + 1], m.geom.indices[i + 2]);
    if (flip) m.geom.fibres = false;  // tubes turned inside out: no longer seen from outside only
    DroppedTriangles dropped = remove_degenerate_triangles(m.geom);
    if (dropped.total())
      warn(file_path, 0, fmt::format("{}: in world space, {} skipped", at.path, dropped.describe()));
    if (m.geom.triangle_count() == 0) at.fail("the mesh has no triangles");
    count_primitives(m.geom.triangle_count(), at);

    const Json* em = o.optional("emission");
    const Json* mat = o.optional("material");
    Rgb texture_peak(1.0f);       // of the emission's texture
    std::vector<Rgb> entry_peak;  // or per emitting triangle, of the MTL's map_Ke
    uint32_t mesh_index = uint32_t(scene.meshes.size());
    MeshLight light;
    light.mesh = mesh_index;
    m.media = media_of(o);
    if (mat) {
      m.material = material_id(*mat, o.at("material"));
      if (em && scene.materials[m.material].is_interface()) o.at("emission").fail("a mesh with the interface material cannot emit");
    } else if (em) {
      m.material = black_material();
    } else if (!file_materials.empty() && !m.geom.face_material.empty()) {
      // The OBJ's own materials (io/mtl_material.h), Ke (times map_Ke) as emission.
      std::vector<uint32_t> ids;
      std::vector<int32_t> ke_textures;
      for (const ObjMaterial& fm : file_materials) {
        std::optional<uint32_t> ke;
        if (!fm.map_ke.empty()) {
          if (fm.ke.is_black())
            warn(fm.mtl_file, fm.line, fmt::format("material \"{}\": map_Ke multiplies Ke, which is 0: the surface does not emit", fm.name));
          else
            ke = mtl_texture(fm, MtlMap::kEmission, !m.geom.uvs.empty(), o.at("file"));
        }
        ke_textures.push_back(ke ? int32_t(*ke) : -1);
        std::optional<uint32_t> texture, roughness;
        if (!fm.map_kd.empty()) texture = mtl_texture(fm, MtlMap::kDiffuse, !m.geom.uvs.empty(), o.at("file"));
        if (!fm.map_pr.empty()) roughness = mtl_texture(fm, MtlMap::kRoughness, !m.geom.uvs.empty(), o.at("file"));
        std::optional<uint32_t> specular;
        if (!fm.map_ks.empty()) specular = mtl_texture(fm, MtlMap::kSpecular, !m.geom.uvs.empty(), o.at("file"));
        MtlMaterial mm = mtl_material(fm, texture.has_value(), roughness.has_value(), specular.has_value());
        if (specular && mm.specular >= 0) mm.material.bind({uint8_t(mm.specular), mm.specular_param, *specular});
        if (roughness)
          for (int c : mm.rough) mm.material.bind({uint8_t(c), TextureBinding::kRoughness, *roughness});
        for (const std::string& n : mm.notes) warn(fm.mtl_file, fm.line, n);
        if (texture && mm.diffuse >= 0)
          mm.material.bind({uint8_t(mm.diffuse), TextureBinding::kAlbedo, *texture});
        if (!fm.map_d.empty() && mm.cut_out)
          if (auto mask = mtl_texture(fm, MtlMap::kMask, !m.geom.uvs.empty(), o.at("file")))
            mm.material.set_alpha(fm.dissolve > 0 ? std::min(fm.dissolve, 1.0f) : 1.0f, int32_t(*mask));
        if (!fm.norm.empty())
          if (auto normals = mtl_texture(fm, MtlMap::kNormal, !m.geom.uvs.empty(), o.at("file")))
            mm.material.set_normal_map(int32_t(*normals));
        if (!fm.bump.empty() && fm.norm.empty()) {
          // MTL's bump is a height map without a unit, which tray cannot scale; many files put
          // a tangent-space normal map there instead, which is recognised by its colour.
          if (auto bump = mtl_texture(fm, MtlMap::kBump, !m.geom.uvs.empty(), o.at("file"))) {
            if (looks_like_normal_map(scene.textures[*bump])) {
              mm.material.set_normal_map(int32_t(*bump));
              warn(fm.mtl_file, fm.line, fmt::format("material \"{}\": bump {} holds a normal map (its mean colour is near (0.5, 0.5, 1)); it is used as one", fm.name, fm.bump));
            } else {
              warn(fm.mtl_file, fm.line, fmt::format("material \"{}\": bump {} is a height map, which is not supported; the surface is smooth", fm.name, fm.bump));
            }
          }
        } else if (!fm.bump.empty()) {
          warn(fm.mtl_file, fm.line, fmt::format("material \"{}\": bump is not used, as norm gives the normals", fm.name));
        }
        ids.push_back(uint32_t(scene.materials.size()));
        scene.materials.push_back(mm.material);
      }
      uint32_t fallback = default_material();
      m.face_material.resize(m.geom.triangle_count());
      light.slot.assign(m.geom.triangle_count(), -1);
      for (size_t f = 0; f < m.geom.triangle_count(); ++f) {
        int32_t id = m.geom.face_material[f];
        bool valid = id >= 0 && size_t(id) < ids.size();
        m.face_material[f] = valid ? ids[size_t(id)] : fallback;
        if (valid && !file_materials[size_t(id)].ke.is_black()) {
          light.slot[f] = int32_t(light.triangles.size());
          light.triangles.push_back(uint32_t(f));
          light.radiance.push_back(file_materials[size_t(id)].ke);
          light.texture.push_back(ke_textures[size_t(id)]);
        }
      }
      // Emission textures: their means, and their peaks for the range check below.
      if (std::all_of(light.texture.begin(), light.texture.end(), [](int32_t t) { return t < 0; })) light.texture.clear();
      for (int32_t t : light.texture) {
        light.texture_mean.push_back(t < 0 ? Rgb(1.0f) : texture_mean(scene.textures[size_t(t)]));
        entry_peak.push_back(t < 0 ? Rgb(1.0f) : texture_max(scene.textures[size_t(t)]));
      }
    } else {
      at.fail("missing required field \"material\" (the mesh file has no materials)");
    }
    if (em) {
      const Emission e = emission(*em, o.at("emission"));
      light.two_sided = e.two_sided;
      texture_peak = e.max;
      light.slot.clear();
      light.triangles.clear();
      light.radiance.clear();
      light.texture.clear();
      light.texture_mean.clear();
      if (!(e.Le * e.max).is_black())
        for (uint32_t f = 0; f < m.geom.triangle_count(); ++f) {
          light.triangles.push_back(f);
          light.radiance.push_back(e.Le);
          if (e.texture >= 0) {
            light.texture.push_back(e.texture);
            light.texture_mean.push_back(e.mean);
          }
        }
    }
    for (size_t k = 0; k < light.triangles.size(); ++k) {
      const uint32_t* i = &m.geom.indices[3 * size_t(light.triangles[k])];
      Vec3 a = m.geom.positions[i[0]], b = m.geom.positions[i[1]], c = m.geom.positions[i[2]];
      const Rgb peak = entry_peak.empty() ? texture_peak : entry_peak[k];
      if (!std::isfinite((light.radiance[k] * peak).max() * length(cross(b - a, c - a)) * kPi))
        at.fail(fmt::format("the power of emitting triangle {} (radiance times area) is beyond the range of 32-bit floats", light.triangles[k]));
    }
    if (!light.triangles.empty()) {
      if (in_object)
        (em ? o.at("emission") : o.at("file")).fail("the shapes of an object cannot emit (instances carry no lights)");
      m.light = int32_t(scene.lights.size());
      scene.lights.push_back(std::move(light));
    }
    o.finish();
    scene.meshes.push_back(std::move(m));
  }

  // The texture of an MTL material's map_Kd, shared by the materials that name the same file;
  // none (with a warning) when the file is missing or the mesh has no texture coordinates.
  std::map<std::string, uint32_t> mtl_textures;
  // The texture of an MTL map (map_Kd, decoded from sRGB unless -colorspace linear; map_d, a
  // mask, and norm, a normal map, read as data), shared by the materials that name the same
  // file with the same options.
  enum class MtlMap { kDiffuse, kMask, kNormal, kBump, kRoughness, kEmission, kSpecular };
  std::optional<uint32_t> mtl_texture(const ObjMaterial& fm, MtlMap map, bool mesh_has_uvs, const JsonPath& at) {
    const char* key_name = map == MtlMap::kDiffuse     ? "map_Kd"
                           : map == MtlMap::kMask      ? "map_d"
                           : map == MtlMap::kNormal    ? "norm"
                           : map == MtlMap::kBump      ? "bump"
                           : map == MtlMap::kRoughness ? "map_Pr"
                           : map == MtlMap::kSpecular  ? "map_Ks"
                                                       : "map_Ke";
    const std::string& file = map == MtlMap::kDiffuse     ? fm.map_kd
                              : map == MtlMap::kMask      ? fm.map_d
                              : map == MtlMap::kNormal    ? fm.norm
                              : map == MtlMap::kBump      ? fm.bump
                              : map == MtlMap::kRoughness ? fm.map_pr
                              : map == MtlMap::kSpecular  ? fm.map_ks
                                                          : fm.map_ke;
    fs::path tex(file);
    std::string path = (tex.is_absolute() ? tex : fs::path(fm.mtl_file).parent_path() / tex).lexically_normal().string();
    auto note = [&](const std::string& why) {
      const char* fallback = map == MtlMap::kDiffuse     ? "Kd is used"
                             : map == MtlMap::kMask      ? "the surface is opaque"
                             : map == MtlMap::kRoughness ? "Pr is used"
                             : map == MtlMap::kEmission  ? "Ke is used"
                             : map == MtlMap::kSpecular  ? "Ks is used"
                                                         : "the normals are not mapped";
      warn(fm.mtl_file, fm.line, fmt::format("material \"{}\": {} {} {}; {}", fm.name, key_name, file, why, fallback));
      return std::nullopt;
    };
    if (!mesh_has_uvs) return note("needs texture coordinates, which the mesh has not");
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return note(fmt::format("({}) is not a file", path));
    const bool srgb = (map == MtlMap::kDiffuse && !fm.map_kd_linear) || map == MtlMap::kEmission || map == MtlMap::kSpecular;
    const UvTransform uv = map == MtlMap::kDiffuse     ? UvTransform{fm.map_kd_scale, fm.map_kd_offset}
                           : map == MtlMap::kMask      ? UvTransform{fm.map_d_scale, fm.map_d_offset}
                           : map == MtlMap::kNormal    ? UvTransform{fm.norm_scale, fm.norm_offset}
                           : map == MtlMap::kBump      ? UvTransform{fm.bump_scale, fm.bump_offset}
                           : map == MtlMap::kRoughness ? UvTransform{fm.map_pr_scale, fm.map_pr_offset}
                           : map == MtlMap::kSpecular  ? UvTransform{fm.map_ks_scale, fm.map_ks_offset}
                                                       : UvTransform{fm.map_ke_scale, fm.map_ke_offset};
    const std::string key = fmt::format("{} {} {} {} {} {}", path, uv.scale.x, uv.scale.y, uv.offset.x, uv.offset.y, srgb);
    if (auto it = mtl_textures.find(key); it != mtl_textures.end()) return it->second;
    scene.textures.push_back(image_texture(path, srgb, uv, at, fmt::format("{}: material \"{}\": {}", at.path, fm.name, key_name)));
    return mtl_textures[key] = uint32_t(scene.textures.size() - 1);
  }

  // {"name": "fog", "sigma_a": [..], "sigma_s": [..], "scale": 1, "g": 0, "emission": [..]}: a
  // homogeneous medium.
  void medium(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    std::string name = o.string("name");
    if (medium_ids.count(name)) o.at("name").fail(fmt::format("a medium named \"{}\" exists already", name));
    Medium m;
    const float scale = float(o.number("scale", 1, 0, 1e30));
    m.sigma_a = o.rgb("sigma_a", Rgb(0.0f), 0, 1e30f) * scale;
    m.sigma_s = o.rgb("sigma_s", Rgb(0.0f), 0, 1e30f) * scale;
    for (const Rgb* c : {&m.sigma_a, &m.sigma_s})
      if (!c->is_finite() || c->max() > 1e30f) o.at("scale").fail("the coefficients times the scale exceed 1e30");
    m.phase.g = float(o.number("g", 0, -1, 1));
    if (std::fabs(m.phase.g) >= 1) o.at("g").fail("the asymmetry g must lie strictly between -1 and 1");
    m.emission = o.rgb("emission", Rgb(0.0f), 0, 1e30f);
    if (!(m.sigma_a * m.emission).is_finite() || (m.sigma_a * m.emission).max() > 1e30f)
      o.at("emission").fail("sigma_a times the emission exceeds 1e30");
    if (const Json* g = o.optional("grid")) {
      m.grid = medium_grid(*g, o.at("grid"));
      m.prepare();
      const Rgb le_max = m.grid->le ? m.grid->le->max() : Rgb(1.0f);
      if (!m.majorant.is_finite() || m.majorant.max() > 1e30f || !((m.sigma_a * m.grid->a->max() * m.emission * le_max).max() <= 1e30f))
        o.at("grid").fail("the coefficients (or the emission) times the grid's values exceed 1e30");
    }
    o.finish();
    medium_ids[name] = int32_t(scene.media.size());
    scene.media.push_back(m);
  }

  // {"resolution": [nx, ny, nz], "density": [nx ny nz numbers], "emission_scale": [...],
  // "min": [x, y, z], "max": [x, y, z]}, or {"file": "smoke.vol", ...} for a density grid from a
  // file (whose box is the default min and max): the grid that scales a medium's coefficients
  // (and, with emission_scale, its emission) over the box from min to max.
  std::shared_ptr<const MediumGrid> medium_grid(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    auto mg = std::make_shared<MediumGrid>();
    int res[3];
    Bounds3 file_box;
    std::optional<Transform> file_to_unit;  // a NanoVDB grid's own map
    if (o.has("file")) {
      if (o.has("resolution") || o.has("density")) o.at("file").fail("give a file, or a resolution and densities, not both");
      const std::string path = resolve_path(o.string("file"));
      std::shared_ptr<VoxelGrid> g;
      std::string ext = fs::path(path).extension().string();
      for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
      if (ext == ".nvdb") {
        const std::string name = o.string("name", "density");
        std::optional<NanoVdbGrid> nv = read_nanovdb_grid(path, name);
        if (!nv) o.at("file").fail(fmt::format("{} holds no grid named \"{}\"", path, name));
        require_non_negative(*nv, path);
        file_to_unit = nanovdb_world_to_unit(*nv);
        g = std::make_shared<VoxelGrid>(std::move(nv->values));
      } else {
        g = std::make_shared<VoxelGrid>(read_mitsuba_vol(path, file_box));
      }
      res[0] = g->nx, res[1] = g->ny, res[2] = g->nz;
      mg->a = mg->s = g;
    } else {
      auto r = read_numbers(o.required("resolution"), o.at("resolution"), 3);
      size_t count = 1;
      for (int k = 0; k < 3; ++k) {
        if (r[k] != std::floor(r[k]) || r[k] < 1 || r[k] > 1 << 20)
          o.at("resolution").index(size_t(k)).fail("expected a whole number of voxels between 1 and 2^20");
        count *= size_t(r[k]);
        if (count > size_t(1) << 27) o.at("resolution").fail("more than 2^27 voxels");
        res[k] = int(r[k]);
      }
    }
    const size_t count = size_t(res[0]) * size_t(res[1]) * size_t(res[2]);
    auto grid = [&](const char* key) {
      const auto v = read_numbers(o.required(key), o.at(key), count);
      auto g = std::make_shared<VoxelGrid>(VoxelGrid::zeros(res[0], res[1], res[2], 1));
      for (size_t i = 0; i < count; ++i) {
        if (!(v[i] >= 0 && v[i] <= 1e30)) o.at(key).index(i).fail("expected a number in [0, 1e30]");
        g->data[i] = float(v[i]);
      }
      return g;
    };
    if (!mg->a) mg->a = mg->s = grid("density");
    if (o.has("emission_scale")) mg->le = grid("emission_scale");
    if (file_to_unit && !o.has("min") && !o.has("max")) {
      mg->to_unit = *file_to_unit;
      o.finish();
      return mg;
    }
    const bool boxed = !file_box.empty();
    const Vec3 lo = boxed ? o.vec3("min", file_box.lo) : o.vec3("min"), hi = boxed ? o.vec3("max", file_box.hi) : o.vec3("max");
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z) || !is_finite(hi - lo))
      o.at(o.has("max") || !boxed ? "max" : "file").fail("the box's max must exceed its min on every axis");
    mg->to_unit = Transform::scale(Vec3(1 / (hi.x - lo.x), 1 / (hi.y - lo.y), 1 / (hi.z - lo.z))) * Transform::translate(-lo);
    o.finish();
    return mg;
  }

  int32_t medium_id(JsonObject& o, const char* key) {
    const std::string name = o.string(key);
    auto it = medium_ids.find(name);
    if (it == medium_ids.end()) o.at(key).fail(fmt::format("no medium named \"{}\"", name));
    return it->second;
  }

  // A shape's "interior" and "exterior" media (vacuum when not given): the inside is the side
  // opposite the shape's normal.
  MediumInterface media_of(JsonObject& o) {
    MediumInterface mi;
    if (o.has("interior")) mi.inside = medium_id(o, "interior");
    if (o.has("exterior")) mi.outside = medium_id(o, "exterior");
    return mi;
  }

  uint32_t material_id(const Json& j, const JsonPath& at) {
    std::string name = read_string(j, at);
    auto it = material_ids.find(name);
    if (it == material_ids.end()) at.fail(fmt::format("no material named \"{}\"", name));
    return it->second;
  }

  // Paths in a scene are relative to the scene file's folder.
  std::string resolve_path(const std::string& p) const {
    fs::path q(p);
    if (q.is_absolute()) return q.string();
    return (fs::path(file_path).parent_path() / q).lexically_normal().string();
  }

  uint32_t default_material() {
    auto it = material_ids.find("\x01" "default");
    if (it != material_ids.end()) return it->second;
    uint32_t id = uint32_t(scene.materials.size());
    scene.materials.push_back(Material(Lambertian{Rgb(0.5f)}));
    material_ids["\x01" "default"] = id;
    return id;
  }

  // {"name": "tree", "shapes": [...]}: shapes and meshes kept once, in their own space, for
  // the shapes of type "instance" to place.
  void object(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    const std::string name = o.string("name");
    if (object_ids.count(name)) o.at("name").fail(fmt::format("an object named \"{}\" exists already", name));
    Object obj;
    obj.name = name;
    // The shapes are read as the scene's own, into the scene's arrays set aside for the time.
    std::swap(obj.shapes, scene.shapes);
    std::swap(obj.meshes, scene.meshes);
    in_object = true;
    each(o, "shapes", [&](const Json& sj, const JsonPath& p) { shape(sj, p); });
    in_object = false;
    std::swap(obj.shapes, scene.shapes);
    std::swap(obj.meshes, scene.meshes);
    if (obj.shapes.empty() && obj.meshes.empty()) o.at("shapes").fail("an object needs at least one shape");
    o.finish();
    object_ids[name] = uint32_t(scene.objects.size());
    scene.objects.push_back(std::move(obj));
  }

  // {"type": "instance", "object": "tree", "transform": ...}: the object placed once more.
  void instance(JsonObject& o, const JsonPath& at) {
    if (in_object) o.at("type").fail("an object cannot hold instances");
    const std::string name = o.string("object");
    auto it = object_ids.find(name);
    if (it == object_ids.end()) o.at("object").fail(fmt::format("no object named \"{}\"", name));
    Transform t;
    if (const Json* tr = o.optional("transform")) t = read_transform(*tr, o.at("transform"));
    const Instance in(it->second, t);
    if (!in.finite()) o.at("transform").fail("the transform or its inverse is beyond the range of 32-bit floats");
    if (!within_coordinate_limit(in.world_bounds(scene.objects[it->second].bounds())))
      at.fail("the instance reaches beyond the coordinate limit of 1e30 after its transform");
    o.finish();
    count_primitives(1, at);
    scene.instances.push_back(in);
  }

  void shape(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    std::string type = o.string("type");
    if (type == "mesh") return mesh(o, at);
    if (type == "curves") return mesh(o, at, true);
    if (type == "instance") return instance(o, at);
    if (in_object && o.has("emission")) o.at("emission").fail("the shapes of an object cannot emit (instances carry no lights)");
    Transform t;
    if (const Json* tr = o.optional("transform")) t = read_transform(*tr, o.at("transform"));
    Shape s{geometry(o, type, t)};
    if (t.swaps_handedness()) keep_front(s.geometry);
    if (!within_coordinate_limit(s.bounds()))
      at.fail(fmt::format("the {} reaches beyond the coordinate limit of 1e30 after its transform", type));
    if (o.boolean("flip_normals", false)) flip(s.geometry);
    const Json* em = o.optional("emission");
    const Json* mat = o.optional("material");
    if (mat) {
      s.material = material_id(*mat, o.at("material"));
    } else if (em) {
      s.material = black_material();
    } else {
      at.fail("missing required field \"material\"");
    }
    s.media = media_of(o);
    if (em && scene.materials[s.material].is_interface()) o.at("emission").fail("a shape with the interface material cannot emit");
    if (em) {
      const Emission e = emission(*em, o.at("emission"));
      if (!(e.Le * e.max).is_black()) {
        check_emitter(s.area(), e.Le * e.max, at, o.at("emission"));
        s.light = int32_t(scene.lights.size());
        AreaLight light{s.geometry, e.Le, e.two_sided, e.texture, e.mean};
        light.material = int32_t(s.material);
        scene.lights.push_back(std::move(light));
      }
    }
    o.finish();
    count_primitives(1, at);
    scene.shapes.push_back(s);
  }

  uint32_t black_material() {
    auto it = material_ids.find("\x01" "black");
    if (it != material_ids.end()) return it->second;
    uint32_t id = uint32_t(scene.materials.size());
    scene.materials.push_back(Material{});
    material_ids["\x01" "black"] = id;
    return id;
  }

  void light(const Json& j, const JsonPath& at) {
    JsonObject o(j, at);
    std::string type = o.string("type");
    auto position = [&](const char* key) {
      Vec3 p = o.vec3(key);
      if (!within_limit(p)) o.at(key).fail("the point lies beyond the coordinate limit of 1e30");
      return p;
    };
    if (type == "point") {
      Vec3 p = position("position");
      Rgb I = o.rgb("intensity", 0, 1e30f);
      scene.lights.push_back(PointLight{p, I});
    } else if (type == "spot") {
      Vec3 p = position("position");
      Vec3 target = position("target");
      Rgb I = o.rgb("intensity", 0, 1e30f);
      float cone = float(o.number("cone_angle", 30, 1e-3, 180));
      float falloff = float(o.number("falloff_start", cone, 0, 180));
      if (falloff > cone) o.at("falloff_start").fail("must not exceed cone_angle");
      Vec3 dir;
      if (!unit_vector(target - p, dir)) o.at("target").fail("the target coincides with the position");
      scene.lights.push_back(SpotLight{p, dir, I, std::cos(radians(falloff)), std::cos(radians(cone))});
    } else if (type == "directional") {
      Vec3 d = o.vec3("direction");
      if (!unit_vector(d, d)) o.at("direction").fail("the direction has zero length");
      Rgb E = o.rgb("irradiance", 0, 1e30f);
      scene.lights.push_back(DirectionalLight{d, E});
    } else if (type == "infinite") {
      const Json* file_j = o.optional("file");
      float scale = float(o.number("scale", 1, 0, 1e30));
      Transform rot;
      if (const Json* tr = o.optional("transform")) {
        rot = read_transform(*tr, o.at("transform"));
        double sc;
        if (!rot.is_similarity(sc) || std::fabs(sc - 1) > 1e-4) o.at("transform").fail("an environment's transform must be a rotation");
      }
      if (file_j) {
        if (o.has("radiance")) at.fail("give either \"radiance\" or \"file\", not both");
        std::string path = resolve_path(read_string(*file_j, o.at("file")));
        Image img = image(path, true, o.at("file"));
        std::vector<Rgb> texels(size_t(img.width) * img.height);
        float brightest = 0;
        for (size_t i = 0; i < texels.size(); ++i) {
          texels[i] = Rgb(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]);
          if (texels[i].r < 0 || texels[i].g < 0 || texels[i].b < 0) throw InputError(located(path, 0, "the environment map has negative values"));
          brightest = std::max(brightest, texels[i].max());
        }
        if (!std::isfinite(brightest * scale)) o.at("scale").fail("the scaled radiance is beyond the range of 32-bit floats");
        EnvironmentLight env;
        env.map = EnvironmentLight::make_map(img.width, img.height, std::move(texels));
        env.to_world = rot;
        env.to_local = rot.inverse();
        env.scale = scale;
        scene.lights.push_back(std::move(env));
      } else {
        Rgb L = o.rgb("radiance", 0, 1e30f);
        if (!(L * scale).is_finite()) o.at("scale").fail("the scaled radiance is beyond the range of 32-bit floats");
        scene.lights.push_back(ConstantInfiniteLight{L * scale});
      }
    } else {
      o.at("type").fail(fmt::format("unknown light type \"{}\" (expected point, spot, directional or infinite)", type));
    }
    o.finish();
  }

  template <typename F>
  void each(JsonObject& o, const std::string& key, F&& f) {
    const Json* arr = o.optional(key);
    if (!arr) return;
    JsonPath p = o.at(key);
    if (!arr->is_array()) p.fail("expected an array");
    for (size_t i = 0; i < arr->size(); ++i) f((*arr)[i], p.index(i));
  }

  void load(const Json& doc) {
    JsonObject o(doc, root());
    if (const Json* r = o.optional("render")) render(*r, o.at("render"));
    each(o, "media", [&](const Json& j, const JsonPath& p) { medium(j, p); });
    camera(o.required("camera"), o.at("camera"));
    each(o, "textures", [&](const Json& j, const JsonPath& p) { named_texture(j, p); });
    each(o, "materials", [&](const Json& j, const JsonPath& p) { material(j, p); });
    each(o, "objects", [&](const Json& j, const JsonPath& p) { object(j, p); });
    each(o, "shapes", [&](const Json& j, const JsonPath& p) { shape(j, p); });
    each(o, "lights", [&](const Json& j, const JsonPath& p) { light(j, p); });
    o.finish();
  }
};

}  // namespace

std::string read_text_file(const std::string& path, size_t max_bytes, size_t max_line) {
  // A device or a FIFO would block or never end.
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) throw InputError(located(path, 0, "not a regular file"));
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(located(path, 0, "cannot open the file"));
  f.seekg(0, std::ios::end);
  std::streamoff size = f.tellg();
  if (size < 0) throw InputError(located(path, 0, "cannot read the file"));
  if (size_t(size) > max_bytes) throw InputError(located(path, 0, fmt::format("the file is larger than {} bytes", max_bytes)));
  f.seekg(0);
  std::string text;
  // Reserved, not yet touched: the pages fill as the chunks arrive, so a long line is refused
  // after at most max_line bytes of it, not after the whole file.
  text.reserve(size_t(size));
  advise_huge_pages(text.data(), size_t(size));
  constexpr size_t kChunk = size_t(1) << 20;
  long line = 1;
  size_t line_length = 0;
  bool after_cr = false;
  while (text.size() < size_t(size)) {
    size_t begin = text.size(), n = std::min(kChunk, size_t(size) - begin);
    text.resize(begin + n);
    f.read(text.data() + begin, std::streamsize(n));
    if (!f) throw InputError(located(path, 0, "cannot read the file"));
    if (max_line == 0) continue;
    // Lines end at "\n", "\r\n" or "\r".
    for (size_t i = begin; i < text.size(); ++i) {
      char c = text[i];
      if (c == '\n' || c == '\r') {
        if (c == '\r' || !after_cr) ++line;
        after_cr = c == '\r';
        line_length = 0;
      } else {
        after_cr = false;
        if (++line_length > max_line) throw InputError(located(path, line, fmt::format("the line is longer than {} bytes", max_line)));
      }
    }
  }
  return text;
}

Scene parse_scene_json(const std::string& text, const std::string& file) {
  Json doc = parse_json(text, file);
  Loader loader{file, file, {}, {}, {}, {}, false, 0, 0, {}, {}};
  loader.load(doc);
  loader.scene.source = file;
  return std::move(loader.scene);
}

Scene load_scene_json(const std::string& path) { return parse_scene_json(read_text_file(path), path); }

}  // namespace tray
