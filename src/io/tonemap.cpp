#include "io/tonemap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tray {

ToneCurve parse_tone_curve(const std::string& name) {
  if (name == "clamp") return ToneCurve::kClamp;
  if (name == "reinhard") return ToneCurve::kReinhard;
  if (name == "aces") return ToneCurve::kAces;
  throw std::invalid_argument("unknown tone curve \"" + name + "\" (expected clamp, reinhard or aces)");
}

const char* tone_curve_name(ToneCurve c) {
  switch (c) {
    case ToneCurve::kReinhard: return "reinhard";
    case ToneCurve::kAces: return "aces";
    case ToneCurve::kClamp: break;
  }
  return "clamp";
}

OutputSpace parse_output_space(const std::string& name) {
  for (OutputSpace s : {OutputSpace::kSrgb, OutputSpace::kRec2020, OutputSpace::kDciP3, OutputSpace::kAces2065, OutputSpace::kAcesCg})
    if (name == output_space_name(s)) return s;
  throw std::invalid_argument("unknown colour space \"" + name + "\" (expected srgb, rec2020, dci-p3, aces2065-1 or acescg)");
}

const char* output_space_name(OutputSpace s) {
  switch (s) {
    case OutputSpace::kRec2020: return "rec2020";
    case OutputSpace::kDciP3: return "dci-p3";
    case OutputSpace::kAces2065: return "aces2065-1";
    case OutputSpace::kAcesCg: return "acescg";
    case OutputSpace::kSrgb: break;
  }
  return "srgb";
}

namespace {

float unit(float v) { return v > 0 ? std::min(v, 1.0f) : 0.0f; }  // NaN: 0

float aces(float x) {
  x = std::max(x, 0.0f);
  return x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f);
}

}  // namespace

Rgb displayed(Rgb c, const Display& d) {
  if (d.exposure != 0) c = c * std::exp2(d.exposure);
  switch (d.curve) {
    case ToneCurve::kReinhard: {
      const float l = c.luminance();
      if (l > 0 && std::isfinite(l))
        c = c * (1 / (1 + l));
      else if (std::isinf(l) && l > 0)
        c = Rgb(1.0f);  // white; NaN channels show as 0 below
      break;
    }
    case ToneCurve::kAces:
      // Infinite channels would make inf / inf: their limit is 2.51 / 2.43, clamped to 1.
      c = Rgb(std::isinf(c.r) ? 1.0f : aces(c.r), std::isinf(c.g) ? 1.0f : aces(c.g), std::isinf(c.b) ? 1.0f : aces(c.b));
      break;
    case ToneCurve::kClamp: break;
  }
  return Rgb(unit(c.r), unit(c.g), unit(c.b));
}

void apply_display(const Display& d, std::vector<float>& rgb) {
  for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const Rgb c = displayed(Rgb(rgb[i], rgb[i + 1], rgb[i + 2]), d);
    rgb[i] = c.r, rgb[i + 1] = c.g, rgb[i + 2] = c.b;
  }
}

}  // namespace tray
