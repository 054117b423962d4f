#include "render_command.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

#include "core/error.h"
#include "core/rng.h"
#include "filters/denoiser.h"
#include "io/aov_io.h"
#include "io/film_io.h"
#include "io/image_io.h"
#include "io/scene_json.h"
#include "io/mesh_preview.h"
#include "io/scene_pbrt.h"
#include "progress_bar.h"
#include "render/renderer.h"
#include "signals.h"
#include "exit_status.h"

namespace fs = std::filesystem;

namespace tray {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void parse_resolution(const std::string& s, int& w, int& h) {
  size_t x = s.find('x');
  if (x == std::string::npos) throw InputError("--resolution: expected WxH, for example 640x480");
  try {
    size_t n1, n2;
    long a = std::stol(s.substr(0, x), &n1), b = std::stol(s.substr(x + 1), &n2);
    if (n1 != x || n2 != s.size() - x - 1) throw std::invalid_argument(s);
    if (a < 1 || b < 1 || a > 16384 || b > 16384 || a * b > (1l << 27))
      throw InputError(fmt::format("--resolution: {} is out of range (1..16384 per side, at most 2^27 pixels)", s));
    w = int(a);
    h = int(b);
  } catch (const std::logic_error&) {
    throw InputError("--resolution: expected WxH, for example 640x480");
  }
}

// "x0,x1,y0,y1": four numbers (integers when `integers`), x0 < x1 and y0 < y1.
std::array<double, 4> parse_window(const std::string& s, const char* what, bool integers) {
  std::array<double, 4> v{};
  const std::string usage = integers ? "expected x0,x1,y0,y1 in pixels, for example 0,256,128,384"
                                     : "expected x0,x1,y0,y1 in fractions of the image, for example 0.25,0.75,0,0.5";
  size_t pos = 0;
  for (int k = 0; k < 4; ++k) {
    size_t comma = k < 3 ? s.find(',', pos) : s.size();
    if (comma == std::string::npos) throw InputError(fmt::format("{}: {}", what, usage));
    std::string part = s.substr(pos, comma - pos);
    try {
      size_t n;
      if (integers) {
        long x = std::stol(part, &n);
        if (x < 0 || x > 16384) throw InputError(fmt::format("{}: {} is out of range (0..16384)", what, part));
        v[k] = double(x);
      } else {
        v[k] = std::stod(part, &n);
        if (!(v[k] >= 0 && v[k] <= 1)) throw InputError(fmt::format("{}: {} is not a fraction of the image in [0, 1]", what, part));
      }
      if (n != part.size()) throw std::invalid_argument(part);
    } catch (const std::logic_error&) {
      throw InputError(fmt::format("{}: {}", what, usage));
    }
    pos = comma + 1;
  }
  if (!(v[0] < v[1] && v[2] < v[3])) throw InputError(fmt::format("{}: {} is empty (x0 < x1 and y0 < y1 are needed)", what, s));
  return v;
}

void parse_range(const std::string& s, uint64_t& a, uint64_t& b) {
  size_t c = s.find(':');
  try {
    if (c == std::string::npos) throw std::invalid_argument(s);
    size_t n1, n2;
    unsigned long long x = std::stoull(s.substr(0, c), &n1), y = std::stoull(s.substr(c + 1), &n2);
    if (n1 != c || n2 != s.size() - c - 1 || s[0] == '-' || s[c + 1] == '-') throw std::invalid_argument(s);
    if (x >= y || y > (1ull << 24)) throw InputError(fmt::format("--spp-range: {} must be A:B with 0 <= A < B <= 2^24", s));
    a = x;
    b = y;
  } catch (const std::logic_error&) {
    throw InputError("--spp-range: expected A:B, for example 0:64");
  }
}

// Fails early, before any rendering, when an output cannot be created.
void check_writable(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir)) throw std::runtime_error(fmt::format("{}: cannot write: the folder {} does not exist", path, dir.string()));
  if (::access(dir.c_str(), W_OK) != 0) throw std::runtime_error(fmt::format("{}: cannot write: the folder {} is not writable", path, dir.string()));
}

// A hash of what determines the image: the scene file's bytes and the settings that change it.
uint64_t scene_hash(const std::string& text, const RenderSettings& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  for (uint64_t v : {uint64_t(s.width), uint64_t(s.height), uint64_t(s.max_depth), uint64_t(s.rr_depth),
                     uint64_t(s.rr_probability * 1e6f), uint64_t(s.light_samples)})
    h = hash_combine(h, v);
  // A crop is not in it (films keep their window), so that crops of one image merge. A filter
  // other than the box of one pixel is (pbrt scenes without a PixelFilter have pbrt's
  // Gaussian, where their films of earlier versions of tray had the box).
  const FilterDesc& f = s.filter;
  if (!PixelFilter(f).is_pixel_box())
    for (float v : {float(int(f.kind)), f.radius.x, f.radius.y, f.sigma, f.b, f.c, f.tau}) {
      uint32_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = hash_combine(h, uint64_t(bits) + 0x66696c74ull);
    }
  return h;
}

