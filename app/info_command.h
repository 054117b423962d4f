// `tray info SCENE`: what a scene holds, as tray reads it, without rendering it: the image and
// its settings, the camera, the geometry and its bounds, materials, lights and media by kind,
// and the accelerator's size and build time. Warnings of the load go to stderr as for render.
#pragma once
#include <optional>
#include <string>

namespace tray {

struct InfoArgs {
  std::string scene;
  std::optional<std::string> up;  // a mesh on its own: its axis that points up
};

// Prints the summary on stdout; returns 0, or 2 for a scene that cannot be read.
int run_info(const InfoArgs& args);

}  // namespace tray
