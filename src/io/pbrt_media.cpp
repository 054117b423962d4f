// pbrt-v4's participating media: MakeNamedMedium and MediumInterface (pbrt-v4 file format,
// "Media"). Homogeneous media become tray's; the grid, cloud and NanoVDB media are vacuum.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "io/pbrt_builder.h"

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
    if (const Param* q = p.find("preset"))
      m_diag.warn(q->loc, fmt::format("{}: measured presets are not supported; sigma_a and sigma_s (default 1) are used", what));
    const float scale = float(p.get_float("scale", 1));
    if (!(scale >= 0) || !std::isfinite(scale)) pbrt_error(d.loc, fmt::format("{}: scale must be a non-negative number", what));
    m.sigma_a = spectrum_or(p, "sigma_a", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
    m.sigma_s = spectrum_or(p, "sigma_s", Rgb(1.0f), SpectrumUse::kUnbounded, what) * scale;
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
  } else if (type == "uniformgrid" || type == "rgbgrid" || type == "cloud" || type == "nanovdb") {
    m_diag.warn(d.loc, fmt::format("{}: media of type \"{}\" are not supported; the medium is vacuum", what, type));
    for (const Param& q : p.params) q.used = true;
  } else {
    pbrt_error(d.loc, fmt::format("{}: unknown medium type \"{}\" (expected homogeneous, uniformgrid, rgbgrid, cloud or nanovdb)", what, type));
  }
  m_scene.media[size_t(slot)] = m;
  p.report_unused(m_diag, what);
}

// MediumInterface "inside" "outside" (one name: both sides): the media of the shapes that
// follow, and the outside one is the camera's when the camera comes after it.
void PbrtBuilder::medium_interface(Directive& d) {
  m_gs.inside_medium = medium_slot(d.strings[0], d.loc);
  m_gs.outside_medium = medium_slot(d.strings.size() > 1 ? d.strings[1] : d.strings[0], d.loc);
}

}  // namespace tray
