// Renders the Cornell box (scenes/cornell-box.json) at 512x512 and reports samples/s and
// Mrays/s, the median of several runs.
//   tray-bench-render [--spp N] [--threads N] [--runs N] [--scene FILE] [--size N]
// --size renders N x N pixels instead (for profiling at the full sample count).
#include <fmt/core.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "io/scene_json.h"
#include "render/renderer.h"

int main(int argc, char** argv) {
  int spp = 100, threads = 2, runs = 3, size = 512;
  std::string scene_path = std::string(TRAY_SOURCE_DIR) + "/scenes/cornell-box.json";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--spp")) spp = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--scene")) scene_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--size")) size = std::max(1, std::atoi(argv[i + 1]));
  }
  tray::Scene scene = tray::load_scene_json(scene_path);
  scene.settings.width = scene.settings.height = size;
  scene.settings.spp = spp;
  scene.prepare();
  std::vector<double> secs;
  uint64_t rays = 0;
  for (int r = 0; r < runs; ++r) {
    tray::Film film(size, size);
    tray::RenderOptions opt;
    opt.threads = threads;
    opt.sample_end = uint64_t(spp);
    tray::RenderStats st = tray::render(scene, film, opt);
    secs.push_back(st.seconds);
    rays = st.rays;
    fmt::print("run {}: {:.3f} s\n", r + 1, st.seconds);
  }
  std::sort(secs.begin(), secs.end());
  double med = secs[secs.size() / 2];
  double samples = double(size) * size * spp;
  fmt::print("cornell-box {}x{} {} spp, {} threads: median {:.3f} s, {:.2f} M samples/s, {:.1f} Mrays/s ({:.1f} M rays)\n",
             size, size, spp, threads, med, samples / med * 1e-6, double(rays) / med * 1e-6, double(rays) * 1e-6);
  fmt::print("{{\"scene\":\"cornell-box\",\"spp\":{},\"threads\":{},\"median_seconds\":{:.4f},\"samples_per_second\":{:.0f},\"mrays_per_second\":{:.2f}}}\n",
             spp, threads, med, samples / med, double(rays) / med * 1e-6);
}
