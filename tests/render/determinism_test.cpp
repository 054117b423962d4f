// The film's bits depend only on the scene (here with object instances too), the seed and the
// sample indices: not on the number of threads, the order of tiles, or how the samples were
// split between renders.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "test_util.h"

namespace tray {
namespace {

const char* kScene = R"({
  "render": {"resolution": [40, 30], "spp": 6, "max_depth": 6, "seed": 9},
  "camera": {"fov": 45, "look_at": {"eye": [0, 1, 4], "target": [0, 0.5, 0]}},
  "materials": [{"name": "a", "type": "lambertian", "albedo": [0.8, 0.4, 0.2]},
                {"name": "b", "type": "lambertian", "albedo": 0.6}],
  "objects": [{"name": "pair", "shapes": [{"type": "sphere", "radius": 0.25, "material": "a"},
                                          {"type": "triangle", "vertices": [[0, 0, 0], [0.5, 0, 0], [0, 0.6, 0]], "material": "b"}]}],
  "shapes": [
    {"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "b"},
    {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "a"},
    {"type": "instance", "object": "pair", "transform": {"translate": [-1.2, 0.25, 0.5]}},
    {"type": "instance", "object": "pair", "transform": [{"scale": [1, 2, 1]}, {"translate": [1.2, 0.5, 0.5]}]},
    {"type": "disc", "center": [0, 2.5, 0], "normal": [0, -1, 0], "radius": 0.7, "emission": {"radiance": 4}}
  ],
  "lights": [{"type": "infinite", "radiance": 0.2}, {"type": "point", "position": [1, 2, 1], "intensity": 2}]
})";

bool same_bits(const Film& a, const Film& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const FilmPixel &p = a.pixels()[i], &q = b.pixels()[i];
    if (p.count != q.count) return false;
    for (int c = 0; c < 3; ++c)
      if (p.sum[c].v != q.sum[c].v) return false;
  }
  return true;
}

Film render_range(const Scene& scene, uint64_t begin, uint64_t end, int threads, int tile = 16) {
  Film film(scene.settings.width, scene.settings.height);
  RenderOptions opt;
  opt.threads = threads;
  opt.sample_begin = begin;
  opt.sample_end = end;
  opt.tile_size = tile;
  render(scene, film, opt);
  return film;
}

TEST(Determinism, SameBitsForOneAndTwoThreads) {
  Scene scene = parse_scene_json(kScene, "d.json");
  scene.prepare();
  Film one = render_range(scene, 0, 6, 1), two = render_range(scene, 0, 6, 2), odd_tiles = render_range(scene, 0, 6, 2, 7);
  EXPECT_TRUE(same_bits(one, two));
  EXPECT_TRUE(same_bits(one, odd_tiles));
}

TEST(Determinism, SameBitsRunToRunAndDifferentSeedsDiffer) {
  Film a = test::render_json(kScene), b = test::render_json(kScene);
  EXPECT_TRUE(same_bits(a, b));
  std::string other = kScene;
  other.replace(other.find("\"seed\": 9"), 9, "\"seed\": 8");
  Film c = test::render_json(other);
  EXPECT_FALSE(same_bits(a, c));
  int differing = 0;
  for (size_t i = 0; i < a.pixels().size(); ++i) differing += a.pixels()[i].sum[0].v != c.pixels()[i].sum[0].v;
  EXPECT_GT(differing, int(a.pixels().size()) / 2);
}

TEST(Determinism, SplitSampleRangesMergeToTheSameBits) {
  Scene scene = parse_scene_json(kScene, "d.json");
  scene.prepare();
  Film whole = render_range(scene, 0, 6, 2);
  Film first = render_range(scene, 0, 2, 1), second = render_range(scene, 2, 5, 2), third = render_range(scene, 5, 6, 1);
  Film merged = third;  // in another order on purpose
  merged.merge(first);
  merged.merge(second);
  EXPECT_TRUE(same_bits(whole, merged));
}

// A crop renders the same samples as the whole image does at its pixels, for every sampler:
// pixels, rays and random numbers are the image's, not the crop's.
TEST(Determinism, ACropHasTheBitsOfTheSamePixelsOfTheWholeImage) {
  for (SamplerKind kind : {SamplerKind::kIndependent, SamplerKind::kStratified, SamplerKind::kLatinHypercube, SamplerKind::kSobol}) {
    SCOPED_TRACE(sampler_name(kind));
    Scene scene = parse_scene_json(kScene, "d.json");
    scene.settings.sampler = kind;
    scene.prepare();
    Film whole = render_range(scene, 0, 6, 2);
    const PixelBounds b{7, 29, 3, 17};
    Film crop(b.width(), b.height());
    crop.set_window(b.x0, b.y0, scene.settings.width, scene.settings.height);
    RenderOptions opt;
    opt.sample_end = 6;
    opt.tile_size = 5;  // tiles that do not line up with the whole image's
    render(scene, crop, opt);
    int differ = 0, unlike_the_corner = 0;
    for (int y = 0; y < b.height(); ++y)
      for (int x = 0; x < b.width(); ++x) {
        const FilmPixel &p = crop.at(x, y), &q = whole.at(b.x0 + x, b.y0 + y);
        differ += p.count != q.count || p.sum[0].v != q.sum[0].v || p.sum[1].v != q.sum[1].v || p.sum[2].v != q.sum[2].v ||
                  p.sum_sq.v != q.sum_sq.v;
        unlike_the_corner += p.sum[1].v != whole.at(x, y).sum[1].v;
      }
    EXPECT_EQ(differ, 0);
    // And the crop is not the image's top-left corner (whose upper rows see only the sky).
    EXPECT_GT(unlike_the_corner, b.width() * b.height() / 4);
  }
}

TEST(ExactSum, OrderIndependent) {
  Pcg32 rng(4, 4);
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(std::ldexp(double(rng.next_float()), int(rng.next_below(60)) - 30));
  ExactSum a, b;
  for (double x : v) a.add(x);
  for (auto it = v.rbegin(); it != v.rend(); ++it) b.add(*it);
  EXPECT_EQ(a.v, b.v);
  double naive = 0;
  for (double x : v) naive += x;
  EXPECT_NEAR(a.value(), naive, 1e-9 * std::fabs(naive));
}

}  // namespace
}  // namespace tray
