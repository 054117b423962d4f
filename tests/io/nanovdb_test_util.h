// NanoVDB files for tests, written by the NanoVDB library itself (its grid builder and writer).
#pragma once
#define NANOVDB_USE_ZIP 1
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/IO.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace tray::test {

// A smooth positive density over a box that crosses leaves, internal nodes and (with `wide`)
// the root's blocks of 4096, at negative coordinates too.
inline float nanovdb_density_at(int i, int j, int k) {
  return 0.5f + 0.25f * std::sin(0.3f * float(i)) * std::cos(0.2f * float(j)) + 0.01f * float(k % 7);
}

// That density (plus `offset`) as a float grid named `name`, voxels of size `voxel` from `origin`;
// BuildT Fp4, Fp8, Fp16 or FpN for NanoVDB's quantised grids of it.
template <typename BuildT = float>
inline nanovdb::GridHandle<> make_nanovdb_grid(const std::string& name, bool wide, double voxel = 0.5,
                                               nanovdb::Vec3d origin = {1, -2, 3}, float offset = 0) {
  nanovdb::GridBuilder<float, BuildT> builder(0.0f, nanovdb::GridClass::FogVolume);
  auto acc = builder.getAccessor();
  const int x0 = wide ? 4090 : -5, x1 = wide ? 4100 : 10;
  for (int i = x0; i <= x1; ++i)
    for (int j = 3; j <= 20; ++j)
      for (int k = -9; k <= 12; ++k) acc.setValue(nanovdb::Coord(i, j, k), nanovdb_density_at(i, j, k) + offset);
  return builder.template getHandle<>(voxel, origin, name);
}

inline std::string write_nanovdb(const std::filesystem::path& path, const nanovdb::GridHandle<>& h,
                                 nanovdb::io::Codec codec = nanovdb::io::Codec::NONE) {
  nanovdb::io::writeGrid(path.string(), h, codec);
  return path.string();
}

}  // namespace tray::test
