#include "render/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

#include "integrators/ambient_occlusion.h"
#include "integrators/path.h"
#include "integrators/volpath.h"

namespace tray {

double pixel_relative_error(const FilmPixel& p) {
  if (p.count < 2) return kInfinity;
  double n = double(p.count);
  double mean = (p.sum[0].value() * 0.2126 + p.sum[1].value() * 0.7152 + p.sum[2].value() * 0.0722) / n;
  double var = std::max(0.0, (p.sum_sq.value() - n * mean * mean) / (n - 1));
  return std::sqrt(var / n) / (std::fabs(mean) + 1e-3);
}

RenderStats render(const Scene& scene, Film& film, const RenderOptions& opt, RenderProgress* progress) {
  auto start = std::chrono::steady_clock::now();
  const int w = film.width(), h = film.height(), ts = opt.tile_size;
  const int fx = film.x0(), fy = film.y0();  // the film's place in the image
  const PixelFilter& filter = scene.pixel_filter;
  const bool filter_box = filter.is_pixel_box();
  const bool volumetric = scene.volumetric;
  const bool occlusion = scene.settings.integrator == RenderSettings::Integrator::kAmbientOcclusion;
  const int tiles_x = (w + ts - 1) / ts, tiles_y = (h + ts - 1) / ts;
  std::atomic<uint64_t> rays{0}, rejected{0}, samples{0};

  auto render_tile = [&](int tile) {
    if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
    int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
    int x1 = std::min(x0 + ts, w), y1 = std::min(y0 + ts, h);
    Sampler sampler_variant = make_sampler(scene.settings.sampler, scene.settings.seed, uint32_t(scene.settings.spp));
    PathStats stats;
    uint64_t bad = 0, n = 0;
    std::visit(
        [&](auto& sampler) {
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
              if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
              if (opt.noise_threshold > 0) {
                const FilmPixel& p = film.at(x, y);
                if (p.count >= kMinAdaptiveSamples && pixel_relative_error(p) < opt.noise_threshold) continue;
              }
              for (uint64_t s = opt.sample_begin + film.at(x, y).count; s < opt.sample_end; ++s) {
                sampler.start_pixel_sample(uint32_t(fx + x), uint32_t(fy + y), s);
                Vec2 u_pixel = sampler.get_2d();
                Vec2 u_lens = sampler.get_2d();
                // The box of one pixel jitters within it; other filters place the sample by
                // their own density around the pixel's centre and weigh it.
                Vec2 film_pos(float(fx + x) + u_pixel.x, float(fy + y) + u_pixel.y);
                float weight = 1;
                if (!filter_box) {
                  PixelFilter::Sample fs = filter.sample(u_pixel);
                  film_pos = Vec2(float(fx + x) + 0.5f + fs.offset.x, float(fy + y) + 0.5f + fs.offset.y);
                  weight = fs.weight;
                }
                float camera_weight;
                Ray ray = scene.camera.generate_ray(film_pos.x, film_pos.y, u_lens, camera_weight);
                PathAovs aov;
                PathAovs* aovs = opt.aovs ? &aov : nullptr;
                Rgb L(0.0f);
                // A ray that a realistic camera's lens blocks brings no light (and counts).
                if (camera_weight > 0)
                  L = occlusion    ? ambient_occlusion_li(scene, ray, sampler, stats, aovs)
                      : volumetric ? volpath_li(scene, ray, sampler, stats, aovs)
                                   : path_li(scene, ray, sampler, stats, aovs);
                if (camera_weight != 1) weight *= camera_weight;
                ++n;
                if (!L.is_finite()) {
                  ++bad;  // dropped and counted: the sample counts as taken, with no radiance
                  film.at(x, y).count++;
                  continue;
                }
                if (weight != 1) {
                  L = L * weight;
                  // The accounts of radiance add up to the image: they are weighed alike.
                  aov.emitted = aov.emitted * weight;
                  aov.direct = aov.direct * weight;
                  aov.indirect = aov.indirect * weight;
                  aov.diffuse2 = aov.diffuse2 * weight;
                }
                film.add_sample(x, y, L);
                if (opt.aovs) opt.aovs->add(x, y, aov);
              }
            }
        },
        sampler_variant);
    rays += stats.rays;
    rejected += bad;
    samples += n;
    if (progress) {
      progress->samples_done += n;
      progress->rays += stats.rays;
    }
  };

  tbb::task_arena arena(opt.threads > 0 ? opt.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t != r.end(); ++t) render_tile(t);
    });
  });

  RenderStats st;
  st.rays = rays;
  st.rejected = rejected;
  st.samples = samples;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return st;
}

}  // namespace tray
