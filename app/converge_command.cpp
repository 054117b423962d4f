#include "converge_command.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "compare_command.h"
#include "convergence_plot.h"
#include "core/error.h"
#include "filters/denoiser.h"
#include "filters/image_metrics.h"
#include "io/atomic_file.h"
#include "io/scene_json.h"
#include "io/mesh_preview.h"
#include "io/scene_pbrt.h"
#include "render/aov_images.h"
#include "render/renderer.h"
#include "exit_status.h"

namespace tray {

namespace {

// Seconds on the wall clock, or of CPU time used by the whole process (every thread), which
// other processes on a shared machine do not inflate.
double now(bool cpu_time) {
  if (cpu_time) return double(std::clock()) / CLOCKS_PER_SEC;
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void write_text(const std::string& path, const std::string& text) {
  std::string tmp = temp_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) {
      discard_file(tmp);
      throw std::runtime_error(fmt::format("{}: cannot write", path));
    }
  }
  commit_file(tmp, path);
}

struct Row {
  std::string sampler, denoiser;
  int spp;
  double seconds, relmse, rmse;
};

void check_folder(const std::string& path) {
  auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw InputError(fmt::format("{}: error: the folder {} does not exist", path, dir.string()));
}

std::string csv_text(const std::vector<Row>& rows) {
  std::string s = "sampler,denoiser,spp,seconds,relmse,rmse\n";
  for (const Row& r : rows) s += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g}\n", r.sampler, r.denoiser, r.spp, r.seconds, r.relmse, r.rmse);
  return s;
}

struct Measurement {
  double seconds;  // rendering and filtering
  ImageMetrics metrics;
};

// Renders the scene at its settings' sample count and applies each denoiser, `repeat` times;
// the time of each is the fastest of the repeats (renders are deterministic, so the images are
// the same each time), which keeps other work on a shared machine out of the comparison.
std::vector<Measurement> measure(const Scene& scene, const std::vector<Denoiser>& denoisers, const Image& reference,
                                 int threads, int repeat, bool cpu_time) {
  const int w = scene.settings.width, h = scene.settings.height;
  // The accounts cost a little on every sample; they are kept only when a filter reads them,
  // and then the unfiltered rows pay for them too.
  bool need_aovs = std::any_of(denoisers.begin(), denoisers.end(), [](Denoiser d) { return d != Denoiser::kNone; });
  std::vector<Measurement> out(denoisers.size(), Measurement{std::numeric_limits<double>::infinity(), {}});
  for (int r = 0; r < repeat; ++r) {
    Film film(w, h);
    AovFilm aov_film(need_aovs ? w : 0, need_aovs ? h : 0);
    RenderOptions opt;
    opt.threads = threads;
    opt.sample_end = uint64_t(scene.settings.spp);
    opt.aovs = need_aovs ? &aov_film : nullptr;
    double start = now(cpu_time);
    render(scene, film, opt);
    AovImages aovs;
    if (need_aovs) {
      aovs = make_aov_images(film, aov_film);
    } else {
      aovs.width = w;
      aovs.height = h;
      aovs.beauty = film.mean_rgb();
    }
    double render_seconds = now(cpu_time) - start;
    for (size_t j = 0; j < denoisers.size(); ++j) {
      double filter_start = now(cpu_time);
      Image image{w, h, denoise(denoisers[j], aovs)};
      out[j].seconds = std::min(out[j].seconds, render_seconds + now(cpu_time) - filter_start);
      if (r == 0) out[j].metrics = compare_images(image, reference);
    }
  }
  return out;
}

// 1, 2, 4, ... up to max_spp, and max_spp itself.
std::vector<int> sample_counts(int max_spp) {
  std::vector<int> v;
  for (long s = 1; s <= max_spp; s *= 2) v.push_back(int(s));
  if (v.back() != max_spp) v.push_back(max_spp);
  return v;
}

}  // namespace

