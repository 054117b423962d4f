// Filtered renders: an orthographic view of a straight edge between an emitter of radiance 1 and
// the black beyond it gives, in every pixel, the normalised filter's integral over the part
// of its support that sees the emitter; the box of one pixel is the image as before; crops and
// thread counts keep the bits.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <cmath>

#include "test_util.h"

namespace tray {
namespace {

// One unit a pixel: the image spans x in [-8, 8]; the emitter covers x < 0.3.
std::string edge_scene(const std::string& filter, int spp, const std::string& sampler = "independent") {
  return fmt::format(R"({{
  "render": {{"resolution": [16, 4], "spp": {}, "max_depth": 1, "sampler": "{}", "filter": {}}},
  "camera": {{"type": "orthographic", "view_size": 4, "look_at": {{"eye": [0, 0, 5], "target": [0, 0, 0]}}}},
  "shapes": [{{"type": "quad", "corner": [-100, -100, 0], "edge_u": [100.3, 0, 0], "edge_v": [0, 200, 0],
              "emission": {{"radiance": 1}}}}]
}})", spp, sampler, filter);
}

TEST(FilteredRender, AnEdgeIsTheFiltersIntegral) {
  const char* filters[] = {R"("box")", R"({"type": "box", "radius": 1.25})", R"("triangle")", R"("gaussian")",
                           R"({"type": "gaussian", "radius": [3, 1], "sigma": 1})", R"("mitchell")", R"("lanczos")"};
  for (const char* f : filters) {
    SCOPED_TRACE(f);
    const int spp = 4096;
    Scene scene;
    Film film = test::render_json(edge_scene(f, spp), 0, &scene);
    const FilterDesc& d = scene.settings.filter;
    const PixelFilter filter(d);
    for (int x = 0; x < 16; ++x) {
      // The emitter is seen where the pixel's centre plus the offset lies left of 0.3.
      const double centre = x + 0.5 - 8, edge = 0.3 - centre;
      // normalized(o, 0) is the x axis' normalised filter times the y axis' at 0: the ratio of
      // its integral over the seen part to its whole integral is the x axis' alone.
      const int steps = 20000;
      const double h = 2.0 * d.radius.x / steps;
      double seen = 0, all = 0;
      for (int i = 0; i < steps; ++i) {
        double o = -d.radius.x + (i + 0.5) * h, v = filter.normalized(Vec2(float(o), 0)) * h;
        all += v;
        if (o < edge) seen += v;
      }
      const double expected = seen / all;
      for (int y = 0; y < 4; ++y) {
        const FilmPixel& p = film.at(x, y);
        ASSERT_EQ(p.count, uint64_t(spp));
        const double mean = p.sum[1].value() / spp;
        // The samples' own variance (the luminance of a grey sample is its value).
        const double var = std::max(0.0, p.sum_sq.value() / spp - mean * mean);
        EXPECT_NEAR(mean, expected, 5 * std::sqrt(var / spp) + 1e-5) << "pixel " << x << ", " << y;
      }
    }
  }
}

// The default filter is the box of one pixel, whose image has the bits of a render that names
// it; a wider filter softens the edge into the pixels beside it.
TEST(FilteredRender, TheBoxOfOnePixelIsTheDefault) {
  std::string plain = edge_scene(R"("box")", 16, "sobol");
  plain.replace(plain.find(R"(, "filter": "box")"), 17, "");
  Film a = test::render_json(plain), b = test::render_json(edge_scene(R"("box")", 16, "sobol"));
  Film g = test::render_json(edge_scene(R"("triangle")", 64, "sobol"));
  for (size_t i = 0; i < a.pixels().size(); ++i) EXPECT_EQ(a.pixels()[i].sum[0].v, b.pixels()[i].sum[0].v) << i;
  EXPECT_EQ(test::pixel_mean(a, 7, 0, 0), 1.0);
  EXPECT_LT(test::pixel_mean(g, 7, 0, 0), 0.9);  // 0.82: the triangle's mass within 0.8 of its centre
  EXPECT_EQ(test::pixel_mean(a, 9, 0, 0), 0.0);
  EXPECT_GT(test::pixel_mean(g, 9, 0, 0), 0.04);  // 0.08: its mass beyond 1.2
}

// Filtered samples still belong to their pixel: one and two threads, and a crop, give the bits of
// the whole render.
TEST(FilteredRender, ThreadsAndCropsKeepTheBits) {
  Scene scene = parse_scene_json(edge_scene(R"("mitchell")", 8, "sobol"), "f.json");
  scene.prepare();
  auto render_film = [&](int threads, PixelBounds b) {
    Film film(b.width(), b.height());
    film.set_window(b.x0, b.y0, 16, 4);
    RenderOptions opt;
    opt.threads = threads;
    opt.sample_end = 8;
    render(scene, film, opt);
    return film;
  };
  Film one = render_film(1, {0, 16, 0, 4}), two = render_film(2, {0, 16, 0, 4}), crop = render_film(2, {6, 11, 1, 3});
  for (size_t i = 0; i < one.pixels().size(); ++i) EXPECT_EQ(one.pixels()[i].sum[0].v, two.pixels()[i].sum[0].v) << i;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(crop.at(x, y).sum[0].v, one.at(6 + x, 1 + y).sum[0].v) << x << ", " << y;
}

}  // namespace
}  // namespace tray