// The command-line settings that a resumed render must use again, and (under mpirun) which
// rank of how many wrote the film.
std::string settings_json(const RenderArgs& a, const Distributed& dist) {
  nlohmann::json j = nlohmann::json::object();
  if (dist.active()) {
    j["rank"] = dist.rank;
    j["ranks"] = dist.size;
  }
  if (a.spp) j["spp"] = *a.spp;
  if (a.max_depth) j["max_depth"] = *a.max_depth;
  if (a.seed) j["seed"] = *a.seed;
  if (a.resolution) j["resolution"] = *a.resolution;
  if (a.crop_window) j["crop_window"] = *a.crop_window;
  if (a.pixel_bounds) j["pixel_bounds"] = *a.pixel_bounds;
  if (a.up) j["up"] = *a.up;
  if (a.accel) j["accel"] = *a.accel;
  if (a.sampler) j["sampler"] = *a.sampler;
  if (a.light_selection) j["light_selection"] = *a.light_selection;
  if (a.noise) j["noise"] = *a.noise;
  if (a.spp_range) j["spp_range"] = *a.spp_range;
  if (!a.outputs.empty()) j["outputs"] = a.outputs;
  if (a.aovs) j["aovs"] = *a.aovs;
  if (a.denoise) j["denoise"] = *a.denoise;
  if (a.exr_float32) j["exr_float"] = true;
  if (a.exposure) j["exposure"] = *a.exposure;
  if (a.tonemap) j["tonemap"] = *a.tonemap;
  if (a.color_space) j["color_space"] = *a.color_space;
  return j.dump();
}

void apply_settings_json(const std::string& text, RenderArgs& a, const std::string& file, Distributed& written_by) {
  try {
    auto j = nlohmann::json::parse(text);
    // The command line's limits hold for settings read back from a checkpoint too.
    auto integer = [&](const char* key, long long lo, long long hi) {
      const auto& v = j[key];
      if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi || (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(hi)))
        throw InputError(located(file, 0, fmt::format("the checkpoint's settings are damaged: {} {} is out of range [{}, {}]", key, v.dump(), lo, hi)));
      return int(v.get<long long>());
    };
    if (!a.spp && j.contains("spp")) a.spp = integer("spp", 1, 1 << 24);
    if (!a.max_depth && j.contains("max_depth")) a.max_depth = integer("max_depth", 0, 1024);
    if (!a.seed && j.contains("seed")) a.seed = j["seed"].get<uint64_t>();
    if (!a.resolution && j.contains("resolution")) a.resolution = j["resolution"].get<std::string>();
    if (!a.crop_window && !a.pixel_bounds) {
      if (j.contains("crop_window")) a.crop_window = j["crop_window"].get<std::string>();
      if (j.contains("pixel_bounds")) a.pixel_bounds = j["pixel_bounds"].get<std::string>();
    }
    if (!a.up && j.contains("up")) a.up = j["up"].get<std::string>();
    if (!a.accel && j.contains("accel")) a.accel = j["accel"].get<std::string>();
    if (!a.sampler && j.contains("sampler")) a.sampler = j["sampler"].get<std::string>();
    if (!a.light_selection && j.contains("light_selection")) a.light_selection = j["light_selection"].get<std::string>();
    if (!a.noise && j.contains("noise")) a.noise = j["noise"].get<double>();
    if (!a.spp_range && j.contains("spp_range")) a.spp_range = j["spp_range"].get<std::string>();
    if (a.outputs.empty() && j.contains("outputs")) a.outputs = j["outputs"].get<std::vector<std::string>>();
    if (!a.aovs && j.contains("aovs")) a.aovs = j["aovs"].get<std::string>();
    if (!a.denoise && j.contains("denoise")) a.denoise = j["denoise"].get<std::string>();
    if (j.contains("exr_float")) a.exr_float32 = a.exr_float32 || j["exr_float"].get<bool>();
    if (!a.exposure && j.contains("exposure")) a.exposure = j["exposure"].get<double>();
    if (!a.tonemap && j.contains("tonemap")) a.tonemap = j["tonemap"].get<std::string>();
    if (!a.color_space && j.contains("color_space")) a.color_space = j["color_space"].get<std::string>();
    if (j.contains("ranks")) {
      written_by.size = integer("ranks", 2, 1 << 24);
      written_by.rank = integer("rank", 0, written_by.size - 1);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception&) {
    throw InputError(located(file, 0, "the checkpoint's settings are damaged"));
  }
}

std::string default_checkpoint(const std::string& output) {
  fs::path p(output);
  return (p.parent_path() / (p.stem().string() + ".checkpoint.exr")).string();
}

