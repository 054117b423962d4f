#include "io/volume_io.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"

namespace tray {
namespace {

// The header: "VOL", the version byte 3, then little-endian int32 encoding (1: float32),
// resolution x, y, z, channels, and six float32 of the box (min x y z, max x y z): 48 bytes.
constexpr size_t kHeaderBytes = 48;
constexpr uint64_t kMaxVoxels = uint64_t(1) << 27;

uint32_t u32_at(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }
float f32_at(const unsigned char* p) {
  const uint32_t bits = u32_at(p);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

std::ifstream open_volume_file(const std::string& path, uint64_t& size) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", path, what)); };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("cannot open the file");
  if (!std::filesystem::is_regular_file(path, ec)) fail("not a regular file");
  size = std::filesystem::file_size(path, ec);
  if (ec) fail("cannot read the file's size");
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open the file");
  return f;
}

VoxelGrid read_mitsuba_vol(const std::string& path, Bounds3& box) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", path, what)); };
  uint64_t size = 0;
  std::ifstream f = open_volume_file(path, size);
  unsigned char h[kHeaderBytes];
  if (size < kHeaderBytes || !f.read(reinterpret_cast<char*>(h), kHeaderBytes)) fail("not a grid volume (.vol): shorter than its 48-byte header");
  if (std::memcmp(h, "VOL", 3) != 0) fail("not a grid volume (.vol): it does not begin with \"VOL\"");
  if (h[3] != 3) fail(fmt::format("grid volume version {}; tray reads version 3", int(h[3])));
  const uint32_t encoding = u32_at(h + 4);
  if (encoding != 1) fail(fmt::format("grid volume encoding {}; tray reads encoding 1 (float32)", encoding));
  const uint32_t res[3] = {u32_at(h + 8), u32_at(h + 12), u32_at(h + 16)};
  const uint32_t channels = u32_at(h + 20);
  uint64_t voxels = 1;
  for (uint32_t r : res) {
    if (r < 1 || r > (1u << 20)) fail(fmt::format("a resolution of {} voxels; each must lie in 1..2^20", r));
    voxels *= r;
    if (voxels > kMaxVoxels) fail("more than 2^27 voxels");
  }
  if (channels != 1 && channels != 3) fail(fmt::format("{} channels; tray reads 1 or 3", channels));
  const uint64_t expected = kHeaderBytes + voxels * channels * 4;
  if (size != expected)
    fail(fmt::format("{} bytes, but a {}x{}x{} grid of {} channel{} takes {}", size, res[0], res[1], res[2], channels,
                     channels == 1 ? "" : "s", expected));
  box = Bounds3{};
  box.expand(Vec3(f32_at(h + 24), f32_at(h + 28), f32_at(h + 32)));
  box.expand(Vec3(f32_at(h + 36), f32_at(h + 40), f32_at(h + 44)));
  VoxelGrid g = VoxelGrid::zeros(int(res[0]), int(res[1]), int(res[2]), int(channels));
  const uint64_t total = voxels * channels;
  std::vector<unsigned char> chunk(size_t(std::min<uint64_t>(total * 4, uint64_t(1) << 20)));  // read a MiB at a time
  uint64_t done = 0;  // values read
  while (done < total) {
    const uint64_t n = std::min<uint64_t>(total - done, chunk.size() / 4);
    if (!f.read(reinterpret_cast<char*>(chunk.data()), std::streamsize(n * 4))) fail("cannot read the voxels");
    for (uint64_t i = 0; i < n; ++i) {
      const float v = f32_at(&chunk[size_t(i) * 4]);
      const uint64_t k = done + i;
      if (!(v >= 0 && v <= 1e30f)) fail(fmt::format("voxel {} holds {}; values must lie in [0, 1e30]", k / channels, v));
      g.data[size_t(k)] = v;
    }
    done += n;
  }
  return g;
}

}  // namespace tray
