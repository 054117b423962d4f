// The display of 8-bit outputs: exposure and tone curves, in images written and in the CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/rng.h"
#include "io/image_io.h"
#include "io/tonemap.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

TEST(Tonemap, ClampIsTheDefaultAndExposureScalesByPowersOfTwo) {
  EXPECT_TRUE(Display{}.identity());
  Pcg32 rng(3, 7);
  for (int i = 0; i < 1000; ++i) {
    const Rgb c(4 * rng.next_float() - 1, 4 * rng.next_float() - 1, 4 * rng.next_float() - 1);
    const Rgb d = displayed(c, Display{});
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d[k], std::clamp(c[k], 0.0f, 1.0f));
    const Rgb e = displayed(c, Display{1.5f, ToneCurve::kClamp});
    for (int k = 0; k < 3; ++k) EXPECT_EQ(e[k], std::clamp(c[k] * std::exp2(1.5f), 0.0f, 1.0f));
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (ToneCurve t : {ToneCurve::kClamp, ToneCurve::kReinhard, ToneCurve::kAces}) {
    EXPECT_EQ(displayed(Rgb(nan, 0.5f, -1), Display{0, t}).r, 0) << tone_curve_name(t);
    EXPECT_EQ(displayed(Rgb(nan, 0.5f, -1), Display{0, t}).b, 0) << tone_curve_name(t);
  }
}

// Reinhard's global operator: luminance L shows as L / (1 + L), the colour's proportions kept.
TEST(Tonemap, ReinhardCompressesLuminanceAndKeepsHue) {
  const Display d{0, ToneCurve::kReinhard};
  for (float l : {0.01f, 0.18f, 1.0f, 4.0f, 100.0f, 1e6f}) {
    const Rgb grey = displayed(Rgb(l), d);
    EXPECT_NEAR(grey.g, l / (1 + l), 1e-6f * (1 + l));
  }
  const Rgb c = displayed(Rgb(0.8f, 0.4f, 0.2f), d);
  EXPECT_NEAR(c.r / c.g, 2, 1e-5f);
  EXPECT_NEAR(c.g / c.b, 2, 1e-5f);
  EXPECT_EQ(displayed(Rgb(std::numeric_limits<float>::infinity()), d), Rgb(1.0f));
  // Brighter in, brighter out.
  float last = 0;
  for (float x = 0.001f; x < 1000; x *= 1.1f) {
    const float y = displayed(Rgb(x), d).r;
    EXPECT_GT(y, last);
    last = y;
  }
}

// Narkowicz's fit of the ACES curve: 0 at 0, about 0.8 at 1, monotonic, white far up.
TEST(Tonemap, AcesCurveHasItsToeAndShoulder) {
  const Display d{0, ToneCurve::kAces};
  EXPECT_EQ(displayed(Rgb(0.0f), d), Rgb(0.0f));
  EXPECT_NEAR(displayed(Rgb(1.0f), d).r, 2.54 / 3.16, 1e-6);
  EXPECT_NEAR(displayed(Rgb(0.18f), d).r, 0.18 * (2.51 * 0.18 + 0.03) / (0.18 * (2.43 * 0.18 + 0.59) + 0.14), 1e-6);
  EXPECT_EQ(displayed(Rgb(1e4f), d), Rgb(1.0f));
  EXPECT_EQ(displayed(Rgb(std::numeric_limits<float>::infinity()), d), Rgb(1.0f));
  float last = -1;
  for (float x = 0; x < 20; x += 0.01f) {
    const float y = displayed(Rgb(x), d).r;
    EXPECT_GE(y, last);
    last = y;
  }
  // The toe: dark values darker than the identity, mid-grey lifted less than doubled.
  EXPECT_LT(displayed(Rgb(0.01f), d).r, 0.01f);
}

