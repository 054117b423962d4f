// `tray render`: load a scene, render it (in passes, with checkpoints, budgets and interrupts)
// and write the images.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "io/tonemap.h"
#include "render/distributed.h"

namespace tray {

struct RenderArgs {
  std::string scene;                 // may be empty with --resume (the checkpoint names it)
  std::vector<std::string> outputs;  // .exr or .png; several may be given
  std::optional<int> spp, threads, max_depth;
  std::optional<uint64_t> seed;
  std::optional<std::string> resolution;  // "WxH"
  std::optional<std::string> crop_window;   // "x0,x1,y0,y1" in fractions of the image
  std::optional<std::string> pixel_bounds;  // "x0,x1,y0,y1" in pixels
  std::optional<std::string> up;            // a mesh on its own: its axis that points up
  std::optional<std::string> accel;
  std::optional<std::string> sampler;
  std::optional<std::string> light_selection;  // bvh, power, uniform or all
  std::optional<std::string> spp_range;   // "A:B": render sample indices A..B-1, write a partial film
  std::optional<std::string> checkpoint;  // checkpoint file
  std::optional<std::string> checkpoint_every = std::string("60s");
  std::optional<std::string> resume;      // checkpoint to continue
  std::optional<std::string> time_budget; // "90s", "5m", "1h"
  std::optional<std::string> preview_every;
  std::optional<double> noise;           // adaptive sampling threshold (relative error)
  std::optional<std::string> aovs;        // multi-layer EXR (or PFM prefix) of the separate accounts
  std::optional<std::string> denoise;     // none, jensen or atrous (filters/denoiser.h)
  std::optional<double> exposure;         // stops, for the 8-bit outputs (io/tonemap.h)
  std::optional<std::string> tonemap;     // clamp, reinhard or aces
  std::optional<std::string> color_space; // of the linear outputs (io/tonemap.h)
  bool exr_float32 = false;
  bool quiet = false;
};

// Returns the process exit status: 0 success, 2 bad input, 1 any other failure, 130/143 when
// interrupted by SIGINT/SIGTERM (after saving the work done).
// With several MPI ranks (dist.active()), each renders its block of the sample indices and
// rank 0 writes the outputs.
int run_render(const RenderArgs& args, const Distributed& dist = {});

struct MergeArgs {
  std::vector<std::string> parts;    // partial films (--spp-range) of one scene
  std::vector<std::string> outputs;  // .exr or .png
  std::optional<std::string> aovs;   // the merged accounts, as tray render --aovs writes them
  std::optional<std::string> denoise;
  std::optional<double> exposure;
  std::optional<std::string> tonemap;
  std::optional<std::string> color_space;
  bool exr_float32 = false;
};

// `tray merge PART... -o OUT`: adds partial films of one scene into one image (filtered with
// --denoise, the accounts written with --aovs: both need parts rendered with --aovs).
int run_merge(const MergeArgs& args);

// The display of the outputs: `base` (the scene's, or the default) with what --exposure,
// --tonemap and --color-space ask for in its place; throws InputError for an exposure beyond 64
// stops, an unknown curve or an unknown colour space.
Display display_of(std::optional<double> exposure, const std::optional<std::string>& tonemap,
                   const std::optional<std::string>& color_space = {}, Display base = {});

// "90", "90s", "1.5m", "2h" in seconds; throws InputError naming `what` otherwise.
double parse_duration(const std::string& s, const std::string& what);

}  // namespace tray
