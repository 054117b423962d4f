// pbrt's lens description files: four numbers a surface, front to back, in millimetres:
//   curvature radius (0 for the aperture stop), thickness (distance to the next surface; the
//   last one's is set by focusing), index of refraction behind the surface (0 for the stop),
//   aperture diameter
// with '#' comments to the end of a line.
#pragma once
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

}  // namespace tray