TEST(Tonemap, CurvesByName) {
  EXPECT_EQ(parse_tone_curve("clamp"), ToneCurve::kClamp);
  EXPECT_EQ(parse_tone_curve("reinhard"), ToneCurve::kReinhard);
  EXPECT_EQ(parse_tone_curve("aces"), ToneCurve::kAces);
  for (ToneCurve t : {ToneCurve::kClamp, ToneCurve::kReinhard, ToneCurve::kAces}) EXPECT_EQ(parse_tone_curve(tone_curve_name(t)), t);
  EXPECT_THROW(parse_tone_curve("filmic"), std::invalid_argument);
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A PNG written through a display holds the displayed values; an EXR the radiance as it is.
TEST(Tonemap, OnlyEightBitOutputsGoThroughTheDisplay) {
  const fs::path dir = test::temp_dir("tonemap");
  const Image img{3, 1, {0.1f, 0.2f, 0.3f, 0.7f, 1.5f, 3.0f, 0.0f, 0.05f, 12.0f}};
  const Display d{1, ToneCurve::kAces};
  Image shown = img;
  apply_display(d, shown.rgb);
  write_image((dir / "a.png").string(), img, false, d);
  write_image((dir / "b.png").string(), shown);
  EXPECT_EQ(bytes_of(dir / "a.png"), bytes_of(dir / "b.png"));
  write_image((dir / "a.exr").string(), img, true, d);
  write_image((dir / "b.exr").string(), img, true);
  EXPECT_EQ(bytes_of(dir / "a.exr"), bytes_of(dir / "b.exr"));
  const Image back = read_image((dir / "a.png").string());
  for (size_t i = 0; i < img.rgb.size(); ++i) EXPECT_NEAR(back.rgb[i], shown.rgb[i], 0.01f) << i;  // 8 bits, sRGB
}

TEST(Tonemap, ConvertAndRenderTakeExposureAndCurve) {
  const fs::path dir = test::temp_dir("tonemap-cli");
  const Image img{2, 1, {0.25f, 0.5f, 2.0f, 0.01f, 0.1f, 1.0f}};
  write_image((dir / "in.exr").string(), img, true);
  const std::string tray = test::tray_binary();
  auto r = test::run(tray + " convert '" + (dir / "in.exr").string() + "' -o '" + (dir / "out.png").string() +
                     "' -o '" + (dir / "out.exr").string() + "' --exr-float --exposure -1 --tonemap reinhard");
  ASSERT_EQ(r.status, 0) << r.output;
  Image expected = img;
  apply_display(Display{-1, ToneCurve::kReinhard}, expected.rgb);
  const Image png = read_image((dir / "out.png").string());
  for (size_t i = 0; i < img.rgb.size(); ++i) EXPECT_NEAR(png.rgb[i], expected.rgb[i], 0.01f) << i;
  EXPECT_EQ(read_image((dir / "out.exr").string()).rgb, img.rgb);  // linear: as it was
  // Bad curves and exposures are bad input, and write nothing.
  auto bad = test::run(tray + " convert '" + (dir / "in.exr").string() + "' -o '" + (dir / "bad.png").string() + "' --tonemap filmic");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--tonemap: unknown tone curve \"filmic\""), std::string::npos) << bad.output;
  auto far = test::run(tray + " convert '" + (dir / "in.exr").string() + "' -o '" + (dir / "bad.png").string() + "' --exposure 1e9");
  EXPECT_EQ(far.status, 2) << far.output;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  auto missing = test::run(tray + " convert '" + (dir / "none.exr").string() + "' -o '" + (dir / "bad.png").string() + "'");
  EXPECT_EQ(missing.status, 2) << missing.output;
  // A render's PNG is its EXR through the display.
  std::ofstream(dir / "s.json") << R"({"render": {"resolution": [6, 4], "spp": 4},
    "camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
    "materials": [{"name": "m", "type": "lambertian", "albedo": 0.7}],
    "shapes": [{"type": "sphere", "radius": 1.5, "material": "m"}],
    "lights": [{"type": "infinite", "radiance": 3}]})";
  auto render = test::run(tray + " render '" + (dir / "s.json").string() + "' -q --exr-float --exposure 0.5 --tonemap aces -o '" +
                          (dir / "r.exr").string() + "' -o '" + (dir / "r.png").string() + "' --checkpoint '" + (dir / "ck.exr").string() + "'");
  ASSERT_EQ(render.status, 0) << render.output;
  const Image exr = read_image((dir / "r.exr").string());
  write_image((dir / "expected.png").string(), exr, false, Display{0.5f, ToneCurve::kAces});
  EXPECT_EQ(bytes_of(dir / "r.png"), bytes_of(dir / "expected.png"));
  // A checkpoint keeps the display: resumed, the render writes the same PNG.
  fs::remove(dir / "r.png");
  auto resumed = test::run(tray + " render -q --resume '" + (dir / "ck.exr").string() + "'");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(bytes_of(dir / "r.png"), bytes_of(dir / "expected.png"));
  // And the colour space of the linear outputs: resumed, the same EXR bytes, which differ from
  // those of linear sRGB.
  auto wide = test::run(tray + " render '" + (dir / "s.json").string() + "' -q --exr-float --color-space acescg -o '" +
                        (dir / "w.exr").string() + "' --checkpoint '" + (dir / "ckw.exr").string() + "'");
  ASSERT_EQ(wide.status, 0) << wide.output;
  const std::string wide_bytes = bytes_of(dir / "w.exr");
  EXPECT_NE(wide_bytes, bytes_of(dir / "r.exr"));
  fs::remove(dir / "w.exr");
  auto wide_resumed = test::run(tray + " render -q --resume '" + (dir / "ckw.exr").string() + "'");
  ASSERT_EQ(wide_resumed.status, 0) << wide_resumed.output;
  EXPECT_EQ(bytes_of(dir / "w.exr"), wide_bytes);
}