// The image of a film's pixels, placed where the film lies in its image.
Image film_image(const Film& film, std::vector<float> rgb) {
  Image img{film.width(), film.height(), std::move(rgb)};
  if (film.is_crop() || film.x0() != 0 || film.y0() != 0) {
    img.x0 = film.x0();
    img.y0 = film.y0();
    img.full_width = film.full_width();
    img.full_height = film.full_height();
  }
  return img;
}

// A partial render's outputs are films (with the accounts when they are kept); a whole
// render's are images, filtered when a denoiser is given (the image as rendered then goes
// beside each output), and the accounts' layers when asked for.
void write_outputs(const std::vector<std::string>& outputs, const Film& film, const AovFilm* accounts,
                   const FilmInfo* partial, Denoiser denoiser, const std::optional<std::string>& aovs, bool exr_float32,
                   const Display& display) {
  if (partial) {
    for (const auto& o : outputs) write_film(o, film, *partial, accounts);
  } else if (denoiser != Denoiser::kNone) {
    AovImages layers = make_aov_images(film, *accounts);
    Image noisy = film_image(film, layers.beauty);
    Image filtered = film_image(film, denoise(denoiser, layers));
    for (const auto& o : outputs) {
      write_image(noisy_path(o), noisy, exr_float32, display);
      write_image(o, filtered, exr_float32, display);
    }
  } else {
    Image img = film_image(film, film.mean_rgb());
    for (const auto& o : outputs) write_image(o, img, exr_float32, display);
  }
  if (aovs) write_aovs(*aovs, make_aov_images(film, *accounts));
}

}  // namespace

Display display_of(std::optional<double> exposure, const std::optional<std::string>& tonemap, const std::optional<std::string>& color_space,
                   Display d) {
  if (color_space) {
    try {
      d.space = parse_output_space(*color_space);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--color-space: ") + e.what());
    }
  }
  if (exposure) {
    if (!(std::fabs(*exposure) <= 64)) throw InputError(fmt::format("--exposure: {} stops is out of range [-64, 64]", *exposure));
    d.exposure = float(*exposure);
  }
  if (tonemap) {
    try {
      d.curve = parse_tone_curve(*tonemap);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--tonemap: ") + e.what());
    }
  }
  return d;
}

namespace {

Denoiser denoiser_of(const std::optional<std::string>& name) {
  if (!name) return Denoiser::kNone;
  try {
    return parse_denoiser(*name);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--denoise: ") + e.what());
  }
}

// The accounts' file: its type, and (where it is written) that it can be.
void check_aovs_path(const std::optional<std::string>& aovs, bool writes) {
  if (!aovs) return;
  std::string ext = fs::path(*aovs).extension().string();
  if (ext != ".exr" && ext != ".pfm") throw InputError(fmt::format("{}: error: --aovs writes .exr or .pfm", *aovs));
  if (writes) check_writable(*aovs);
}

uint64_t min_count(const Film& f) {
  uint64_t m = ~0ull;
  for (const auto& p : f.pixels()) m = std::min(m, p.count);
  return f.pixels().empty() ? 0 : m;
}

uint64_t max_count(const Film& f) {
  uint64_t m = 0;
  for (const auto& p : f.pixels()) m = std::max(m, p.count);
  return m;
}

}  // namespace

double parse_duration(const std::string& s, const std::string& what) {
  try {
    size_t n;
    double v = std::stod(s, &n);
    std::string unit = s.substr(n);
    double scale = unit.empty() || unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : -1;
    if (scale < 0 || !(v > 0) || !std::isfinite(v)) throw std::invalid_argument(s);
    return v * scale;
  } catch (const std::logic_error&) {
    throw InputError(fmt::format("{}: expected a duration such as 90s, 5m or 1h, not \"{}\"", what, s));
  }
}

