// Voxel grids from files: the grid volume format of Mitsuba (".vol": "VOL", version 3,
// float32 data), which Mitsuba's scenes and its fluid simulator write.
#pragma once
#include <string>

#include "core/bounds.h"
#include "media/medium.h"

namespace tray {

// Reads a .vol file of 1 or 3 channels (one channel is grey): its grid and the box that its
// header gives. Throws InputError naming the file and what is wrong.
VoxelGrid read_mitsuba_vol(const std::string& path, Bounds3& box);

}  // namespace tray
