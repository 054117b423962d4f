// Renders that are split, merged, interrupted, resumed and budgeted give the same bits as one
// uninterrupted render, and damaged or foreign checkpoints are refused.
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "core/rng.h"
#include "io/film_io.h"
#include "io/image_io.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

const char* kScene = R"({
  "render": {"resolution": [48, 36], "spp": 40, "max_depth": 5},
  "camera": {"fov": 45, "look_at": {"eye": [0, 1, 4], "target": [0, 0.5, 0]}},
  "materials": [{"name": "a", "type": "lambertian", "albedo": [0.8, 0.4, 0.2]},
                {"name": "b", "type": "lambertian", "albedo": 0.6}],
  "shapes": [
    {"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "b"},
    {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "a"},
    {"type": "disc", "center": [0, 2.5, 0], "normal": [0, -1, 0], "radius": 0.7, "emission": {"radiance": 4}}
  ],
  "lights": [{"type": "infinite", "radiance": 0.2}]
})";

struct Farm : ::testing::Test {
  fs::path dir = test::temp_dir("farm");
  std::string scene = (dir / "scene.json").string();
  void SetUp() override { std::ofstream(scene) << kScene; }
  std::string tray(const std::string& args) { return test::tray_binary() + " " + args; }
  static std::string bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

TEST_F(Farm, SplitAndMergeEqualsOneRender) {
  ASSERT_EQ(test::run(tray("render " + scene + " -q --exr-float -o " + path("whole.exr"))).status, 0);
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp-range 0:16 -o " + path("a.exr"))).status, 0);
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp-range 16:40 -o " + path("b.exr"))).status, 0);
  auto m = test::run(tray("merge " + path("b.exr") + " " + path("a.exr") + " --exr-float -o " + path("merged.exr") +
                          " -o " + path("merged.png") + " --exposure 0.5 --tonemap reinhard"));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(bytes(path("whole.exr")), bytes(path("merged.exr")));
  // The 8-bit output through the display asked for, the linear one as rendered.
  write_image(path("expected.png"), read_image(path("whole.exr")), false, Display{0.5f, ToneCurve::kReinhard});
  EXPECT_EQ(bytes(path("merged.png")), bytes(path("expected.png")));
  // The parts carry what produced them.
  FilmInfo info;
  Film part = read_film(path("b.exr"), info);
  EXPECT_EQ(info.sample_begin, 16u);
  EXPECT_EQ(part.at(0, 0).count, 24u);
  // Overlapping parts are refused.
  auto o = test::run(tray("merge " + path("a.exr") + " " + path("a.exr") + " -o " + path("bad.exr")));
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.output.find("overlap"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(path("bad.exr")));
}

// A crop (--pixel-bounds, --crop-window) has the whole render's pixels, bit for bit, and so do
// its split, merged and resumed renders; the crop is kept by its checkpoint.
TEST_F(Farm, CropsHaveTheWholeRendersPixelsAlsoSplitAndResumed) {
  ASSERT_EQ(test::run(tray("render " + scene + " -q --exr-float -o " + path("whole.exr"))).status, 0);
  const std::string bounds = " --pixel-bounds 5,29,3,20";
  auto c = test::run(tray("render " + scene + " --exr-float" + bounds + " -o " + path("crop.exr") + " --aovs " + path("aovs.exr")));
  ASSERT_EQ(c.status, 0) << c.output;
  // Images and accounts lie where the crop is in the image.
  for (const char* name : {"crop.exr", "aovs.exr"}) {
    Imf::InputFile f(path(name).c_str());
    EXPECT_EQ(f.header().dataWindow(), Imath::Box2i(Imath::V2i(5, 3), Imath::V2i(28, 19))) << name;
    EXPECT_EQ(f.header().displayWindow(), Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(47, 35))) << name;
  }
  EXPECT_NE(c.output.find("24x17 of 48x36 at (5, 3)"), std::string::npos) << c.output;
  Image whole = read_exr(path("whole.exr")), crop = read_exr(path("crop.exr"));
  ASSERT_EQ(crop.width, 24);
  ASSERT_EQ(crop.height, 17);
  int differ = 0;
  for (int y = 0; y < 17; ++y)
    for (int x = 0; x < 24; ++x)
      for (int k = 0; k < 3; ++k) differ += crop.rgb[(size_t(y) * 24 + x) * 3 + k] != whole.rgb[(size_t(y + 3) * 48 + x + 5) * 3 + k];
  EXPECT_EQ(differ, 0);
  // The same pixels as a crop window: x from ceil(48 * 0.1) = 5 to ceil(48 * 0.6) = 29.
  ASSERT_EQ(test::run(tray("render " + scene + " -q --exr-float --crop-window 0.1,0.6,0.07,0.55 -o " + path("window.exr"))).status, 0);
  EXPECT_EQ(bytes(path("crop.exr")), bytes(path("window.exr")));

  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp-range 0:16" + bounds + " -o " + path("a.exr"))).status, 0);
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp-range 16:40" + bounds + " -o " + path("b.exr"))).status, 0);
  auto m = test::run(tray("merge " + path("a.exr") + " " + path("b.exr") + " --exr-float -o " + path("merged.exr")));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(bytes(path("crop.exr")), bytes(path("merged.exr")));
  // A part of the whole image does not merge with a crop's: they share pixels.
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp-range 16:40 -o " + path("w.exr"))).status, 0);
  auto bad = test::run(tray("merge " + path("a.exr") + " " + path("w.exr") + " -o " + path("bad.exr")));
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find(fmt::format("the crops 24x17 at (5, 3) ({}) and 48x36 at (0, 0) ({}) overlap", path("a.exr"), path("w.exr"))),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(path("bad.exr")));

  // Stopped by a time budget and resumed without naming the crop again.
  ASSERT_EQ(test::run(tray("render " + scene + " -q --exr-float --spp 12000" + bounds + " -o " + path("long.exr"))).status, 0);
  auto t = test::run(tray("render " + scene + " -q --exr-float --spp 12000 --time 0.2s --checkpoint " + path("ck.exr") + bounds +
                          " -o " + path("part.exr")));
  ASSERT_EQ(t.status, 0) << t.output;
  FilmInfo info;
  Film ck = read_film(path("ck.exr"), info);
  EXPECT_EQ(ck.x0(), 5);
  EXPECT_EQ(ck.y0(), 3);
  EXPECT_LT(ck.at(0, 0).count, 12000u) << "the budget ended the render early";
  // Another crop named on resuming is refused.
  auto other = test::run(tray("render --resume " + path("ck.exr") + " -q --pixel-bounds 0,10,0,10 -o " + path("other.exr")));
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("does not match the render's resolution, crop or sample range"), std::string::npos) << other.output;
  auto res = test::run(tray("render --resume " + path("ck.exr") + " -q -o " + path("resumed.exr")));
  ASSERT_EQ(res.status, 0) << res.output;
  EXPECT_EQ(bytes(path("long.exr")), bytes(path("resumed.exr")));
}