int run_render(const RenderArgs& args_in, const Distributed& dist) {
  RenderArgs args = args_in;
  // From the start, so that a signal during loading is handled too.
  RenderProgress progress;
  install_interrupt_handlers(&progress.cancel);
  // Under mpirun, a rank that fails while setting up tells the others at the one collective
  // call of the set-up (agree_to_start); one that fails while the others render stops them all.
  enum class Phase { kSetup, kRendering, kDone } phase = Phase::kSetup;
  // Prints the message (none: another rank says why), except on the ranks other than 0 when
  // rank 0 failed its set-up with the same message: an error common to all is said once.
  auto fail = [&](int status, const std::string& message = "") {
    remove_interrupt_handlers();
    bool said_by_rank0 = false;
    if (dist.active() && phase == Phase::kSetup)
      agree_to_start(dist, false, 0, std::hash<std::string>{}(message) | 1, &said_by_rank0);
    if (!message.empty() && !(dist.rank != 0 && said_by_rank0)) fmt::print(stderr, "{}\n", message);
    if (dist.active() && phase == Phase::kRendering) abort_all_ranks(status);
    return status;
  };
  try {
    // A resumed render takes its scene and settings from the checkpoint; under mpirun each rank
    // resumes its own file of the set the ranks wrote.
    Film film;
    AovFilm aov_film;
    FilmInfo resumed;
    bool resuming = args.resume.has_value();
    const std::string resume_file = resuming && dist.active() ? rank_file(*args.resume, dist.rank) : args.resume.value_or("");
    // One rank's file named instead of the set's: say which name to give.
    if (resuming && dist.active() && !rank_set_of(*args.resume).empty())
      throw InputError(located(*args.resume, 0, "under mpirun, --resume takes the name of the set of checkpoints: " + rank_set_of(*args.resume)));
    if (resuming) {
      film = read_film(resume_file, resumed, &aov_film);
      if (args.scene.empty()) args.scene = resumed.scene;
      Distributed written_by;
      apply_settings_json(resumed.settings, args, resume_file, written_by);
      if (written_by.size != dist.size || written_by.rank != dist.rank) {
        const std::string set = rank_set_of(resume_file), base = set.empty() ? resume_file : set;
        throw InputError(located(resume_file, 0,
                                 written_by.size == 1 ? "the checkpoint is of a render on one process: resume it without mpirun"
                                 : fmt::format("the checkpoint is rank {}'s of a render on {} MPI ranks: resume the set with mpirun -np {} tray render --resume {}",
                                               written_by.rank, written_by.size, written_by.size, base)));
      }
    }
    if (args.scene.empty()) throw InputError("tray render: no scene file given");

    std::vector<std::string> outputs = args.outputs;
    bool partial = args.spp_range.has_value();
    for (const auto& o : outputs) {
      if (image_format_for(o) != ImageFormat::kExr && partial)
        throw InputError(fmt::format("{}: error: a partial render (--spp-range) is written as .exr", o));
    }

    const auto load_start = Clock::now();  // reading the scene and building its accelerator
    std::string text;  // identifies the scene for checkpoints: its file and every file it includes
    Scene scene;
    if (args.up && !is_mesh_file(args.scene))
      throw InputError(fmt::format("--up: only for a mesh rendered on its own (.obj, .ply, .ply.gz); {} is a scene, which says where up is", args.scene));
    if (is_pbrt_scene(args.scene)) {
      scene = load_scene_pbrt(args.scene, &text);
    } else if (is_mesh_file(args.scene)) {
      scene = mesh_preview_scene(args.scene, &text, args.up.value_or("y"));
      fmt::print(stderr, "tray: {} is a mesh, shown in a default scene (a floor, a sky and a sun; its {} axis up{})\n", args.scene,
                 args.up.value_or("y"), args.up ? "" : ", --up to change");
    } else {
      text = read_text_file(args.scene);
      scene = parse_scene_json(text, args.scene);
    }
    RenderSettings& s = scene.settings;
    // Without -o: the image the scene names (a pbrt film's filename), else the scene's name
    // with .exr. A partial render is a film, always .exr.
    if (outputs.empty())
      outputs.push_back(!s.output.empty() && !partial ? s.output : fs::path(args.scene).stem().string() + ".exr");
    if (args.spp) s.spp = *args.spp;
    if (args.max_depth) s.max_depth = *args.max_depth;
    if (args.seed) s.seed = *args.seed;
    if (args.resolution) parse_resolution(*args.resolution, s.width, s.height);
    if (args.crop_window && args.pixel_bounds) throw InputError("tray render: give --crop-window or --pixel-bounds, not both");
    if (args.crop_window) {
      s.crop_window = parse_window(*args.crop_window, "--crop-window", false);
      s.pixel_bounds.reset();
    }
    if (args.pixel_bounds) {
      auto v = parse_window(*args.pixel_bounds, "--pixel-bounds", true);
      s.pixel_bounds = PixelBounds{int(v[0]), int(v[1]), int(v[2]), int(v[3])};
    }
    PixelBounds bounds;
    try {
      bounds = render_bounds(s);
    } catch (const InputError& e) {
      // Named after where the crop came from: the command line or the scene.
      if (args.pixel_bounds || args.crop_window) throw InputError(fmt::format("{}: {}", args.pixel_bounds ? "--pixel-bounds" : "--crop-window", e.what()));
      throw InputError(fmt::format("{}: error: {}", args.scene, e.what()));
    }
    if (args.accel) {
      try {
        s.accel = parse_accel_kind(*args.accel);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--accel: ") + e.what());
      }
    }
    if (args.sampler) {
      try {
        s.sampler = parse_sampler_kind(*args.sampler);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--sampler: ") + e.what());
      }
    }
    if (args.light_selection) {
      try {
        s.light_selection = parse_light_selection(*args.light_selection);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--light-selection: ") + e.what());
      }
    }
    uint64_t begin = 0, end = uint64_t(s.spp);
    if (partial) {
      parse_range(*args.spp_range, begin, end);
      // Samplers stratify over the full render's spp: the parts must lie within it.
      if (end > uint64_t(s.spp))
        throw InputError(fmt::format("--spp-range: {} goes past the render's {} samples per pixel (set --spp to the total)", *args.spp_range, s.spp));
    }
    double time_budget = args.time_budget ? parse_duration(*args.time_budget, "--time") : 0;
    // The budget decides, up to 2^24 samples; under mpirun the ranks split the scene's
    // samples per pixel (so that a resumed render's blocks are the same), and the budget stops
    // them sooner or the samples do.
    if (time_budget > 0 && !args.spp && !dist.active()) end = begin + (1ull << 24);
    // Under mpirun, this rank's block of the sample indices.
    uint64_t rank_begin = begin, rank_end = end;
    if (dist.active()) split_samples(begin, end, dist.rank, dist.size, rank_begin, rank_end);
    double ckpt_every = args.checkpoint_every ? parse_duration(*args.checkpoint_every, "--checkpoint-every") : 60;
    double preview_every = args.preview_every ? parse_duration(*args.preview_every, "--preview-every") : 0;

    check_aovs_path(args.aovs, dist.rank == 0);  // rank 0 writes every output
    const Denoiser denoiser = denoiser_of(args.denoise);
    const Display display = display_of(args.exposure, args.tonemap, args.color_space, s.display);
    if (denoiser != Denoiser::kNone && partial)
      throw InputError("--denoise: a partial render (--spp-range) is filtered when its parts are merged: tray merge --denoise");
    // The separate accounts are kept when they are written or filtered, and in every film the
    // render writes (checkpoints, partial films), so that resumed and merged renders have them.
    const bool accounts = args.aovs || denoiser != Denoiser::kNone || (resuming && resumed.accounts);
    if (resuming && accounts && !resumed.accounts)
      throw InputError(located(resume_file, 0, "the checkpoint keeps no separate accounts (it was rendered without --aovs or --denoise); resume it without them"));
    // A rank's films (checkpoints, partial films) cover its own block.
    FilmInfo info{args.scene, scene_hash(text, s), s.seed, rank_begin, rank_end, settings_json(args, dist)};
    if (resuming) {
      if (resumed.scene_hash != info.scene_hash || resumed.seed != info.seed)
        throw InputError(located(resume_file, 0, "the checkpoint is of another scene or other settings than " + args.scene));
      if (film.width() != bounds.width() || film.height() != bounds.height() || film.x0() != bounds.x0 || film.y0() != bounds.y0 ||
          resumed.sample_begin != rank_begin)
        throw InputError(located(resume_file, 0, "the checkpoint does not match the render's resolution, crop or sample range"));
    } else {
      film = Film(bounds.width(), bounds.height());
    }
    film.set_window(bounds.x0, bounds.y0, s.width, s.height);
    if (args.noise && !(*args.noise > 0 && *args.noise < 1)) throw InputError("--noise: expected a relative error in (0, 1), e.g. 0.01");
    if (dist.active() && (args.noise || args.preview_every))
      throw InputError("tray render: --noise and --preview-every work on one process, not under mpirun");
    // Under mpirun every rank keeps its own checkpoint of the set (rank_file).
    const std::string checkpoint = args.checkpoint.value_or(resuming ? *args.resume : default_checkpoint(outputs[0]));
    const std::string my_checkpoint = dist.active() ? rank_file(checkpoint, dist.rank) : checkpoint;
    if (dist.rank == 0)
      for (const auto& o : outputs) check_writable(o);
    if (args.checkpoint) check_writable(my_checkpoint);
    scene.prepare();
    const double load_seconds = seconds_since(load_start);
    // The ranks must agree on the crop too (it is not in the scene hash).
    const uint64_t crop_key = hash_combine(hash_combine(hash_combine(uint64_t(bounds.x0), uint64_t(bounds.x1)), uint64_t(bounds.y0)), uint64_t(bounds.y1));
    switch (agree_to_start(dist, true, info.scene_hash ^ mix64(info.seed) ^ crop_key)) {
      case Agreement::kStart: break;
      case Agreement::kFailed: phase = Phase::kDone; return fail(2);  // the rank that failed says why
      case Agreement::kDiffer:
        phase = Phase::kDone;
        throw std::runtime_error(fmt::format("the MPI ranks loaded different scenes or settings from {}", args.scene));
    }
    phase = Phase::kRendering;

    RenderOptions opt;
    opt.threads = args.threads.value_or(0);
    opt.sample_begin = rank_begin;
    if (accounts) {
      if (!resuming) aov_film = AovFilm(film.width(), film.height());
      opt.aovs = &aov_film;
    }
    const AovFilm* kept = accounts ? &aov_film : nullptr;
    if (progress.cancel.load()) {
      remove_interrupt_handlers();
      fmt::print(stderr, "tray: interrupted before rendering began; nothing to save\n");
      return interrupt_signal() == SIGTERM ? 143 : 130;
    }
    RenderStats total;
    auto start = Clock::now();
    auto last_ckpt = start, last_preview = start;
    uint64_t level = opt.sample_begin + min_count(film);
    const uint64_t pixels = uint64_t(film.width()) * film.height();
    // Passes: one, unless something must happen between them (checkpoints, previews, a time
    // budget); then passes are sized to take about a second or two each.
    bool periodic = args.checkpoint || preview_every > 0 || time_budget > 0;
    uint64_t pass_spp = periodic ? 1 : rank_end - level;
    const bool adaptive = args.noise.has_value();
    opt.noise_threshold = args.noise.value_or(0);
    // Adaptive passes end at fixed sample indices (16, 32, 64, ...), so that which pixels stop,
    // and when, depends on the pixels alone: a resumed adaptive render repeats the same choices.
    auto adaptive_end = [&](uint64_t lvl) {
      uint64_t b = opt.sample_begin + kMinAdaptiveSamples;
      while (b <= lvl) b = opt.sample_begin + 2 * (b - opt.sample_begin);
      return b;
    };
    double seconds_per_spp = 0;
    {
      ProgressBar bar(progress, (rank_end - level) * pixels, !args.quiet && ::isatty(2) && time_budget == 0 && dist.rank == 0);
      while (level < rank_end && !progress.cancel.load()) {
        uint64_t this_pass = pass_spp;
        if (time_budget > 0 && seconds_per_spp > 0) {
          // The last passes shrink to fit what is left of the budget; none starts that would
          // not end within it.
          double left = time_budget - seconds_since(start);
          this_pass = std::min<uint64_t>(this_pass, uint64_t(std::max(0.0, left / seconds_per_spp)));
          if (this_pass == 0) break;
        }
        opt.sample_end = std::min(rank_end, adaptive ? adaptive_end(level) : level + this_pass);
        auto pass_start = Clock::now();
        RenderStats st = render(scene, film, opt, &progress);
        total.rays += st.rays;
        total.samples += st.samples;
        total.rejected += st.rejected;
        if (progress.cancel.load()) break;
        seconds_per_spp = seconds_since(pass_start) / double(opt.sample_end - level);
        level = opt.sample_end;
        if (adaptive) {
          uint64_t active = 0;
          for (const auto& p : film.pixels()) active += pixel_relative_error(p) >= opt.noise_threshold;
          if (active == 0) break;  // every pixel is below the threshold
        }
        if (periodic && seconds_per_spp > 0) {
          // About 2 s per pass, shorter when a checkpoint, a preview or the end of a time budget
          // must come sooner, so that a budget is never overrun by more than a short pass.
          double target = std::min(ckpt_every, preview_every > 0 ? preview_every : 1e9) / 4;
          if (time_budget > 0) target = std::min(target, time_budget / 10);
          target = std::clamp(target, 0.05, 2.0);
          pass_spp = std::max<uint64_t>(1, uint64_t(target / seconds_per_spp));
        }
        if (args.checkpoint && seconds_since(last_ckpt) >= ckpt_every && level < rank_end) {
          write_film(my_checkpoint, film, info, kept);
          last_ckpt = Clock::now();
        }
        if (preview_every > 0 && seconds_since(last_preview) >= preview_every && level < end) {
          // Previews are the image as rendered so far, unfiltered.
          write_outputs(outputs, film, kept, partial ? &info : nullptr, Denoiser::kNone, std::nullopt, args.exr_float32, display);
          last_preview = Clock::now();
        }
      }
    }
    if (dist.active()) {
      // Every rank saves its own block before the films are added (rank 0's becomes the sum).
      const int sig = interrupt_signal();
      if (args.checkpoint || sig != 0) write_film(my_checkpoint, film, info, kept);
      if (sig != 0) {
        // No collective call after a signal: mpirun ends the ranks a moment after it.
        phase = Phase::kDone;
        remove_interrupt_handlers();
        if (dist.rank == 0) {
          std::string set = rank_file(checkpoint, 0);
          set.replace(set.rfind(".rank0"), 6, ".rank*");
          fmt::print(stderr, "tray: interrupted; every rank saved its samples so far in {}\n", set);
          fmt::print(stderr, "tray: continue with: mpirun -np {} tray render --resume {}\n", dist.size, checkpoint);
          fmt::print(stderr, "tray: the image so far: tray merge {} -o IMAGE.exr\n", set);
        }
        return sig == SIGTERM ? 143 : 130;
      }
      reduce_films(dist, film, accounts ? &aov_film : nullptr);
      total.rays = reduce_sum(dist, total.rays);
      total.rejected = reduce_sum(dist, total.rejected);
      if (dist.rank != 0) {
        remove_interrupt_handlers();
        return 0;
      }
    }
    phase = Phase::kDone;
    total.seconds = seconds_since(start);
    // The handlers stay until every file is written, so that a signal now still saves the work.
    write_outputs(outputs, film, kept, partial ? &info : nullptr, denoiser, args.aovs, args.exr_float32, display);
    // Under mpirun the ranks' checkpoints are written; a signal now comes after the work is done.
    const int sig = dist.active() ? 0 : interrupt_signal();
    if (!dist.active() && (args.checkpoint || sig != 0)) write_film(checkpoint, film, info, kept);
    remove_interrupt_handlers();
    if (sig != 0) {
      fmt::print(stderr, "tray: interrupted after {} of every pixel's samples; the work so far is in {}\n",
                 min_count(film), checkpoint);
      fmt::print(stderr, "tray: continue with: tray render --resume {}\n", checkpoint);
      return sig == SIGTERM ? 143 : 130;
    }

    uint64_t spp_done = adaptive ? level - begin : min_count(film);
    std::string rejected = total.rejected ? fmt::format(", {} NaN/Inf samples dropped", total.rejected) : "";
    if (adaptive) {
      uint64_t sum = 0;
      for (const auto& p : film.pixels()) sum += p.count;
      rejected += fmt::format(", adaptive: {:.1f} spp on average", double(sum) / double(pixels));
    }
    double mrays = total.seconds > 0 ? double(total.rays) / total.seconds * 1e-6 : 0;
    const std::string size = film.is_crop() ? fmt::format("{}x{} of {}x{} at ({}, {})", film.width(), film.height(), s.width, s.height, film.x0(), film.y0())
                                            : fmt::format("{}x{}", s.width, s.height);
    fmt::print(stderr, "tray: {}, {} spp, {}, {:.1f} M rays, {:.2f} Mrays/s{}; scene loaded in {}\n", size, spp_done,
               format_duration(total.seconds), double(total.rays) * 1e-6, mrays, rejected, format_duration(load_seconds));
    for (const auto& o : outputs) fmt::print(stderr, "tray: wrote {}\n", o);
    return 0;
  } catch (const InputError& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, fmt::format("tray: error: {}", e.what()));
  }
}

