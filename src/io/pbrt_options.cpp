// Camera, Film, Sampler, Integrator, PixelFilter and Accelerator: the rendering options of a
// pbrt scene as tray's camera and render settings.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/math.h"
#include "io/image_io.h"
#include "io/lens_file.h"
#include "io/pbrt_builder.h"
#include "io/pbrt_spectrum.h"
#include "io/tonemap.h"

namespace tray {

namespace {

// The limits of tray's JSON scenes (docs/scene-format.md).
constexpr int kMaxResolution = 16384;
constexpr long long kMaxPixels = 1ll << 27;
constexpr int kMaxSpp = 1 << 24;
constexpr int kMaxDepth = 1024;

std::string what_of(const Directive& d) { return fmt::format("{} \"{}\"", d.name, d.strings[0]); }

}  // namespace

void PbrtBuilder::camera(Directive& d) {
  const std::string& type = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = what_of(d);
  CameraOptions& c = m_camera;
  c = CameraOptions{};
  c.loc = d.loc;
  c.type = type;
  c.camera_to_world = m_gs.ctm.inverse();
  c.medium = m_gs.outside_medium;
  m_coordinate_systems["camera"] = c.camera_to_world;
  if (m_gs.ctm.matrix().m != m_gs.ctm_end.matrix().m)
    m_diag.warn(d.loc, "the camera moves during the exposure; motion blur is not supported, the start position is used");
  c.shutter_open = float(p.get_float("shutteropen", 0));
  c.shutter_close = float(p.get_float("shutterclose", 1));
  // The exposure scales every light: a reversed interval would make them negative. pbrt swaps it.
  if (c.shutter_close < c.shutter_open) {
    const Param* q = p.find("shutterclose");
    m_diag.warn(q ? q->loc : p.find("shutteropen")->loc, fmt::format("{}: shutterclose {} is before shutteropen {}; they are swapped", what, c.shutter_close, c.shutter_open));
    std::swap(c.shutter_open, c.shutter_close);
  }
  if (type == "perspective" || type == "orthographic") {
    if (type == "perspective") {
      c.fov = float(p.get_float("fov", 90));
      if (!(c.fov > 0 && c.fov < 180)) pbrt_error(p.find("fov")->loc, fmt::format("fov must be between 0 and 180 degrees, not {}", c.fov));
    }
    c.lens_radius = float(p.get_float("lensradius", 0));
    c.focal_distance = float(p.get_float("focaldistance", 1e6));
    if (c.lens_radius < 0) pbrt_error(p.find("lensradius")->loc, "lensradius must not be negative");
    if (!(c.focal_distance > 0)) pbrt_error(p.find("focaldistance")->loc, "focaldistance must be positive");
    auto sw = p.get_floats("screenwindow");
    if (!sw.empty()) {
      if (sw.size() != 4) pbrt_error(p.find("screenwindow")->loc, "screenwindow takes 4 numbers");
      c.screen_window = std::array<float, 4>{float(sw[0]), float(sw[1]), float(sw[2]), float(sw[3])};
    }
    if (const Param* f = p.find("frameaspectratio"))
      m_diag.warn(f->loc, fmt::format("{}: frameaspectratio is not supported; the image's own aspect ratio is used", what));
  } else if (type == "spherical") {
    std::string m = p.get_string("mapping", "equalarea");
    if (m != "equalarea" && m != "equirectangular")
      pbrt_error(p.find("mapping")->loc, fmt::format("{}: unknown mapping \"{}\" (expected equalarea or equirectangular)", what, m));
    c.mapping = m == "equalarea" ? SphericalMapping::kEqualArea : SphericalMapping::kEquirectangular;
    // pbrt reads these for every camera; a spherical one has no lens and no window.
    for (const char* unused : {"lensradius", "focaldistance", "screenwindow", "frameaspectratio"}) p.find(unused);
  } else if (type == "realistic") {
    const Param* file = p.find("lensfile");
    if (!file || p.get_string("lensfile", "").empty()) pbrt_error(d.loc, what + ": no \"lensfile\" describes the lens");
    const double diameter = p.get_float("aperturediameter", 1.0);
    if (!(diameter > 0)) pbrt_error(p.find("aperturediameter")->loc, fmt::format("{}: aperturediameter must be positive, not {}", what, diameter));
    c.lens_focus = p.get_float("focusdistance", 10.0);
    if (!(c.lens_focus > 0)) pbrt_error(p.find("focusdistance")->loc, fmt::format("{}: focusdistance must be positive, not {}", what, c.lens_focus));
    LensFile lens;
    try {
      lens = read_lens_file(resolve_path(p.get_string("lensfile", ""), file->loc), diameter);
    } catch (const InputError& e) {
      // The lens file's own place, after the scene's: "scene.pbrt:3:8: error: ...: lens.dat:5: what".
      pbrt_error(file->loc, fmt::format("{}: {}", what, e.what()));
    }
    if (lens.stop_clamped)
      m_diag.warn(p.find("aperturediameter")->loc, fmt::format("{}: aperturediameter {} mm is wider than the lens's stop; its {} mm are used", what, diameter, lens.stop_diameter));
    c.lens = lens.interfaces;
    // A built-in shape's name, or an image file (pbrt-v4 looks for the names first).
    if (const Param* a = p.find("aperture")) {
      const std::string name = p.get_string("aperture", "");
      try {
        c.aperture = read_aperture(name, [&](const std::string& f) { return resolve_path(f, a->loc); });
      } catch (const InputError& e) {
        pbrt_error(a->loc, fmt::format("{}: aperture: {}", what, e.what()));
      }
    }
  } else {
    pbrt_error(d.loc, fmt::format("unknown camera \"{}\" (expected perspective, orthographic, realistic or spherical)", type));
  }
  double s;
  if (!c.camera_to_world.is_similarity(s, 1e-4))
    m_diag.warn(d.loc, "the camera transform is not a similarity (it shears or scales unevenly); tray keeps only its axes' directions");
  p.report_unused(m_diag, what);
}

void PbrtBuilder::finish_camera() {
  CameraDesc& cd = m_scene.camera_desc;
  const CameraOptions& c = m_camera;
  const RenderSettings& s = m_scene.settings;
  float aspect = float(s.width) / float(s.height);
  // The default screen window spans [-1, 1] on the shorter image side.
  float half_short = 1;
  if (c.screen_window) {
    const auto& w = *c.screen_window;
    float cx = 0.5f * (w[0] + w[1]), cy = 0.5f * (w[2] + w[3]);
    float hx = 0.5f * (w[1] - w[0]), hy = 0.5f * (w[3] - w[2]);
    half_short = aspect >= 1 ? hy : hx;
    bool centred = std::fabs(cx) <= 1e-6f * hx && std::fabs(cy) <= 1e-6f * hy;
    bool proportional = std::fabs(hx / hy - aspect) <= 1e-4f * aspect;
    if (!(half_short > 0)) pbrt_error(c.loc, "the screenwindow is empty");
    if (!centred || !proportional)
      m_diag.warn(c.loc, "screenwindow: only a window centred on the view with the image's aspect ratio is supported; "
                         "its size on the shorter side is used");
  }
  // Lengths in camera space (the lens, the focus, an orthographic window) are scaled by the
  // camera transform, whose axes tray keeps as unit vectors.
  double scale = 1;
  c.camera_to_world.is_similarity(scale, 1e-4);
  if (!(scale > 0) || !std::isfinite(scale)) scale = 1;
  cd.camera_to_world = c.camera_to_world;
  cd.lens_radius = float(c.lens_radius * scale);
  cd.focus_distance = float(c.focal_distance * scale);
  if (c.type == "realistic") {
    cd.projection = Projection::kRealistic;
    try {
      cd.lens = std::make_shared<const LensSystem>(c.lens, c.lens_focus, m_film_diagonal * 0.001, c.aperture);
      cd.lens_scale = float(scale);
    } catch (const std::invalid_argument& e) {
      pbrt_error(c.loc, fmt::format("Camera \"realistic\": {}", e.what()));
    }
    return;
  }
  if (c.type == "spherical") {
    cd.projection = Projection::kSpherical;
    cd.mapping = c.mapping;
    return;
  }
  if (c.type == "orthographic") {
    cd.projection = Projection::kOrthographic;
    cd.view_size = float(2 * half_short * scale);
    return;
  }
  cd.fov = c.fov;
  // A smaller screen window magnifies: the field of view shrinks accordingly.
  if (half_short != 1) cd.fov = 2.0f * degrees(std::atan(std::tan(radians(c.fov) * 0.5f) * half_short));
}

void PbrtBuilder::film(Directive& d) {
  const std::string& type = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = what_of(d);
  if (type != "rgb" && type != "gbuffer" && type != "spectral")
    pbrt_error(d.loc, fmt::format("unknown film \"{}\" (expected rgb, gbuffer or spectral)", type));
  if (type != "rgb") m_diag.warn(d.loc, fmt::format("{}: tray writes an RGB image only", what));
  int w = p.get_int("xresolution", 1280), h = p.get_int("yresolution", 720);
  if (w < 1 || h < 1 || w > kMaxResolution || h > kMaxResolution || (long long)w * h > kMaxPixels)
    pbrt_error(d.loc, fmt::format("the resolution {}x{} is out of range (1..{} a side, at most 2^27 pixels)", w, h, kMaxResolution));
  m_scene.settings.width = w;
  m_scene.settings.height = h;
  // The image goes where the film says unless the command line says otherwise (relative to the
  // current folder, as pbrt writes it); the film's precision does not matter.
  if (const Param* f = p.find("filename")) {
    const std::string name = p.get_string("filename", "");
    try {
      image_format_for(name);
      m_scene.settings.output = name;
    } catch (const InputError&) {
      m_diag.warn(f->loc, fmt::format("{}: tray does not write images like \"{}\" (.exr, .png, .jpg, .hdr or .pfm); "
                                      "without -o the image is the scene's name with .exr",
                                      what, name));
    }
  }
  p.find("savefp16");
  m_film_diagonal = p.get_float("diagonal", 35);  // used by the realistic camera only
  if (!(m_film_diagonal > 0) || !std::isfinite(m_film_diagonal)) pbrt_error(p.find("diagonal")->loc, fmt::format("{}: diagonal must be positive, not {}", what, m_film_diagonal));
  m_iso = float(p.get_float("iso", 100));
  if (m_iso <= 0) pbrt_error(p.find("iso")->loc, "iso must be positive");
  // The crop: [x0 x1 y0 y1] in fractions (clamped to [0, 1], each pair in either order) or in
  // pixels, as pbrt-v4 reads them; pixel bounds win over a crop window.
  const Param* crop = p.find("cropwindow");
  const Param* bounds = p.find("pixelbounds");
  if (crop) {
    std::vector<double> c = p.get_floats("cropwindow");
    if (c.size() != 4) pbrt_error(crop->loc, fmt::format("cropwindow: expected 4 values [x0 x1 y0 y1], not {}", c.size()));
    for (double& v : c) v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : -1;
    if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[3] < 0) pbrt_error(crop->loc, "cropwindow: the values must be finite");
    m_scene.settings.crop_window = {std::min(c[0], c[1]), std::max(c[0], c[1]), std::min(c[2], c[3]), std::max(c[2], c[3])};
  }
  if (bounds) {
    std::vector<int> b = p.get_ints("pixelbounds");
    if (b.size() != 4) pbrt_error(bounds->loc, fmt::format("pixelbounds: expected 4 integers [x0 x1 y0 y1], not {}", b.size()));
    if (crop) m_diag.warn(crop->loc, fmt::format("{}: both cropwindow and pixelbounds are given; pixelbounds is used", what));
    m_scene.settings.pixel_bounds = PixelBounds{std::min(b[0], b[1]), std::max(b[0], b[1]), std::min(b[2], b[3]), std::max(b[2], b[3])};
  }
  if (crop || bounds) {
    try {
      render_bounds(m_scene.settings);
    } catch (const InputError& e) {
      pbrt_error((bounds ? bounds : crop)->loc, e.what());
    }
  }
  if (p.get_float("whitebalance", 0) != 0)
    m_diag.warn(p.find("whitebalance")->loc, fmt::format("{}: white balancing is not supported", what));
  std::string sensor = p.get_string("sensor", "cie1931");
  if (sensor != "cie1931") m_diag.warn(p.find("sensor")->loc, fmt::format("{}: sensor \"{}\" is not supported; tray renders CIE 1931 colours", what, sensor));
  // The linear outputs' colour space (io/tonemap.h), as pbrt writes its images in the film's.
  const std::string space = p.get_string("colorspace", "srgb");
  if (!rgb_color_space(space)) pbrt_error(p.find("colorspace")->loc, fmt::format("{}: unknown colour space \"{}\" (pbrt-v4 has srgb, rec2020, dci-p3 and aces2065-1)", what, space));
  m_scene.settings.display.space = parse_output_space(space);
  if (std::isfinite(p.get_float("maxcomponentvalue", INFINITY)))
    m_diag.warn(p.find("maxcomponentvalue")->loc, fmt::format("{}: maxcomponentvalue (clamping samples) is not supported", what));
  p.report_unused(m_diag, what);
}