// An image rendered as crops on different machines (tiles of any shape, each whole or in
// sample ranges) stitches into the whole render's image and accounts, bit for bit.
TEST_F(Farm, CropsRenderedApartStitchIntoTheWholeImage) {
  const std::string aovs = " --exr-float --aovs ";
  ASSERT_EQ(test::run(tray("render " + scene + " -q" + aovs + path("whole-aovs.exr") + " -o " + path("whole.exr"))).status, 0);
  struct Part {
    const char* bounds;
    const char* range;
  };
  const Part tiles[] = {{"0,20,0,36", "0:40"}, {"20,48,0,15", "0:40"}, {"20,48,15,36", "0:16"}, {"20,48,15,36", "16:40"}};
  std::vector<std::string> films;
  for (const Part& t : tiles) {
    films.push_back(path(fmt::format("tile{}.exr", films.size())));
    auto r = test::run(tray(fmt::format("render {} -q --aovs {} --pixel-bounds {} --spp-range {} -o {}", scene,
                                        path(fmt::format("tile-aovs{}.exr", films.size())), t.bounds, t.range, films.back())));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  // In any order.
  auto m = test::run(tray("merge " + films[2] + " " + films[0] + " " + films[3] + " " + films[1] + aovs + path("m-aovs.exr") +
                          " -o " + path("m.exr")));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_NE(m.output.find("merged 4 parts (3 crops, together 48x36 at (0, 0) of the 48x36 image; 40 samples per pixel)"), std::string::npos)
      << m.output;
  EXPECT_EQ(bytes(path("whole.exr")), bytes(path("m.exr")));
  EXPECT_EQ(bytes(path("whole-aovs.exr")), bytes(path("m-aovs.exr")));

  // Crops that leave a hole: the merged window is the smallest that holds them, the hole black
  // (with a warning), the crops' pixels those of the whole render.
  auto h = test::run(tray("merge " + films[0] + " " + films[1] + " --exr-float -o " + path("holes.exr")));
  ASSERT_EQ(h.status, 0) << h.output;
  EXPECT_NE(h.output.find("warning: 588 of the 1728 pixels of the merged window 48x36 at (0, 0) are in no part's crop"), std::string::npos)
      << h.output;
  Image whole = read_exr(path("whole.exr")), holes = read_exr(path("holes.exr"));
  ASSERT_EQ(holes.width, 48);
  ASSERT_EQ(holes.height, 36);
  int wrong = 0;
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x)
      for (int k = 0; k < 3; ++k) {
        const size_t i = (size_t(y) * 48 + x) * 3 + k;
        wrong += holes.rgb[i] != (x >= 20 && y >= 15 ? 0.0f : whole.rgb[i]);
      }
  EXPECT_EQ(wrong, 0);
  // Only the upper right: a crop of its own.
  auto b = test::run(tray("merge " + films[1] + " --exr-float -o " + path("one.exr")));
  ASSERT_EQ(b.status, 0) << b.output;
  Imf::InputFile one(path("one.exr").c_str());
  EXPECT_EQ(one.header().dataWindow(), Imath::Box2i(Imath::V2i(20, 0), Imath::V2i(47, 14)));

  // Two small crops far apart in a large image: refused, rather than an image of 2^21 pixels
  // that would be nearly all hole.
  for (const char* corner : {"0,4,0,4", "2044,2048,1020,1024"}) {
    films.push_back(path(fmt::format("corner{}.exr", films.size())));
    auto r = test::run(tray(fmt::format("render {} -q --resolution 2048x1024 --spp 1 --spp-range 0:1 --pixel-bounds {} -o {}", scene,
                                        corner, films.back())));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  auto far = test::run(tray("merge " + films[films.size() - 2] + " " + films.back() + " -o " + path("far.exr")));
  EXPECT_EQ(far.status, 2) << far.output;
  EXPECT_NE(far.output.find("the crops hold 32 of the 2097152 pixels of the smallest window that holds them all (2048x1024 at (0, 0))"),
            std::string::npos)
      << far.output;
  EXPECT_FALSE(fs::exists(path("far.exr")));

  // Crops that share pixels count their samples twice: refused, as are sample ranges of one
  // crop that overlap.
  ASSERT_EQ(test::run(tray("render " + scene + " -q --pixel-bounds 10,30,0,10 --spp-range 0:40 -o " + path("across.exr"))).status, 0);
  auto o = test::run(tray("merge " + films[0] + " " + path("across.exr") + " -o " + path("bad.exr")));
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("overlap"), std::string::npos) << o.output;
  auto r = test::run(tray("merge " + films[2] + " " + films[2] + " " + films[0] + " -o " + path("bad.exr")));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the parts of the crop 28x21 at (20, 15) overlap (samples 0:16 and 0:16)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("bad.exr")));
}