TEST(Tonemap, ScenesSetTheirDisplayAndTheCommandLineOverridesIt) {
  const fs::path dir = test::temp_dir("tonemap-scene");
  const std::string tray = test::tray_binary();
  auto scene = [&](const std::string& name, const std::string& display) {
    std::ofstream(dir / name) << R"({"render": {"resolution": [6, 4], "spp": 4)" << display << R"(},
      "camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
      "materials": [{"name": "m", "type": "lambertian", "albedo": 0.7}],
      "shapes": [{"type": "sphere", "radius": 1.5, "material": "m"}],
      "lights": [{"type": "infinite", "radiance": 3}]})";
    return (dir / name).string();
  };
  auto render = [&](const std::string& file, const std::string& out, const std::string& options = "") {
    auto r = test::run(tray + " render '" + file + "' -q --exr-float -o '" + (dir / (out + ".exr")).string() + "' -o '" +
                       (dir / (out + ".png")).string() + "' " + options);
    EXPECT_EQ(r.status, 0) << r.output;
  };
  const std::string set = scene("set.json", R"(, "exposure": -1.5, "tonemap": "reinhard")");
  render(set, "scene");
  const Image exr = read_image((dir / "scene.exr").string());
  write_image((dir / "expected.png").string(), exr, false, Display{-1.5f, ToneCurve::kReinhard});
  EXPECT_EQ(bytes_of(dir / "scene.png"), bytes_of(dir / "expected.png"));
  // The display changes the 8-bit image only: the same radiance as without it.
  render(scene("plain.json", ""), "plain");
  EXPECT_EQ(read_image((dir / "plain.exr").string()).rgb, exr.rgb);
  // Each option replaces the scene's setting of its own and keeps the other.
  render(set, "exposed", "--exposure 1");
  write_image((dir / "expected.png").string(), exr, false, Display{1.0f, ToneCurve::kReinhard});
  EXPECT_EQ(bytes_of(dir / "exposed.png"), bytes_of(dir / "expected.png"));
  render(set, "curved", "--tonemap clamp");
  write_image((dir / "expected.png").string(), exr, false, Display{-1.5f, ToneCurve::kClamp});
  EXPECT_EQ(bytes_of(dir / "curved.png"), bytes_of(dir / "expected.png"));
  // The colour space converts the linear outputs alone, and reads back as the same radiance;
  // the command line's replaces the scene's.
  render(scene("space.json", R"(, "color_space": "rec2020")"), "rec2020");
  const Image wide = read_image((dir / "rec2020.exr").string()), plain = read_image((dir / "plain.exr").string());
  ASSERT_EQ(wide.rgb.size(), plain.rgb.size());
  for (size_t i = 0; i < wide.rgb.size(); ++i) EXPECT_NEAR(wide.rgb[i], plain.rgb[i], 1e-5f * (1 + plain.rgb[i]));
  EXPECT_EQ(bytes_of(dir / "rec2020.png"), bytes_of(dir / "plain.png"));
  render(scene("space.json", R"(, "color_space": "rec2020")"), "back", "--color-space srgb");
  EXPECT_EQ(read_image((dir / "back.exr").string()).rgb, read_image((dir / "plain.exr").string()).rgb);
  auto bad_space = test::run(tray + " render '" + set + "' -q -o '" + (dir / "bad.exr").string() + "' --color-space xyz");
  EXPECT_EQ(bad_space.status, 2);
  EXPECT_NE(bad_space.output.find("--color-space: unknown colour space \"xyz\""), std::string::npos) << bad_space.output;
  // Bad values are errors with their place in the file.
  for (auto [display, message] : {std::pair{R"(, "tonemap": "filmic")", "render.tonemap: unknown tone curve \"filmic\""},
                                  std::pair{R"(, "exposure": 100)", "render.exposure"},
                                  std::pair{R"(, "color_space": "adobe")", "render.color_space: unknown colour space \"adobe\""},
                                  std::pair{R"(, "tonemap": 1)", "render.tonemap"}}) {
    auto r = test::run(tray + " render '" + scene("bad.json", display) + "' -q -o '" + (dir / "bad.png").string() + "'");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad.png"));
  }
}

}  // namespace
}  // namespace tray