void PbrtBuilder::sampler(Directive& d) {
  const std::string& type = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = what_of(d);
  long long spp;
  SamplerKind kind = SamplerKind::kSobol;
  if (type == "stratified") {
    int x = p.get_int("xsamples", 4), y = p.get_int("ysamples", 4);
    if (x < 1 || y < 1) pbrt_error(d.loc, "xsamples and ysamples must be positive");
    spp = (long long)x * y;  // each may be up to 2^31 - 1
    kind = SamplerKind::kStratified;
    if (!p.get_bool("jitter", true)) m_diag.warn(p.find("jitter")->loc, fmt::format("{}: tray always jitters within the strata", what));
  } else if (type == "independent" || type == "halton" || type == "sobol" || type == "zsobol" || type == "paddedsobol" ||
             type == "pmj02bn") {
    spp = p.get_int("pixelsamples", 16);
    if (type == "independent") kind = SamplerKind::kIndependent;
    // The scrambling of the low-discrepancy samplers changes the noise only.
    p.find("randomize");
  } else {
    pbrt_error(d.loc, fmt::format("unknown sampler \"{}\"", type));
  }
  if (spp < 1 || spp > kMaxSpp) pbrt_error(d.loc, fmt::format("{} samples per pixel is out of range (1..2^24)", spp));
  if (type == "halton" || type == "sobol" || type == "zsobol" || type == "pmj02bn")
    m_diag.warn(d.loc, fmt::format("{}: tray uses its padded Sobol sampler instead; the image has the same expected value, "
                                   "its noise differs", what));
  m_scene.settings.sampler = kind;
  m_scene.settings.spp = int(spp);
  if (const Param* s = p.find_typed("seed", {ParamType::kInteger})) m_scene.settings.seed = uint64_t(int64_t(s->numbers.at(0)));
  p.report_unused(m_diag, what);
}