// A pixel filter's samples stay in their pixel: split renders merge to the bits of one render,
// and parts of renders with another filter do not merge with them.
TEST_F(Farm, FilteredRendersSplitAndMergeToOneRender) {
  std::string text = kScene;
  text.replace(text.find("\"max_depth\": 5"), 14, "\"max_depth\": 5, \"filter\": \"mitchell\"");
  const std::string filtered = path("filtered.json");
  std::ofstream(filtered) << text;
  ASSERT_EQ(test::run(tray("render " + filtered + " -q --exr-float -o " + path("whole.exr"))).status, 0);
  ASSERT_EQ(test::run(tray("render " + filtered + " -q --spp-range 0:16 -o " + path("a.exr"))).status, 0);
  ASSERT_EQ(test::run(tray("render " + filtered + " -q --spp-range 16:40 -o " + path("b.exr"))).status, 0);
  auto m = test::run(tray("merge " + path("a.exr") + " " + path("b.exr") + " --exr-float -o " + path("merged.exr")));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(bytes(path("whole.exr")), bytes(path("merged.exr")));
  // The box's image differs, and its parts do not join the filtered ones.
  ASSERT_EQ(test::run(tray("render " + scene + " -q --exr-float -o " + path("box.exr"))).status, 0);
  EXPECT_NE(bytes(path("whole.exr")), bytes(path("box.exr")));
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp-range 16:40 -o " + path("box-b.exr"))).status, 0);
  auto bad = test::run(tray("merge " + path("a.exr") + " " + path("box-b.exr") + " -o " + path("bad.exr")));
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("a part of another scene"), std::string::npos) << bad.output;
}