int run_converge(const ConvergeArgs& args) {
  return exit_status_of([&] {
    if (args.max_spp < 1 || args.max_spp > (1 << 24)) throw InputError("--max-spp: expected 1 to 2^24");
    if (args.repeat < 1 || args.repeat > 1000) throw InputError("--repeat: expected 1 to 1000");
    std::vector<SamplerKind> samplers;
    std::vector<Denoiser> denoisers;
    for (const auto& s : args.samplers) {
      try {
        samplers.push_back(parse_sampler_kind(s));
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--sampler: ") + e.what());
      }
    }
    for (const auto& d : args.denoisers) {
      try {
        denoisers.push_back(parse_denoiser(d));
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--denoise: ") + e.what());
      }
    }
    if (samplers.empty() || denoisers.empty()) throw InputError("tray converge: no sampler or no denoiser given");
    if (args.csv) check_folder(*args.csv);
    if (args.plot) check_folder(*args.plot);

    if (args.up && !is_mesh_file(args.scene))
      throw InputError(fmt::format("--up: only for a mesh rendered on its own (.obj, .ply, .ply.gz); {} is a scene, which says where up is", args.scene));
    Image reference = read_any_image(args.reference);
    Scene scene = is_pbrt_scene(args.scene)   ? load_scene_pbrt(args.scene)
                  : is_mesh_file(args.scene) ? mesh_preview_scene(args.scene, nullptr, args.up.value_or("y"))
                                             : load_scene_json(args.scene);
    scene.settings.width = reference.width;
    scene.settings.height = reference.height;
    // The reference is the whole image: so are the renders measured against it.
    if (scene.settings.pixel_bounds || scene.settings.crop_window != std::array<double, 4>{0, 1, 0, 1}) {
      if (!args.quiet) fmt::print(stderr, "tray: {}: converge renders the whole image; the scene's crop is not used\n", args.scene);
      scene.settings.pixel_bounds.reset();
      scene.settings.crop_window = {0, 1, 0, 1};
    }
    scene.prepare();
    const int w = reference.width, h = reference.height;

    if (!args.quiet) fmt::print(stderr, "tray: {}x{}, reference {}\n", w, h, args.reference);
    fmt::print("{:<12} {:<8} {:>6} {:>10} {:>12} {:>12}\n", "sampler", "denoiser", "spp", "seconds", "relmse", "rmse");
    std::vector<Row> rows;
    for (SamplerKind kind : samplers) {
      scene.settings.sampler = kind;
      for (int spp : sample_counts(args.max_spp)) {
        // Samplers stratify over the render's whole sample count: each count is a fresh render.
        scene.settings.spp = spp;
        std::vector<Measurement> ms = measure(scene, denoisers, reference, args.threads.value_or(0), args.repeat, args.cpu_time);
        for (size_t j = 0; j < denoisers.size(); ++j) {
          rows.push_back({sampler_name(kind), denoiser_name(denoisers[j]), spp, ms[j].seconds, ms[j].metrics.relmse, ms[j].metrics.rmse});
          const Row& r = rows.back();
          fmt::print("{:<12} {:<8} {:>6} {:>10.4f} {:>12.5e} {:>12.5e}\n", r.sampler, r.denoiser, r.spp, r.seconds, r.relmse, r.rmse);
          std::fflush(stdout);
        }
      }
    }

    if (args.csv) {
      write_text(*args.csv, csv_text(rows));
      if (!args.quiet) fmt::print(stderr, "tray: wrote {}\n", *args.csv);
    }
    if (args.plot) {
      std::vector<PlotSeries> series;
      for (size_t i = 0; i < samplers.size(); ++i)
        for (size_t j = 0; j < denoisers.size(); ++j) {
          PlotSeries s{fmt::format("{} + {}", sampler_name(samplers[i]), denoiser_name(denoisers[j])), int(i), int(j), {}};
          for (const Row& r : rows)
            if (r.sampler == sampler_name(samplers[i]) && r.denoiser == denoiser_name(denoisers[j]))
              s.points.push_back({r.seconds, r.relmse});
          series.push_back(std::move(s));
        }
      std::string title = fmt::format("{} ({}x{}): relMSE against {}", std::filesystem::path(args.scene).filename().string(),
                                      w, h, std::filesystem::path(args.reference).filename().string());
      write_text(*args.plot, loglog_svg(series, title, args.cpu_time ? "CPU time (s)" : "render time (s)", "relMSE"));
      if (!args.quiet) fmt::print(stderr, "tray: wrote {}\n", *args.plot);
    }
    return 0;
  });
}

}  // namespace tray
