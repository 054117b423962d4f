// `tray convert IMAGE -o OUT...`: an image in other formats, the 8-bit ones (PNG, JPEG) shown
// through an exposure and a tone curve (io/tonemap.h), so that a render's linear EXR can be
// looked at in other ways without rendering it again.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace tray {

struct ConvertArgs {
  std::string input;
  std::vector<std::string> outputs;
  std::optional<double> exposure;
  std::optional<std::string> tonemap;
  std::optional<std::string> color_space;
  bool exr_float32 = false;
};

// Returns 0, 2 for bad input (an unreadable image, an unknown format or curve) or 1.
int run_convert(const ConvertArgs& args);

}  // namespace tray
