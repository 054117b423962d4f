// How the 8-bit outputs (PNG, JPEG), which hold values in [0, 1], show linear radiance: scaled
// by 2^exposure, then through a tone curve, then sRGB-encoded. The linear outputs (EXR, HDR,
// PFM) keep the radiance as rendered, whatever the display.
//   clamp     values above 1 become 1 (the default; highlights burn out)
//   reinhard  the luminance L becomes L / (1 + L), the colour scaled with it (Reinhard, Stark,
//             Shirley and Ferwerda 2002, "Photographic Tone Reproduction for Digital Images",
//             eq. 3): every brightness fits, contrast falls off in the highlights
//   aces      the ACES filmic curve (reference rendering and output transforms) as Narkowicz
//             fitted it per channel (2016, "ACES Filmic Tone Mapping Curve": x (2.51 x + 0.03) /
//             (x (2.43 x + 0.59) + 0.14), pre-exposed so that 1 shows as about 0.8): a film's
//             toe and shoulder
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"

namespace tray {

enum class ToneCurve : uint8_t { kClamp, kReinhard, kAces };

// "clamp", "reinhard" or "aces"; throws std::invalid_argument otherwise.
ToneCurve parse_tone_curve(const std::string& name);
const char* tone_curve_name(ToneCurve c);

// The primaries of the linear outputs (EXR, HDR, PFM). tray renders linear sRGB; another space
// converts each pixel through XYZ (D65 adapted to the space's white by the Bradford transform,
// io/pbrt_spectrum.h), and an EXR's chromaticities name it. The 8-bit outputs stay sRGB.
//   srgb        Rec. 709 primaries, D65 (the default)
//   rec2020     ITU-R BT.2020, D65
//   dci-p3      DCI-P3 primaries with D65 (as pbrt-v4 defines it)
//   aces2065-1  ACES AP0, the ACES white (SMPTE ST 2065-1)
//   acescg      ACES AP1, the ACES white (the working space of ACEScg)
enum class OutputSpace : uint8_t { kSrgb, kRec2020, kDciP3, kAces2065, kAcesCg };

// One of the names above; throws std::invalid_argument otherwise.
OutputSpace parse_output_space(const std::string& name);
const char* output_space_name(OutputSpace s);

struct Display {
  float exposure = 0;  // in stops: the radiance is multiplied by 2^exposure
  ToneCurve curve = ToneCurve::kClamp;
  OutputSpace space = OutputSpace::kSrgb;  // of the linear outputs only
  // Whether the 8-bit outputs show the image as it is (clamped).
  bool identity() const { return exposure == 0 && curve == ToneCurve::kClamp; }
};

// What the display shows for linear RGB c, in [0, 1] (before the sRGB encoding). NaN shows as 0.
Rgb displayed(Rgb c, const Display& d);
// The same for every pixel of interleaved RGB values.
void apply_display(const Display& d, std::vector<float>& rgb);

}  // namespace tray
