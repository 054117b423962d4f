// pbrt's lens description files: four numbers a surface, front to back, in millimetres:
//   curvature radius (0 for the aperture stop), thickness (distance to the next surface; the
//   last one's is set by focusing), index of refraction behind the surface (0 for the stop),
//   aperture diameter
// with '#' comments to the end of a line.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cameras/lens_system.h"

namespace tray {

struct LensFile {
  std::vector<LensInterface> interfaces;  // in metres
  bool stop_clamped = false;  // the asked aperture was wider than the stop, which was kept
  double stop_diameter = 0;   // the stop's diameter in millimetres as used (0: the lens has none)
};

// Reads `path`, the aperture stop's diameter set to aperture_diameter (millimetres) unless that
// is wider than the stop. Throws InputError naming the file and line of what is wrong
// ("lens.dat:4: the thickness -2 mm is negative"), for the scene's error to quote.
LensFile read_lens_file(const std::string& path, double aperture_diameter);

// The stop's shape that a scene names: none (a circle) for "", "circle" or "circular", one of
// Aperture's built-in shapes ("gaussian", "square", "pentagon", "star"), or else the image file
// resolve(name) (the scene's reader finds it), its channels' mean the transmission. Throws
// InputError naming the image when it cannot be read or is not a transmission map.
std::optional<Aperture> read_aperture(const std::string& name, const std::function<std::string(const std::string&)>& resolve);

}  // namespace tray