int run_merge(const MergeArgs& args) {
  const std::vector<std::string>& parts = args.parts;
  const std::vector<std::string>& outputs = args.outputs;
  return exit_status_of([&] {
    if (parts.empty()) throw InputError("tray merge: no partial films given");
    if (outputs.empty()) throw InputError("tray merge: no output given (-o)");
    for (const auto& o : outputs) image_format_for(o);
    check_aovs_path(args.aovs, true);
    const Denoiser denoiser = denoiser_of(args.denoise);
    const Display display = display_of(args.exposure, args.tonemap, args.color_space);
    const bool accounts = args.aovs || denoiser != Denoiser::kNone;
    // Every part must keep the accounts that the outputs need.
    auto read_part = [&](const std::string& path, FilmInfo& info, AovFilm& a) {
      Film f = read_film(path, info, accounts ? &a : nullptr);
      if (accounts && !info.accounts)
        throw InputError(located(path, 0, "the part keeps no separate accounts, which --aovs and --denoise need (render the parts with --aovs)"));
      return f;
    };
    // Parts of the same window (sample ranges of one crop, or of the whole image) add up; the
    // sums of different windows (crops rendered apart) are then placed side by side.
    struct Crop {
      Film sum;
      AovFilm accounts;
      std::vector<std::pair<uint64_t, uint64_t>> ranges;
      std::string first_part;
    };
    std::vector<Crop> crops;
    std::map<std::array<int, 4>, size_t> crop_of;
    auto window = [](const Film& f) { return fmt::format("{}x{} at ({}, {})", f.width(), f.height(), f.x0(), f.y0()); };
    FilmInfo first;
    for (size_t i = 0; i < parts.size(); ++i) {
      FilmInfo info;
      AovFilm a;
      Film f = read_part(parts[i], info, a);
      if (i == 0) {
        first = info;
      } else {
        if (info.scene_hash != first.scene_hash || info.seed != first.seed)
          throw InputError(located(parts[i], 0, fmt::format("a part of another scene or seed than {}", parts[0])));
        if (f.full_width() != crops[0].sum.full_width() || f.full_height() != crops[0].sum.full_height())
          throw InputError(located(parts[i], 0, fmt::format("the part's image size differs from {}'s", parts[0])));
      }
      const std::pair<uint64_t, uint64_t> range{info.sample_begin, info.sample_begin + min_count(f)};
      auto [it, fresh] = crop_of.try_emplace({f.x0(), f.y0(), f.width(), f.height()}, crops.size());
      if (fresh) {
        // Different crops must not share pixels: theirs would count the same samples twice.
        // Checked as they come, so that the crops held at once never hold more than the image.
        for (const Crop& c : crops) {
          const Film& g = c.sum;
          if (f.x0() < g.x0() + g.width() && g.x0() < f.x0() + f.width() && f.y0() < g.y0() + g.height() && g.y0() < f.y0() + f.height())
            throw InputError(fmt::format("tray merge: error: the crops {} ({}) and {} ({}) overlap", window(g), c.first_part, window(f), parts[i]));
        }
        crops.push_back(Crop{std::move(f), std::move(a), {range}, parts[i]});
        continue;
      }
      Crop& c = crops[it->second];
      c.ranges.push_back(range);
      // Parts of one render hold at most its samples in all; more (overlapping parts) could
      // overflow the exact sums before the overlap is found below.
      if (max_count(c.sum) + max_count(f) > kMaxFilmSamples)
        throw InputError(located(parts[i], 0, fmt::format("with the parts before it, a pixel has more than {} samples (do the parts overlap?)", kMaxFilmSamples)));
      c.sum.merge(f);
      if (accounts) c.accounts.merge(a);
    }
    for (Crop& c : crops) {
      std::sort(c.ranges.begin(), c.ranges.end());
      for (size_t i = 1; i < c.ranges.size(); ++i)
        if (c.ranges[i].first < c.ranges[i - 1].second)
          throw InputError(fmt::format("tray merge: error: the parts {}overlap (samples {}:{} and {}:{})",
                                       crops.size() > 1 ? "of the crop " + window(c.sum) + " " : "", c.ranges[i - 1].first,
                                       c.ranges[i - 1].second, c.ranges[i].first, c.ranges[i].second));
    }
    int bx0 = crops[0].sum.x0(), by0 = crops[0].sum.y0(), bx1 = bx0, by1 = by0;
    uint64_t covered = 0;
    for (const Crop& c : crops) {
      const Film& f = c.sum;
      bx0 = std::min(bx0, f.x0()), by0 = std::min(by0, f.y0());
      bx1 = std::max(bx1, f.x0() + f.width()), by1 = std::max(by1, f.y0() + f.height());
      covered += uint64_t(f.width()) * uint64_t(f.height());
    }
    Film sum;
    AovFilm account_sum;
    uint64_t fewest = kMaxFilmSamples, most = 0;
    for (const Crop& c : crops) fewest = std::min(fewest, min_count(c.sum)), most = std::max(most, min_count(c.sum));
    // A few small crops far apart would make a large, mostly empty image: its memory is
    // bounded by what the crops hold (a hostile set of tiny films cannot ask for gigabytes).
    const uint64_t window_pixels = uint64_t(bx1 - bx0) * uint64_t(by1 - by0);
    if (window_pixels > std::max<uint64_t>(2 * covered, uint64_t(1) << 20))
      throw InputError(fmt::format("tray merge: error: the crops hold {} of the {} pixels of the smallest window that holds them all "
                                   "({}x{} at ({}, {})); merge crops that lie together, or all of the image's",
                                   covered, window_pixels, bx1 - bx0, by1 - by0, bx0, by0));
    if (crops.size() == 1) {
      sum = std::move(crops[0].sum);
      account_sum = std::move(crops[0].accounts);
    } else {
      sum = Film(bx1 - bx0, by1 - by0);
      sum.set_window(bx0, by0, crops[0].sum.full_width(), crops[0].sum.full_height());
      if (accounts) account_sum = AovFilm(sum.width(), sum.height());
      for (Crop& c : crops) {
        sum.add_window(c.sum);
        if (accounts) account_sum.add_window(c.accounts, c.sum.x0() - bx0, c.sum.y0() - by0);
        c = Crop{};  // its memory is not needed any more
      }
      const uint64_t holes = uint64_t(sum.width()) * uint64_t(sum.height()) - covered;
      if (holes > 0)
        fmt::print(stderr, "tray merge: warning: {} of the {} pixels of the merged window {} are in no part's crop; they stay black\n",
                   holes, uint64_t(sum.width()) * uint64_t(sum.height()), window(sum));
    }
    for (const auto& o : outputs) check_writable(o);
    write_outputs(outputs, sum, accounts ? &account_sum : nullptr, nullptr, denoiser, args.aovs, args.exr_float32, display);
    const std::string spp = fewest == most ? fmt::format("{}", most) : fmt::format("{} to {}", fewest, most);
    if (crops.size() == 1)
      fmt::print(stderr, "tray: merged {} parts ({} samples per pixel) into {}\n", parts.size(), spp, outputs[0]);
    else
      fmt::print(stderr, "tray: merged {} parts ({} crops, together {} of the {}x{} image; {} samples per pixel) into {}\n",
                 parts.size(), crops.size(), window(sum), sum.full_width(), sum.full_height(), spp, outputs[0]);
    return 0;
  });
}

}  // namespace tray