// The separate accounts, and the filtered image made from them, survive splits, merges and
// resumes bit for bit too.
TEST_F(Farm, AccountsAndFilteredImagesOfSplitMergedAndResumedRendersEqualOneRender) {
  const std::string opts = " -q --exr-float --spp 2000 --denoise atrous ";
  auto w = test::run(tray("render " + scene + opts + "--aovs " + path("whole-aovs.exr") + " -o " + path("whole.exr")));
  ASSERT_EQ(w.status, 0) << w.output;
  // Split in three parts, merged in another order.
  const char* ranges[3] = {"0:350", "350:1450", "1450:2000"};
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(test::run(tray("render " + scene + " -q --spp 2000 --spp-range " + ranges[k] + " --aovs " +
                             path(fmt::format("p{}-aovs.exr", k)) + " -o " + path(fmt::format("p{}.exr", k))))
                  .status,
              0);
  auto m = test::run(tray("merge " + path("p2.exr") + " " + path("p0.exr") + " " + path("p1.exr") +
                          " --exr-float --denoise atrous --aovs " + path("merged-aovs.exr") + " -o " + path("merged.exr")));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(bytes(path("whole.exr")), bytes(path("merged.exr")));
  EXPECT_EQ(bytes(path("whole.noisy.exr")), bytes(path("merged.noisy.exr")));
  EXPECT_EQ(bytes(path("whole-aovs.exr")), bytes(path("merged-aovs.exr")));

  // Stopped by a time budget with a checkpoint, then resumed: the checkpoint names the outputs,
  // the accounts' file and the filter, which the resumed render uses again.
  std::string ck = path("ck.exr");
  auto b = test::run(tray("render " + scene + opts + "--time 0.2s --checkpoint " + ck + " --aovs " + path("r-aovs.exr") +
                          " -o " + path("r.exr")));
  ASSERT_EQ(b.status, 0) << b.output;
  FilmInfo info;
  AovFilm kept;
  Film part = read_film(ck, info, &kept);
  EXPECT_TRUE(info.accounts);
  EXPECT_EQ(kept.width(), part.width());
  if (part.at(0, 0).count == 2000) GTEST_SKIP() << "the render finished within its time budget";
  auto r = test::run(tray("render --resume " + ck + " -q --exr-float"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(bytes(path("whole.exr")), bytes(path("r.exr")));
  EXPECT_EQ(bytes(path("whole.noisy.exr")), bytes(path("r.noisy.exr")));
  EXPECT_EQ(bytes(path("whole-aovs.exr")), bytes(path("r-aovs.exr")));
}

TEST_F(Farm, AccountsAreAskedOfFilmsThatKeepThem) {
  std::string ck = path("plain-ck.exr");
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp 4 --checkpoint " + ck + " -o " + path("x.exr"))).status, 0);
  auto r = test::run(tray("render --resume " + ck + " -q --aovs " + path("a.exr") + " -o " + path("y.exr")));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(ck + ": error: the checkpoint keeps no separate accounts"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("y.exr")));
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp 4 --spp-range 0:2 -o " + path("p.exr"))).status, 0);
  auto m = test::run(tray("merge " + path("p.exr") + " --denoise jensen -o " + path("m.exr")));
  EXPECT_EQ(m.status, 2) << m.output;
  EXPECT_NE(m.output.find(path("p.exr") + ": error: the part keeps no separate accounts"), std::string::npos) << m.output;
  EXPECT_FALSE(fs::exists(path("m.exr")));
  auto d = test::run(tray("render " + scene + " -q --spp 4 --spp-range 0:2 --denoise atrous -o " + path("q.exr")));
  EXPECT_EQ(d.status, 2) << d.output;
  EXPECT_NE(d.output.find("tray merge --denoise"), std::string::npos) << d.output;
}

TEST_F(Farm, InterruptedAtRandomMomentsAndResumedEqualsOneRender) {
  auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run(tray("render " + scene + " -q --exr-float --spp 2500 -o " + path("whole.exr"))).status, 0);
  // Signals at random fractions of the uninterrupted render's time, so that they fall inside
  // the render on a fast machine as on a slow one.
  const double whole = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Pcg32 rng(17, 1);
  int interrupted = 0;
  for (int k = 0; k < 4; ++k) {
    const std::string n = std::to_string(k);
    std::string ck = path(fmt::format("ck{}.exr", n)), out = path(fmt::format("r{}.exr", n));
    // In the first half: the uninterrupted render may have been slowed by other tests.
    double delay = whole * (0.1 + 0.4 * rng.next_float());
    auto r = test::run("timeout --preserve-status -s INT " + std::to_string(delay) + " " +
                       tray("render " + scene + " -q --exr-float --spp 2500 --checkpoint " + ck + " -o " + out));
    if (r.status == 0) continue;  // finished before the signal: nothing to resume
    ASSERT_EQ(r.status, 130) << r.output;
    if (r.output.find("before rendering began") != std::string::npos) continue;  // nothing rendered yet
    ++interrupted;
    ASSERT_TRUE(fs::exists(ck)) << r.output;
    EXPECT_TRUE(fs::exists(out)) << "the image so far is written too";
    auto res = test::run(tray("render --resume " + ck + " -q --exr-float -o " + out));
    ASSERT_EQ(res.status, 0) << res.output;
    EXPECT_EQ(bytes(path("whole.exr")), bytes(out)) << "interrupted after " << delay << " s";
  }
  EXPECT_GT(interrupted, 0) << "the render ended before every signal: make it longer";
}

