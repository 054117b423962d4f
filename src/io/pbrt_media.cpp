// pbrt-v4's participating media: MakeNamedMedium and MediumInterface (pbrt-v4 file format,
// "Media"). Homogeneous (with pbrt's measured presets), "uniformgrid", "rgbgrid" and "nanovdb"
// media become tray's, and so does the procedural "cloud".
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "io/nanovdb_io.h"
#include "io/pbrt_builder.h"
#include "io/pbrt_spectrum.h"
#include "media/cloud.h"
#include "media/measured_media.h"

namespace tray {

int32_t PbrtBuilder::medium_slot(const std::string& name, const FileLoc& loc) {
  if (name.empty()) return -1;  // "": vacuum
  auto it = m_media.find(name);
  if (it != m_media.end()) return it->second;
  const int32_t id = int32_t(m_scene.media.size());
  m_scene.media.push_back(Medium{});
  m_media[name] = id;
  m_undefined_media[name] = loc;
  return id;
}

void PbrtBuilder::check_media_defined() const {
  if (m_undefined_media.empty()) return;
  const auto& [name, loc] = *m_undefined_media.begin();
  pbrt_error(loc, fmt::format("no medium named \"{}\" is defined (MakeNamedMedium)", name));
}

// MakeNamedMedium "name" "string type" "homogeneous" "rgb sigma_a" [...] "rgb sigma_s" [...]
// "float scale" 1 "float g" 0, with pbrt-v4's defaults (sigma_a = sigma_s = 1 per unit).
void PbrtBuilder::make_named_medium(Directive& d) {
  const std::string& name = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = fmt::format("MakeNamedMedium \"{}\"", name);
  const std::string type = p.get_string("type", "");
  if (type.empty()) pbrt_error(d.loc, fmt::format("{}: missing \"string type\"", what));
  if (m_media.count(name) && !m_undefined_media.count(name))
    m_diag.warn(d.loc, fmt::format("{}: the medium is defined again; the new definition replaces it", what));
  const int32_t slot = medium_slot(name, d.loc);
  m_undefined_media.erase(name);
  Medium m;
  if (type == "homogeneous") {
    homogeneous_medium(d, m, what);
  } else if (type == "uniformgrid" || type == "rgbgrid") {
    grid_medium(d, m, what, type == "rgbgrid");
  } else if (type == "nanovdb") {
    nanovdb_medium(d, m, what);
  } else if (type == "cloud") {
    cloud_medium(d, m, what);
  } else {
    pbrt_error(d.loc, fmt::format("{}: unknown medium type \"{}\" (expected homogeneous, uniformgrid, rgbgrid, cloud or nanovdb)", what, type));
  }
  m_scene.media[size_t(slot)] = m;
  p.report_unused(m_diag, what);
}

// "homogeneous": sigma_a, sigma_s (default 1) or the measured coefficients of a "preset" (per
// millimetre), times scale; g; Le times Lescale.
void PbrtBuilder::homogeneous_medium(Directive& d, Medium& m, const std::string& what) {
  const ParamList& p = d.params;
  std::optional<MeasuredMedium> preset;
  if (const Param* q = p.find("preset")) {
    const std::string name = p.get_string("preset", "");
    preset = measured_medium(name);
    if (!preset) m_diag.warn(q->loc, fmt::format("{}: no measured medium is named \"{}\"; sigma_a and sigma_s (default 1) are used", what, name));
  }
  const float scale = float(p.get_float("scale", 1));
  if (!(scale >= 0) || !std::isfinite(scale)) pbrt_error(d.loc, fmt::format("{}: scale must be a non-negative number", what));
  if (preset) {  // as pbrt-v4, the preset wins over sigma_a and sigma_s
    m.sigma_a = preset->sigma_a * scale;
    m.sigma_s = preset->sigma_s * scale;
    p.find("sigma_a");
    p.find("sigma_s");
  } else {
    m.sigma_a = spectrum_or(p, "sigma_a", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
    m.sigma_s = spectrum_or(p, "sigma_s", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
  }
  for (const Rgb& c : {m.sigma_a, m.sigma_s})
    if (!c.is_finite() || c.max() > 1e30f || std::min({c.r, c.g, c.b}) < 0)
      pbrt_error(d.loc, fmt::format("{}: sigma_a and sigma_s times scale must lie in [0, 1e30]", what));
  m.phase.g = float(p.get_float("g", 0));
  if (!(std::fabs(m.phase.g) < 1)) pbrt_error(d.loc, fmt::format("{}: g must lie strictly between -1 and 1", what));
  const float le_scale = float(p.get_float("Lescale", 1));
  if (!(le_scale >= 0) || !std::isfinite(le_scale)) pbrt_error(d.loc, fmt::format("{}: Lescale must be a non-negative number", what));
  m.emission = spectrum_or(p, "Le", Rgb(0.0f), SpectrumUse::kIlluminant, what) * le_scale;
  if (!m.emission.is_finite() || std::min({m.emission.r, m.emission.g, m.emission.b}) < 0 ||
      !((m.sigma_a * m.emission).max() <= 1e30f))
    pbrt_error(d.loc, fmt::format("{}: Le times Lescale must be non-negative, and times sigma_a at most 1e30", what));
}

// "uniformgrid": a density grid ("density", nx ny nz values, x fastest) that scales sigma_a and
// sigma_s, and an optional "Lescale" grid that scales Le; "rgbgrid": RGB grids of sigma_a,
// sigma_s and Le (each optional, a missing one 1; Le needs sigma_a), times "scale" and
// "Lescale". Both over the box from p0 to p1 in the medium's space (the transformation where the
// medium is defined), with pbrt-v4's defaults. A uniformgrid's "temperature" grid (with
// temperatureoffset or temperaturecutoff, and temperaturescale) emits as blackbodies instead of Le.
void PbrtBuilder::grid_medium(Directive& d, Medium& m, const std::string& what, bool rgb) {
  const ParamList& p = d.params;
  const int nx = p.get_int("nx", 1), ny = p.get_int("ny", 1), nz = p.get_int("nz", 1);
  if (nx < 1 || ny < 1 || nz < 1) pbrt_error(d.loc, fmt::format("{}: nx, ny and nz must be positive", what));
  const uint64_t count = uint64_t(nx) * uint64_t(ny) * uint64_t(nz);
  // A grid of one value per voxel (three with `channels` 3), or null when the parameter is absent.
  auto grid = [&](const char* name, int channels) -> std::shared_ptr<const VoxelGrid> {
    const Param* q = p.find_typed(name, channels == 3 ? std::initializer_list<ParamType>{ParamType::kRgb}
                                                      : std::initializer_list<ParamType>{ParamType::kFloat, ParamType::kInteger});
    if (!q) return nullptr;
    if (q->numbers.size() != count * uint64_t(channels))
      pbrt_error(q->loc, fmt::format("{}: \"{}\" has {} values; nx * ny * nz = {} voxels need {}", what, name, q->numbers.size(), count,
                                     count * uint64_t(channels)));
    auto g = std::make_shared<VoxelGrid>(VoxelGrid::zeros(nx, ny, nz, channels));
    for (size_t i = 0; i < q->numbers.size(); ++i) {
      const double v = q->numbers[i];
      if (!(v >= 0 && v <= 1e30))
        pbrt_error(q->loc, fmt::format("{}: \"{}\" value {} is {}; values must lie in [0, 1e30]", what, name, i / size_t(channels), v));
      g->data[i] = float(v);
    }
    return g;
  };
  auto mg = std::make_shared<MediumGrid>();
  const float scale = float(p.get_float("scale", 1));
  if (!(scale >= 0) || !std::isfinite(scale)) pbrt_error(d.loc, fmt::format("{}: scale must be a non-negative number", what));
  // One Lescale scales all emission; a uniformgrid's may instead be a grid of them.
  float le_scale_value = 1;
  if (const Param* ls = p.find_typed("Lescale", {ParamType::kFloat, ParamType::kInteger})) {
    if (ls->numbers.size() == 1)
      le_scale_value = float(ls->numbers[0]);
    else if (rgb)
      pbrt_error(ls->loc, fmt::format("{}: \"Lescale\" of an rgbgrid medium is one number", what));
    else
      mg->le = grid("Lescale", 1);
  }
  if (!(le_scale_value >= 0) || !std::isfinite(le_scale_value)) pbrt_error(d.loc, fmt::format("{}: Lescale must be a non-negative number", what));
  if (rgb) {
    mg->a = grid("sigma_a", 3);
    mg->s = grid("sigma_s", 3);
    mg->le = grid("Le", 3);
    if (!mg->a && !mg->s) pbrt_error(d.loc, fmt::format("{}: an rgbgrid medium needs \"rgb sigma_a\" or \"rgb sigma_s\"", what));
    if (mg->le && !mg->a) pbrt_error(d.loc, fmt::format("{}: an rgbgrid medium with \"Le\" needs \"rgb sigma_a\"", what));
    m.sigma_a = m.sigma_s = Rgb(scale);
    m.emission = mg->le ? Rgb(le_scale_value) : Rgb(0.0f);
  } else {
    mg->a = mg->s = grid("density", 1);
    if (!mg->a) pbrt_error(d.loc, fmt::format("{}: a uniformgrid medium needs \"float density\" (nx * ny * nz values)", what));
    m.sigma_a = spectrum_or(p, "sigma_a", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
    m.sigma_s = spectrum_or(p, "sigma_s", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
    if (auto temperature = grid("temperature", 1)) {
      if (p.find("Le")) pbrt_error(d.loc, fmt::format("{}: give \"Le\" or \"temperature\", not both", what));
      mg->le = blackbody_grid(*temperature, float(p.get_float("temperatureoffset", p.get_float("temperaturecutoff", 0))),
                              float(p.get_float("temperaturescale", 1)), mg->le.get());
      m.emission = Rgb(le_scale_value);
    } else {
      m.emission = spectrum_or(p, "Le", Rgb(0.0f), SpectrumUse::kIlluminant, what) * le_scale_value;
    }
  }
  const Vec3 p0 = p.get_vec3("p0").value_or(Vec3(0.0f)), p1 = p.get_vec3("p1").value_or(Vec3(1.0f));
  if (!(p1.x > p0.x && p1.y > p0.y && p1.z > p0.z) || !is_finite(p1 - p0))
    pbrt_error(d.loc, fmt::format("{}: p1 must exceed p0 on every axis", what));
  mg->to_unit = Transform::scale(Vec3(1 / (p1.x - p0.x), 1 / (p1.y - p0.y), 1 / (p1.z - p0.z))) * Transform::translate(-p0) *
                m_gs.ctm.inverse();
  finish_grid_medium(d, m, std::move(mg), what);
}

// What every grid medium checks once its grids and coefficients are set: g, the coefficients'
// range, and their products with the grids' largest values.
void PbrtBuilder::finish_grid_medium(Directive& d, Medium& m, std::shared_ptr<MediumGrid> mg, const std::string& what) {
  for (const Rgb& c : {m.sigma_a, m.sigma_s, m.emission})
    if (!c.is_finite() || c.max() > 1e30f || std::min({c.r, c.g, c.b}) < 0)
      pbrt_error(d.loc, fmt::format("{}: sigma_a, sigma_s and Le times their scales must lie in [0, 1e30]", what));
  m.phase.g = float(d.params.get_float("g", 0));
  if (!(std::fabs(m.phase.g) < 1)) pbrt_error(d.loc, fmt::format("{}: g must lie strictly between -1 and 1", what));
  m.grid = mg;
  m.prepare();
  const Rgb a_max = mg->a ? mg->a->max() : Rgb(1.0f), le_max = mg->le ? mg->le->max() : Rgb(1.0f);
  if (!m.majorant.is_finite() || m.majorant.max() > 1e30f || !((m.sigma_a * a_max * m.emission * le_max).max() <= 1e30f))
    pbrt_error(d.loc, fmt::format("{}: the coefficients (or the emission) times the grids' values exceed 1e30", what));
}

// "cloud": pbrt-v4's procedural cloud (media/cloud.h) of `density` (1), `wispiness` (1) and
// `frequency` (5) over the box p0-p1 (the unit cube), scaling sigma_a and sigma_s (1 each)
// times scale, evaluated at every point as pbrt does.
void PbrtBuilder::cloud_medium(Directive& d, Medium& m, const std::string& what) {
  const ParamList& p = d.params;
  auto cloud = std::make_shared<CloudDensity>();
  cloud->density = float(p.get_float("density", 1));
  cloud->wispiness = float(p.get_float("wispiness", 1));
  cloud->frequency = float(p.get_float("frequency", 5));
  for (float v : {cloud->density, cloud->wispiness, cloud->frequency})
    if (!(std::fabs(v) <= 1e6f)) pbrt_error(d.loc, fmt::format("{}: density, wispiness and frequency must lie in [-1e6, 1e6]", what));
  const float scale = float(p.get_float("scale", 1));
  if (!(scale >= 0) || !std::isfinite(scale)) pbrt_error(d.loc, fmt::format("{}: scale must be a non-negative number", what));
  m.sigma_a = spectrum_or(p, "sigma_a", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
  m.sigma_s = spectrum_or(p, "sigma_s", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
  const Vec3 p0 = p.get_vec3("p0").value_or(Vec3(0.0f)), p1 = p.get_vec3("p1").value_or(Vec3(1.0f));
  if (!(p1.x > p0.x && p1.y > p0.y && p1.z > p0.z) || !is_finite(p1 - p0))
    pbrt_error(d.loc, fmt::format("{}: p1 must exceed p0 on every axis", what));
  cloud->p0 = p0, cloud->p1 = p1;
  auto mg = std::make_shared<MediumGrid>();
  mg->cloud = cloud;
  mg->to_unit = Transform::scale(Vec3(1 / (p1.x - p0.x), 1 / (p1.y - p0.y), 1 / (p1.z - p0.z))) * Transform::translate(-p0) *
                m_gs.ctm.inverse();
  finish_grid_medium(d, m, std::move(mg), what);
}

// "nanovdb": the float grid "density" (or `gridname`) of a NanoVDB file scales sigma_a and
// sigma_s (default 1) times scale, over the grid's active box mapped by its index-to-world map
// into the medium's space; an optional "temperature" grid (or `temperaturename`) glows as
// blackbodies, as a uniformgrid's temperatures do, times Lescale.
void PbrtBuilder::nanovdb_medium(Directive& d, Medium& m, const std::string& what) {
  const ParamList& p = d.params;
  const std::string file = p.get_string("filename", "");
  if (file.empty()) pbrt_error(d.loc, fmt::format("{}: a nanovdb medium needs \"string filename\"", what));
  const std::string path = resolve_path(file, p.find("filename")->loc);
  const std::string density_name = p.get_string("gridname", "density"), temperature_name = p.get_string("temperaturename", "temperature");
  std::optional<NanoVdbGrid> density = read_nanovdb_grid(path, density_name);
  if (!density) pbrt_error(d.loc, fmt::format("{}: {} holds no grid named \"{}\"", what, path, density_name));
  require_non_negative(*density, path);
  auto mg = std::make_shared<MediumGrid>();
  const float scale = float(p.get_float("scale", 1));
  if (!(scale >= 0) || !std::isfinite(scale)) pbrt_error(d.loc, fmt::format("{}: scale must be a non-negative number", what));
  m.sigma_a = spectrum_or(p, "sigma_a", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
  m.sigma_s = spectrum_or(p, "sigma_s", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
  const float le_scale = float(p.get_float("Lescale", 1));
  if (!(le_scale >= 0) || !std::isfinite(le_scale)) pbrt_error(d.loc, fmt::format("{}: Lescale must be a non-negative number", what));
  const float offset = float(p.get_float("temperatureoffset", p.get_float("temperaturecutoff", 0)));
  const float temperature_scale = float(p.get_float("temperaturescale", 1));
  if (std::optional<NanoVdbGrid> temperature = read_nanovdb_grid(path, temperature_name)) {
    mg->le = blackbody_grid(nanovdb_resample(*temperature, *density), offset, temperature_scale, nullptr);
    m.emission = Rgb(le_scale);
  }
  mg->to_unit = nanovdb_world_to_unit(*density) * m_gs.ctm.inverse();
  mg->a = mg->s = std::make_shared<VoxelGrid>(std::move(density->values));
  finish_grid_medium(d, m, std::move(mg), what);
}

// The emission of a grid of temperatures, voxel by voxel: pbrt's peak-normalised blackbody at
// (T - offset) * scale kelvin where that exceeds 100 K (none below), times the voxel's Lescale
// when a grid of them is given. Interpolated as colours between voxels, where pbrt interpolates
// the temperature. Colours come from a table every 10 K up to 50,000 K, beyond that each its own.
std::shared_ptr<const VoxelGrid> PbrtBuilder::blackbody_grid(const VoxelGrid& temperature, float offset, float scale, const VoxelGrid* le_scale) {
  constexpr double kStep = 10, kTableTop = 50000;
  std::vector<Rgb> table;
  for (double t = 100; t <= kTableTop + kStep; t += kStep) table.push_back(blackbody_emission_rgb(t));
  auto colour = [&](double t) -> Rgb {
    if (!(t > 100) || !std::isfinite(t)) return Rgb(0.0f);
    if (t > kTableTop) return blackbody_emission_rgb(t);
    const double x = (t - 100) / kStep;
    const size_t i = std::min(size_t(x), table.size() - 2);
    const float f = float(x - double(i));
    return table[i] * (1 - f) + table[i + 1] * f;
  };
  auto g = std::make_shared<VoxelGrid>(VoxelGrid::zeros(temperature.nx, temperature.ny, temperature.nz, 3));
  for (size_t i = 0; i < g->voxels(); ++i) {
    Rgb c = colour((double(temperature.value(i).r) - offset) * scale);
    if (le_scale) c *= le_scale->value(i);
    g->set(i, c);
  }
  return g;
}

// MediumInterface "inside" "outside" (one name: both sides): the media of the shapes that
// follow, and the outside one is the camera's when the camera comes after it.
void PbrtBuilder::medium_interface(Directive& d) {
  m_gs.inside_medium = medium_slot(d.strings[0], d.loc);
  m_gs.outside_medium = medium_slot(d.strings.size() > 1 ? d.strings[1] : d.strings[0], d.loc);
}

}  // namespace tray
