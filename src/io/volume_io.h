// Voxel grids from files: the grid volume format of Mitsuba (".vol": "VOL", version 3,
// float32 data), which Mitsuba's scenes and its fluid simulator write.
#pragma once
#include <cstdint>
#include <fstream>
#include <string>

#include "core/bounds.h"
#include "media/medium.h"

namespace tray {

// Reads a .vol file of 1 or 3 channels (one channel is grey): its grid and the box that its
// header gives. Throws InputError naming the file and what is wrong.
VoxelGrid read_mitsuba_vol(const std::string& path, Bounds3& box);

// Opens a volume file (.vol, .nvdb) for reading, and gives its size: only a regular file (a
// device or a FIFO would block or never end). Throws InputError naming the file otherwise.
std::ifstream open_volume_file(const std::string& path, uint64_t& size);

}  // namespace tray