TEST_F(Farm, ASignalDeliveredTwiceAtOnceStillSavesTheWork) {
  // timeout(1) and job schedulers may signal tray and its process group: two SIGINTs within a
  // moment are one interruption, not the "second Ctrl-C" that quits without saving.
  std::string ck = path("twice.exr"), out = path("twice-out.exr");
  // A large film, so that saving it takes longer than the gap between the two signals.
  auto r = test::run("sh -c '" +
                     tray("render " + scene + " -q --resolution 1600x1200 --spp 1000000 --exr-float --checkpoint " + ck +
                          " -o " + out) +
                     " & pid=$!; sleep 1.5; kill -INT $pid; sleep 0.02; kill -INT $pid; wait $pid'");
  ASSERT_EQ(r.status, 130) << r.output;
  if (r.output.find("before rendering began") != std::string::npos) GTEST_SKIP() << "the render had not begun";
  EXPECT_TRUE(fs::exists(ck)) << r.output;
  EXPECT_NE(r.output.find("continue with: tray render --resume"), std::string::npos) << r.output;
}

TEST_F(Farm, DamagedOrForeignCheckpointsAreRefused) {
  std::string ck = path("ck.exr");
  ASSERT_EQ(test::run(tray("render " + scene + " -q --spp 4 --checkpoint " + ck + " -o " + path("x.exr"))).status, 0);
  std::string b = bytes(ck);
  std::ofstream(path("trunc.exr"), std::ios::binary) << b.substr(0, b.size() / 2);
  auto t = test::run(tray("render --resume " + path("trunc.exr") + " -q -o " + path("y.exr")));
  EXPECT_EQ(t.status, 2) << t.output;
  EXPECT_NE(t.output.find("trunc.exr: error"), std::string::npos) << t.output;
  // Flip one byte in the middle of the pixel data: the checksum or the decoder notices.
  std::string flipped = b;
  flipped[flipped.size() - 100] = char(flipped[flipped.size() - 100] ^ 0x40);
  std::ofstream(path("flip.exr"), std::ios::binary) << flipped;
  EXPECT_EQ(test::run(tray("render --resume " + path("flip.exr") + " -q -o " + path("y.exr"))).status, 2);
  // Another scene: same resolution, other content.
  std::string other = path("other.json");
  std::string text = kScene;
  text.replace(text.find("0.6}],"), 6, "0.5}],");
  std::ofstream(other) << text;
  auto f = test::run(tray("render " + other + " --resume " + ck + " -q -o " + path("y.exr")));
  EXPECT_EQ(f.status, 2) << f.output;
  EXPECT_NE(f.output.find("another scene"), std::string::npos) << f.output;
  EXPECT_FALSE(fs::exists(path("y.exr")));
}

