// `tray converge SCENE --ref REF`: how fast each sampler and noise filter approaches a
// reference. Renders the scene at 1, 2, 4, ... samples per pixel for every sampler and filter
// asked for, measures the time and the error against the reference, and writes a CSV table and
// an error-versus-time plot (log-log SVG), on which the most efficient setting is the lowest line.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace tray {

struct ConvergeArgs {
  std::string scene;
  std::string reference;                      // .exr, .png or .pfm; the render takes its size
  std::vector<std::string> samplers{"independent"};
  std::vector<std::string> denoisers{"none"};
  int max_spp = 64;                           // the last sample count (also when not a power of two)
  std::optional<std::string> csv;             // columns sampler,denoiser,spp,seconds,relmse,rmse
  std::optional<std::string> plot;            // SVG
  std::optional<int> threads;
  int repeat = 1;                             // renders per measurement; the fastest time counts
  bool cpu_time = false;                      // the process's CPU time instead of the wall clock
  bool quiet = false;
  std::optional<std::string> up;              // a mesh on its own: its axis that points up
};

// Returns 0, 2 for bad input or 1 for any other failure.
int run_converge(const ConvergeArgs& args);

}  // namespace tray
