// Helpers shared by the tests: rendering a scene given as JSON text, running the tray binary,
// temporary folders, and simple statistics.
#pragma once
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "integrators/path.h"
#include "io/scene_json.h"
#include "render/film.h"
#include "render/renderer.h"

namespace tray::test {

// Parses, prepares and renders a scene given as JSON text with its own settings.
inline Film render_json(const std::string& json, int threads = 0, Scene* out_scene = nullptr) {
  Scene scene = parse_scene_json(json, "test.json");
  scene.prepare();
  Film film(scene.settings.width, scene.settings.height);
  RenderOptions opt;
  opt.threads = threads;
  opt.sample_end = uint64_t(scene.settings.spp);
  render(scene, film, opt);
  if (out_scene) *out_scene = std::move(scene), out_scene->prepare();
  return film;
}

// Prepares `scene` for size x size pixels and renders it with spp samples a pixel.
inline Film render_square(Scene& scene, int size, uint64_t spp, RenderStats* stats = nullptr) {
  scene.settings.width = scene.settings.height = size;
  scene.prepare();
  Film film(size, size);
  RenderOptions opt;
  opt.sample_end = spp;
  RenderStats st = render(scene, film, opt);
  if (stats) *stats = st;
  return film;
}

inline double pixel_mean(const Film& f, int x, int y, int c) {
  const FilmPixel& p = f.at(x, y);
  return p.count ? p.sum[c].value() / double(p.count) : 0.0;
}

// The folders temp_dir made, removed when the test program exits (kept when
// TRAY_KEEP_TEST_FILES is set, to look at what a failing test wrote).
class TempDirs {
 public:
  ~TempDirs() {
    if (std::getenv("TRAY_KEEP_TEST_FILES")) return;
    std::error_code ec;
    for (const auto& p : m_paths) std::filesystem::remove_all(p, ec);
  }
  void add(const std::filesystem::path& p) {
    for (const auto& q : m_paths)
      if (q == p) return;
    m_paths.push_back(p);
  }

 private:
  std::vector<std::filesystem::path> m_paths;
};
inline TempDirs& temp_dirs() {
  static TempDirs dirs;
  return dirs;
}

// A fresh, empty folder under the system's temporary folder.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("tray-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  temp_dirs().add(p);
  return p;
}

struct CommandResult {
  int status;
  std::string output;  // stdout and stderr together
};

// Runs a shell command, capturing its output and exit status.
inline CommandResult run(const std::string& cmd) {
  auto out = temp_dir("cmd") / "output.txt";
  int rc = std::system((cmd + " > '" + out.string() + "' 2>&1").c_str());
  CommandResult r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ""};
  if (FILE* f = std::fopen(out.c_str(), "rb")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) r.output.append(buf, n);
    std::fclose(f);
  }
  return r;
}

inline std::string tray_binary() { return TRAY_BINARY; }

// The message of the InputError that f() throws, or "" when it throws none.
template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The mean of f(x, y) and of its square over pixel (px, py), from a grid x grid of points: the
// expected value of a box-filtered pixel whose radiance f has no noise but the jitter of its
// camera rays, and that jitter's variance (mean2 - mean^2).
struct PixelMoments {
  double mean, mean2;
};
template <typename F>
PixelMoments pixel_moments(F f, int px, int py, int grid = 12) {
  double s = 0, s2 = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      double v = f(float(px) + (float(i) + 0.5f) / float(grid), float(py) + (float(j) + 0.5f) / float(grid));
      s += v;
      s2 += v * v;
    }
  const double n = double(grid) * grid;
  return {s / n, s2 / n};
}

// Mean and standard error of the mean of a list of values.
struct MeanSe {
  double mean, se;
};
inline MeanSe mean_se(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  double s2 = 0;
  for (double x : v) s2 += (x - m) * (x - m);
  s2 /= double(v.size() - 1);
  return {m, std::sqrt(s2 / double(v.size()))};
}

// The accounts of one sample of an integrator li (path_li, volpath_li, ...) for the camera ray
// through film position (fx, fy), in pixels, of the JSON scene.
template <typename Li>
PathAovs camera_ray_aovs(const std::string& json, float fx, float fy, Li li) {
  Scene scene = parse_scene_json(json, "test.json");
  scene.prepare();
  IndependentSampler sampler(1);
  sampler.start_pixel_sample(uint32_t(fx), uint32_t(fy), 0);
  PathStats stats;
  PathAovs aov;
  li(scene, scene.camera.generate_ray(fx, fy, Vec2(0.5f, 0.5f)), sampler, stats, &aov);
  return aov;
}

}  // namespace tray::test