TEST_F(Farm, TimeBudgetStopsWithinOnePass) {
  auto start = std::chrono::steady_clock::now();
  auto r = test::run(tray("render " + scene + " -q --time 1.5s -o " + path("t.exr")));
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 0) << r.output;
  // Passes last about a tenth of the budget, and the last ones shrink to what is left of it: the
  // rendering (the time the summary line gives) ends within one pass, 0.15 s, or a few times
  // that on a loaded machine. The wall clock adds the start-up and the writing of the image,
  // which a disk busy with other work can hold up.
  const size_t spp = r.output.find(" spp, ");
  ASSERT_NE(spp, std::string::npos) << r.output;
  const double rendering = std::stod(r.output.substr(spp + 6));
  EXPECT_LT(rendering, 1.5 + 0.75) << r.output;
  EXPECT_GT(rendering, 1.0) << r.output;
  EXPECT_LT(wall, 1.5 + 5.0) << r.output;
}

}  // namespace
}  // namespace tray

namespace tray {
namespace {

// Adaptive sampling puts the samples where the noise is, and its choices depend on the pixels
// alone: two runs give the same bits.
TEST(Adaptive, NoiseThresholdStopsConvergedPixelsDeterministically) {
  auto dir = test::temp_dir("adaptive");
  std::string scene = (dir / "s.json").string();
  std::ofstream(scene) << R"({
    "render": {"resolution": [24, 16], "spp": 256, "max_depth": 4},
    "camera": {"fov": 45, "look_at": {"eye": [0, 1, 4], "target": [0, 0.5, 0]}},
    "materials": [{"name": "a", "type": "lambertian", "albedo": 0.6}],
    "shapes": [
      {"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"},
      {"type": "disc", "center": [0, 2, 0], "normal": [0, -1, 0], "radius": 0.3, "emission": {"radiance": 10}}
    ],
    "lights": [{"type": "infinite", "radiance": 0.5}]
  })";
  std::string cmd = test::tray_binary() + " render " + scene + " -q --exr-float --noise 0.02 --spp-range 0:256 -o ";
  ASSERT_EQ(test::run(cmd + (dir / "a.exr").string()).status, 0);
  ASSERT_EQ(test::run(cmd + (dir / "b.exr").string()).status, 0);
  FilmInfo ia, ib;
  Film a = read_film((dir / "a.exr").string(), ia), b = read_film((dir / "b.exr").string(), ib);
  uint64_t lo = ~0ull, hi = 0;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    EXPECT_EQ(a.pixels()[i].count, b.pixels()[i].count);
    EXPECT_EQ(a.pixels()[i].sum[0].v, b.pixels()[i].sum[0].v);
    lo = std::min(lo, a.pixels()[i].count);
    hi = std::max(hi, a.pixels()[i].count);
    // Every pixel either met the threshold or received every sample.
    if (a.pixels()[i].count < 256) {
      EXPECT_LT(pixel_relative_error(a.pixels()[i]), 0.02);
    }
  }
  EXPECT_GE(lo, kMinAdaptiveSamples);
  EXPECT_LT(lo, hi) << "the sky converges sooner than the lit floor";
}

}  // namespace
}  // namespace tray
