// Float grids from NanoVDB files (".nvdb"), the sparse volumes that pbrt-v4's "nanovdb" media
// read (its explosion and cloud scenes), made dense for tray's grid media.
//
// A NanoVDB grid is a memory image of a tree (a root table, internal nodes of 32^3 and 16^3
// children, leaves of 8^3 values) whose nodes point to their children by byte offsets. The
// library reads such images as they are; a damaged or hostile file would make it follow
// offsets anywhere. tray therefore walks the tree itself: every offset is checked to land on a
// whole node inside the grid's buffer before the node is read, the root's tiles must be
// distinct, and only the parts of the tree over the grid's active box are visited, so the work
// is bounded by the dense grid it fills (at most 2^27 voxels, or 16 for each byte of the grid
// up to 2^30).
#pragma once
#include <optional>
#include <string>

#include "core/transform.h"
#include "media/medium.h"

namespace tray {

// A grid's values at the integer points of its index space from `lo` on: the box of its active
// voxels and one more layer above it on every axis (which NanoVDB's trilinear interpolation
// reaches, as pbrt-v4's medium bounds do). Points the tree does not cover hold the background.
struct NanoVdbGrid {
  std::string name;
  int lo[3] = {0, 0, 0};
  VoxelGrid values;      // one channel; values.sample(i, j, k) is the point lo + (i, j, k)
  float background = 0;  // the value everywhere beyond the tree
  Transform index_to_world;  // the grid's affine map from index space to its world space
  bool level_set = false;    // the file's class for the grid: signed distances to a surface
};

// Reads the first grid named `name` of a NanoVDB file (uncompressed or ZIP, NanoVDB format
// version 32): of floats, or quantised (Fp4, Fp8, Fp16, FpN: each leaf's codes times its quantum
// plus its minimum); nullopt when the file holds no grid of that name. Throws InputError naming
// the file and what is wrong.
std::optional<NanoVdbGrid> read_nanovdb_grid(const std::string& path, const std::string& name);

// Throws InputError naming the file, the grid and the first voxel below zero, if one is: the
// grid is to scale a medium's coefficients.
void require_non_negative(const NanoVdbGrid& g, const std::string& path);

// World space to the unit cube over which `g.values` is a VoxelGrid: sample (i, j, k) of a
// VoxelGrid sits at ((i + 0.5) / nx, ...), the index point lo + (i, j, k).
Transform nanovdb_world_to_unit(const NanoVdbGrid& g);

// `src` interpolated trilinearly at the points of `onto`'s lattice (the background beyond
// src's), as NanoVDB's trilinear sampler interpolates: a temperature grid onto the points of
// the density grid it glows with.
VoxelGrid nanovdb_resample(const NanoVdbGrid& src, const NanoVdbGrid& onto);

}  // namespace tray