void PbrtBuilder::integrator(Directive& d) {
  const std::string& type = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = what_of(d);
  int max_depth = p.get_int("maxdepth", 5);
  if (max_depth < 0 || max_depth > kMaxDepth) pbrt_error(p.find("maxdepth")->loc, fmt::format("maxdepth must be in 0..{}", kMaxDepth));
  m_scene.settings.max_depth = max_depth;
  // Light selection changes the noise, not the expected image.
  const std::string sampler = p.get_string("lightsampler", "bvh");
  if (sampler == "bvh" || sampler == "exhaustive") {
    m_scene.settings.light_selection = LightSelection::kBvh;
    if (sampler == "exhaustive")
      m_diag.warn(p.find("lightsampler")->loc, fmt::format("{}: lightsampler \"exhaustive\" is rendered with tray's \"bvh\"", what));
  } else if (sampler == "power") {
    m_scene.settings.light_selection = LightSelection::kPower;
  } else if (sampler == "uniform") {
    m_scene.settings.light_selection = LightSelection::kUniform;
  } else {
    m_diag.warn(p.find("lightsampler")->loc, fmt::format("{}: unknown lightsampler \"{}\"; tray uses \"bvh\"", what, sampler));
  }
  if (type == "path" || type == "volpath") {
    if (p.get_bool("regularize", false))
      m_diag.warn(p.find("regularize")->loc, fmt::format("{}: path regularization is not supported", what));
  } else if (type == "ambientocclusion") {
    m_scene.settings.integrator = RenderSettings::Integrator::kAmbientOcclusion;
    const double distance = p.get_float("maxdistance", kInfinity);
    if (!(distance > 0)) pbrt_error(p.find("maxdistance")->loc, fmt::format("{}: maxdistance must be positive, not {}", what, distance));
    m_scene.settings.ao_distance = float(std::min(distance, 1e30));
    // Uniform directions ("cossample" false) change the noise, not the image: tray always
    // draws them by the cosine.
    p.get_bool("cossample", true);
  } else {
    m_diag.warn(d.loc, fmt::format("{} is not supported; tray renders it with its path tracer", what));
    for (const Param& q : p.params) q.used = true;
  }
  p.report_unused(m_diag, what);
}

void PbrtBuilder::pixel_filter(Directive& d) {
  const std::string& type = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = what_of(d);
  FilterDesc f;
  if (type == "box") f.kind = FilterKind::kBox;
  else if (type == "triangle") f.kind = FilterKind::kTriangle;
  else if (type == "gaussian") f.kind = FilterKind::kGaussian;
  else if (type == "mitchell") f.kind = FilterKind::kMitchell;
  else if (type == "sinc") f.kind = FilterKind::kLanczos;  // pbrt-v4's LanczosSincFilter
  else pbrt_error(d.loc, fmt::format("unknown filter \"{}\" (expected box, gaussian, mitchell, sinc or triangle)", type));
  const double r = default_filter_radius(f.kind);
  auto number = [&](const char* name, double def, double lo, double hi) {
    double v = p.get_float(name, def);
    if (!(v >= lo && v <= hi)) pbrt_error(p.find(name)->loc, fmt::format("{}: \"{}\" {} is out of range [{}, {}]", what, name, v, lo, hi));
    return float(v);
  };
  f.radius = Vec2(number("xradius", r, 1e-3, 16), number("yradius", r, 1e-3, 16));
  if (f.kind == FilterKind::kGaussian) f.sigma = number("sigma", 0.5, 1e-3, 16);
  if (f.kind == FilterKind::kMitchell) {
    f.b = number("B", 1.0 / 3, -10, 10);
    f.c = number("C", 1.0 / 3, -10, 10);
  }
  if (f.kind == FilterKind::kLanczos) f.tau = number("tau", 3, 1e-3, 100);
  try {
    PixelFilter check(f);
  } catch (const std::invalid_argument& e) {
    pbrt_error(d.loc, fmt::format("{}: {}", what, e.what()));
  }
  m_scene.settings.filter = f;
  p.report_unused(m_diag, what);
}

void PbrtBuilder::accelerator(Directive& d) {
  // The choice of acceleration structure does not change the image.
  for (const Param& q : d.params.params) q.used = true;
}

}  // namespace tray
