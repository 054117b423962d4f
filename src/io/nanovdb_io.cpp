#include "io/nanovdb_io.h"

#include <fmt/core.h>
#include <nanovdb/NanoVDB.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "core/error.h"
#include "io/volume_io.h"

namespace tray {
namespace {

// The file: segments of a 16-byte header (magic, version, grid count, codec), a 176-byte
// record and the name of each grid, then each grid's bytes (raw, or for ZIP a 64-bit size and
// zlib data). The layouts are NanoVDB's own (nanovdb/util/IO.h, format version 32).
constexpr size_t kHeaderBytes = 16, kMetaBytes = 176;
constexpr uint16_t kCodecNone = 0, kCodecZip = 1, kCodecBlosc = 2;
constexpr uint64_t kMaxGridBytes = uint64_t(1) << 34;  // 16 GiB, a grid's buffer
// The dense grid: up to 2^27 voxels for any file, and up to 2^30 (4 GiB) for grids of at least
// a sixteenth of a byte per voxel, so that the memory a file costs stays within 64 times its
// own size (large clouds are grids of hundreds of megabytes).
constexpr uint64_t kMaxVoxels = uint64_t(1) << 27, kMaxLargeVoxels = uint64_t(1) << 30, kVoxelsPerByte = 16;
constexpr uint32_t kMaxNameBytes = 1 << 16;
constexpr uint64_t kZlibMaxRatio = 1100;  // zlib's deflate expands at most about 1032 times

using RootData = nanovdb::NanoRoot<float>::DataType;
using RootTile = RootData::Tile;
using UpperData = nanovdb::NanoUpper<float>::DataType;
using LowerData = nanovdb::NanoLower<float>::DataType;
using LeafData = nanovdb::NanoLeaf<float>::DataType;
// Quantised grids differ from float grids in their leaves only (their internal nodes and
// root hold float tiles): codes of 4, 8, 16 bits, or a width of each leaf's own (FpN), times
// the leaf's quantum, plus its minimum.
using LeafFp4 = nanovdb::NanoLeaf<nanovdb::Fp4>::DataType;
using LeafFp8 = nanovdb::NanoLeaf<nanovdb::Fp8>::DataType;
using LeafFp16 = nanovdb::NanoLeaf<nanovdb::Fp16>::DataType;
using LeafFpN = nanovdb::NanoLeaf<nanovdb::FpN>::DataType;
static_assert(sizeof(nanovdb::NanoUpper<nanovdb::Fp16>::DataType) == sizeof(UpperData) &&
                  sizeof(nanovdb::NanoLower<nanovdb::FpN>::DataType) == sizeof(LowerData) &&
                  sizeof(nanovdb::NanoRoot<nanovdb::Fp8>::DataType) == sizeof(RootData),
              "quantised grids share the float grids' internal nodes");

bool readable_type(uint32_t t) {
  using nanovdb::GridType;
  return t == uint32_t(GridType::Float) || t == uint32_t(GridType::Fp4) || t == uint32_t(GridType::Fp8) ||
         t == uint32_t(GridType::Fp16) || t == uint32_t(GridType::FpN);
}
constexpr const char* kReadableTypes = "32-bit floats (\"float\") or their quantised forms (\"Float4\", \"Float8\", \"Float16\", \"FloatN\")";

uint16_t u16_at(const unsigned char* p) { return uint16_t(p[0] | p[1] << 8); }
uint32_t u32_at(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }
uint64_t u64_at(const unsigned char* p) { return uint64_t(u32_at(p)) | uint64_t(u32_at(p + 4)) << 32; }
std::string type_name(uint32_t t) {
  return t < uint32_t(nanovdb::GridType::End) ? nanovdb::toStr(nanovdb::GridType(t)) : fmt::format("unknown type {}", t);
}
std::string version_text(uint32_t v) { return fmt::format("{}.{}.{}", v >> 21, (v >> 10) & 2047, v & 1023); }

// A grid's bytes, 32-byte aligned as NanoVDB's nodes require.
struct AlignedBuffer {
  struct Free {
    void operator()(unsigned char* p) const { std::free(p); }
  };
  std::unique_ptr<unsigned char, Free> data;
  uint64_t size = 0;
};

// The inclusive index box of the dense grid, and its values.
struct Dense {
  int64_t lo[3], hi[3];  // inclusive
  int64_t n[3];
  std::vector<float>* values;
  // Fills the part of the cube [o, o + width)^3 inside the box with v.
  void fill(const int64_t o[3], int64_t width, float v) const {
    int64_t a[3], b[3];
    if (!clip(o, width, a, b)) return;
    for (int64_t z = a[2]; z <= b[2]; ++z)
      for (int64_t y = a[1]; y <= b[1]; ++y) {
        float* row = &(*values)[size_t(((z - lo[2]) * n[1] + (y - lo[1])) * n[0] + (a[0] - lo[0]))];
        std::fill(row, row + (b[0] - a[0] + 1), v);
      }
  }
  bool clip(const int64_t o[3], int64_t width, int64_t a[3], int64_t b[3]) const {
    for (int k = 0; k < 3; ++k) {
      a[k] = std::max(o[k], lo[k]);
      b[k] = std::min(o[k] + width - 1, hi[k]);
      if (a[k] > b[k]) return false;
    }
    return true;
  }
};

// Walks a grid's tree into a Dense box, checking each node before it reads it.
class TreeReader {
 public:
  TreeReader(const std::string& path, const std::string& grid, const AlignedBuffer& buf) : m_path(path), m_grid(grid), m_buf(buf) {}
  nanovdb::GridType type = nanovdb::GridType::Float;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: error: grid \"{}\": {}", m_path, m_grid, what));
  }

  // The node of type T `rel` bytes from the node at byte `base` of the buffer, once it is known
  // to lie wholly inside the buffer and to be aligned.
  template <typename T>
  const T* node_at(int64_t base, int64_t rel, const char* what) const {
    // base is a checked offset; |rel| beyond the buffer is refused before adding.
    if (rel <= -int64_t(m_buf.size) || rel >= int64_t(m_buf.size)) fail(fmt::format("a {} lies outside the grid's bytes", what));
    const int64_t off = base + rel;
    if (off < 0 || uint64_t(off) + sizeof(T) > m_buf.size) fail(fmt::format("a {} lies outside the grid's bytes", what));
    if (off % NANOVDB_DATA_ALIGNMENT != 0) fail(fmt::format("a {} is not aligned to {} bytes", what, NANOVDB_DATA_ALIGNMENT));
    return reinterpret_cast<const T*>(m_buf.data.get() + off);
  }
  int64_t offset_of(const void* p) const { return static_cast<const unsigned char*>(p) - m_buf.data.get(); }

  // An internal node of 2^kLog2 children a side, its origin o, each child covering kChild^3.
  template <typename Data, int kLog2, int64_t kChild, typename ChildFn>
  void internal(const Data* node, const int64_t o[3], const Dense& d, ChildFn&& child) const {
    constexpr int64_t kSide = int64_t(1) << kLog2;
    // Only the children over the dense box: their index ranges per axis.
    int64_t a[3], b[3];
    if (!d.clip(o, kSide * kChild, a, b)) return;
    int64_t from[3], to[3];
    for (int k = 0; k < 3; ++k) from[k] = (a[k] - o[k]) / kChild, to[k] = (b[k] - o[k]) / kChild;
    for (int64_t i = from[0]; i <= to[0]; ++i)
      for (int64_t j = from[1]; j <= to[1]; ++j)
        for (int64_t k = from[2]; k <= to[2]; ++k) {
          const uint32_t n = uint32_t((i << (2 * kLog2)) | (j << kLog2) | k);
          const int64_t co[3] = {o[0] + i * kChild, o[1] + j * kChild, o[2] + k * kChild};
          if (node->mChildMask.isOn(n))
            child(offset_of(node), node->mTable[n].child, co);
          else
            d.fill(co, kChild, node->mTable[n].value);
        }
  }

  // The leaf at base + rel, of origin o: its values at the points of the dense box.
  void leaf(int64_t base, int64_t rel, const int64_t o[3], const Dense& d) const {
    int64_t a[3], b[3];
    if (!d.clip(o, 8, a, b)) return;
    auto copy = [&](auto&& value) {
      for (int64_t x = a[0]; x <= b[0]; ++x)
        for (int64_t y = a[1]; y <= b[1]; ++y)
          for (int64_t z = a[2]; z <= b[2]; ++z)
            (*d.values)[size_t(((z - d.lo[2]) * d.n[1] + (y - d.lo[1])) * d.n[0] + (x - d.lo[0]))] =
                value(uint32_t(((x - o[0]) << 6) | ((y - o[1]) << 3) | (z - o[2])));
    };
    using nanovdb::GridType;
    if (type == GridType::Float) {
      const LeafData* l = node_at<LeafData>(base, rel, "leaf");
      copy([&](uint32_t i) { return l->mValues[i]; });
    } else if (type == GridType::Fp4) {
      const LeafFp4* l = node_at<LeafFp4>(base, rel, "leaf");
      copy([&](uint32_t i) { return l->getValue(i); });
    } else if (type == GridType::Fp8) {
      const LeafFp8* l = node_at<LeafFp8>(base, rel, "leaf");
      copy([&](uint32_t i) { return l->getValue(i); });
    } else if (type == GridType::Fp16) {
      const LeafFp16* l = node_at<LeafFp16>(base, rel, "leaf");
      copy([&](uint32_t i) { return l->getValue(i); });
    } else {
      // FpN: the leaf's header, then 512 codes of 1, 2, 4, 8 or 16 bits (its flags' top bits).
      const LeafFpN* l = node_at<LeafFpN>(base, rel, "leaf");
      const int width_log2 = l->mFlags >> 5;
      if (width_log2 > 4) fail(fmt::format("a leaf of codes {} bits wide; FloatN leaves have 1 to 16", 1 << width_log2));
      const uint64_t end = uint64_t(offset_of(l)) + sizeof(LeafFpN) + (uint64_t(1) << width_log2) * 64;
      if (end > m_buf.size) fail("a leaf's codes run past the grid's bytes");
      copy([&](uint32_t i) { return l->getValue(i); });
    }
  }

  void fill(const Dense& d, const RootData* root, const RootTile* tiles, uint32_t count) const {
    for (uint32_t t = 0; t < count; ++t) {
      const RootTile& tile = tiles[t];
      const nanovdb::Coord c = RootData::KeyToCoord(tile.key);
      const int64_t o[3] = {c[0], c[1], c[2]};
      if (tile.child == 0) {
        d.fill(o, 4096, tile.value);
        continue;
      }
      int64_t a[3], b[3];
      if (!d.clip(o, 4096, a, b)) continue;
      const UpperData* upper = node_at<UpperData>(offset_of(root), tile.child, "node of 32^3 children");
      internal<UpperData, 5, 128>(upper, o, d, [&](int64_t base, int64_t rel, const int64_t* co) {
        const LowerData* lower = node_at<LowerData>(base, rel, "node of 16^3 children");
        internal<LowerData, 4, 8>(lower, co, d, [&](int64_t base2, int64_t rel2, const int64_t* co2) {
          leaf(base2, rel2, co2, d);
        });
      });
    }
  }

 private:
  const std::string& m_path;
  const std::string& m_grid;
  const AlignedBuffer& m_buf;
};

// Builds the dense grid from a grid's buffer, checking everything that is read.
NanoVdbGrid dense_grid(const std::string& path, const std::string& name, const AlignedBuffer& buf) {
  TreeReader r(path, name, buf);
  if (buf.size < sizeof(nanovdb::GridData) + sizeof(nanovdb::TreeData<3>) + sizeof(RootData))
    r.fail(fmt::format("{} bytes are too few for a grid", buf.size));
  const auto* grid = reinterpret_cast<const nanovdb::GridData*>(buf.data.get());
  if (grid->mMagic != NANOVDB_MAGIC_NUMBER) r.fail("the grid's bytes do not begin with NanoVDB's magic number");
  if (grid->mVersion.getMajor() != NANOVDB_MAJOR_VERSION_NUMBER)
    r.fail(fmt::format("NanoVDB version {}; tray reads version {}.x", version_text(grid->mVersion.id()), NANOVDB_MAJOR_VERSION_NUMBER));
  if (!readable_type(uint32_t(grid->mGridType)))
    r.fail(fmt::format("a grid of {} values; tray reads grids of {}", type_name(uint32_t(grid->mGridType)), kReadableTypes));
  r.type = grid->mGridType;
  const bool level_set = grid->mGridClass == nanovdb::GridClass::LevelSet;
  if (grid->mGridSize > buf.size) r.fail(fmt::format("the grid claims {} bytes but has {}", grid->mGridSize, buf.size));

  // The map: index space to world space, from the double-precision matrix and translation.
  Matrix4 m = Matrix4::identity();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m.m[row][col] = grid->mMap.mMatD[row * 3 + col];
    m.m[row][3] = grid->mMap.mVecD[row];
  }
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col)
      if (!std::isfinite(m.m[row][col]) || std::fabs(m.m[row][col]) > 1e30) r.fail("its index-to-world map holds a number that is not finite");
  NanoVdbGrid out;
  out.name = name;
  out.level_set = level_set;
  try {
    out.index_to_world = Transform(m);
  } catch (const std::domain_error&) {
    r.fail("its index-to-world map is singular");
  }

  const auto* tree = reinterpret_cast<const nanovdb::TreeData<3>*>(grid + 1);
  const int64_t tree_offset = int64_t(sizeof(nanovdb::GridData));
  if (tree->mNodeOffset[3] >= buf.size) r.fail("its root lies outside the grid's bytes");
  const RootData* root = r.node_at<RootData>(tree_offset, int64_t(tree->mNodeOffset[3]), "root");
  const uint64_t table_end = uint64_t(r.offset_of(root)) + sizeof(RootData) + uint64_t(root->mTableSize) * sizeof(RootTile);
  if (table_end > buf.size) r.fail(fmt::format("its root table of {} tiles runs past the grid's bytes", root->mTableSize));
  const RootTile* tiles = reinterpret_cast<const RootTile*>(root + 1);
  if (!std::isfinite(root->mBackground)) r.fail("its background value is not finite");
  out.background = root->mBackground;

  // Distinct tiles cover distinct blocks of 4096^3, so no part of the grid is filled twice.
  std::vector<uint64_t> keys(root->mTableSize);
  for (uint32_t t = 0; t < root->mTableSize; ++t) keys[t] = tiles[t].key;
  std::sort(keys.begin(), keys.end());
  if (std::adjacent_find(keys.begin(), keys.end()) != keys.end()) r.fail("its root table holds the same tile twice");

  const nanovdb::CoordBBox& box = root->mBBox;
  Dense d{};
  uint64_t voxels = 1;
  for (int k = 0; k < 3; ++k) {
    if (box[0][k] > box[1][k]) r.fail("it holds no active voxels");
    d.lo[k] = box[0][k];
    d.hi[k] = int64_t(box[1][k]) + 1;  // one layer beyond the active box
    d.n[k] = d.hi[k] - d.lo[k] + 1;
    if (d.n[k] > (int64_t(1) << 20)) r.fail(fmt::format("its active box spans {} voxels along an axis; at most 2^20 are read", d.n[k]));
    voxels *= uint64_t(d.n[k]);
    if (voxels > kMaxLargeVoxels) r.fail("its active box spans more than 2^30 voxels");
    out.lo[k] = int(d.lo[k]);
  }
  if (voxels > kMaxVoxels && voxels > buf.size * kVoxelsPerByte)
    r.fail(fmt::format("its active box spans {} voxels, more than tray makes dense from a grid of {} bytes (2^27, or 16 a byte up to 2^30)",
                       voxels, buf.size));
  out.values = VoxelGrid::zeros(int(d.n[0]), int(d.n[1]), int(d.n[2]), 1);
  std::fill(out.values.data.begin(), out.values.data.end(), out.background);  // what no tile covers
  d.values = &out.values.data;
  r.fill(d, root, tiles, root->mTableSize);
  for (size_t i = 0; i < out.values.data.size(); ++i)
    if (!std::isfinite(out.values.data[i]) || std::fabs(out.values.data[i]) > 1e30f) {
      const size_t x = i % size_t(d.n[0]), y = i / size_t(d.n[0]) % size_t(d.n[1]), z = i / size_t(d.n[0] * d.n[1]);
      r.fail(fmt::format("the voxel at ({}, {}, {}) holds {}", d.lo[0] + int64_t(x), d.lo[1] + int64_t(y), d.lo[2] + int64_t(z),
                         out.values.data[i]));
    }
  return out;
}

}  // namespace

std::optional<NanoVdbGrid> read_nanovdb_grid(const std::string& path, const std::string& name) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", path, what)); };
  uint64_t size = 0;
  std::ifstream f = open_volume_file(path, size);
  uint64_t pos = 0;  // where f is
  auto read = [&](void* dst, uint64_t n, const char* what) {
    if (n > size - pos || !f.read(static_cast<char*>(dst), std::streamsize(n))) fail(fmt::format("the file ends inside {}", what));
    pos += n;
  };
  if (size < kHeaderBytes) fail("not a NanoVDB file: shorter than its 16-byte header");
  while (pos < size) {
    unsigned char h[kHeaderBytes];
    read(h, kHeaderBytes, "a segment's header");
    const uint64_t magic = u64_at(h);
    if (magic != NANOVDB_MAGIC_NUMBER) {
      // pos is past the header now; a segment other than the first is named by its offset.
      if (pos == kHeaderBytes) fail("not a NanoVDB file: it does not begin with \"NanoVDB0\"");
      fail(fmt::format("the segment at byte {} does not begin with \"NanoVDB0\"", pos - kHeaderBytes));
    }
    const uint32_t version = u32_at(h + 8);
    if ((version >> 21) != NANOVDB_MAJOR_VERSION_NUMBER)
      fail(fmt::format("NanoVDB file format version {}; tray reads version {}.x", version_text(version), NANOVDB_MAJOR_VERSION_NUMBER));
    const uint16_t count = u16_at(h + 12), codec = u16_at(h + 14);
    if (codec == kCodecBlosc) fail("its grids are compressed with Blosc; tray reads uncompressed and ZIP-compressed grids");
    if (codec != kCodecNone && codec != kCodecZip) fail(fmt::format("unknown compression codec {}", codec));
    if (count == 0) fail("a segment holds no grids");
    struct Entry {
      uint64_t grid_bytes, file_bytes;
      uint32_t type;
      std::string name;
    };
    std::vector<Entry> entries;
    uint64_t data_bytes = 0;
    for (uint16_t i = 0; i < count; ++i) {
      unsigned char m[kMetaBytes];
      read(m, kMetaBytes, "a grid's record");
      Entry e{u64_at(m), u64_at(m + 8), u32_at(m + 32), {}};
      const uint32_t name_bytes = u32_at(m + 136);
      if (name_bytes < 1 || name_bytes > kMaxNameBytes) fail(fmt::format("a grid's name of {} bytes", name_bytes));
      e.name.resize(name_bytes);
      read(e.name.data(), name_bytes, "a grid's name");
      if (e.name.back() != '\0') fail("a grid's name does not end with a NUL byte");
      e.name.resize(std::strlen(e.name.c_str()));
      if (e.file_bytes > size - pos || data_bytes > size - pos - e.file_bytes)
        fail(fmt::format("grid \"{}\" claims {} bytes of the file, more than it holds", e.name, e.file_bytes));
      if (e.grid_bytes > kMaxGridBytes) fail(fmt::format("grid \"{}\" claims {} bytes; at most 2^34 are read", e.name, e.grid_bytes));
      data_bytes += e.file_bytes;
      entries.push_back(std::move(e));
    }
    // The grids' bytes follow all the records: together they must fit what is left.
    if (data_bytes > size - pos) fail(fmt::format("the grids of a segment claim {} bytes of the file, more than it holds", data_bytes));
    for (const Entry& e : entries) {
      if (e.name != name) {
        f.seekg(std::streamoff(e.file_bytes), std::ios::cur);
        pos += e.file_bytes;
        continue;
      }
      if (!readable_type(e.type)) fail(fmt::format("grid \"{}\" holds {} values; tray reads grids of {}", e.name, type_name(e.type), kReadableTypes));
      AlignedBuffer buf;
      buf.size = e.grid_bytes;
      if (codec == kCodecNone && e.file_bytes != e.grid_bytes)
        fail(fmt::format("grid \"{}\" takes {} bytes of the file but claims {}", e.name, e.file_bytes, e.grid_bytes));
      std::vector<unsigned char> packed;
      if (codec == kCodecZip) {
        unsigned char s[8];
        if (e.file_bytes < 8) fail(fmt::format("grid \"{}\": {} bytes of compressed data", e.name, e.file_bytes));
        read(s, 8, "a compressed grid");
        const uint64_t packed_bytes = u64_at(s);
        if (packed_bytes != e.file_bytes - 8)
          fail(fmt::format("grid \"{}\": {} bytes of compressed data, but the file gives it {}", e.name, packed_bytes, e.file_bytes - 8));
        if (e.grid_bytes / kZlibMaxRatio > packed_bytes)
          fail(fmt::format("grid \"{}\" claims {} bytes from {} compressed ones, more than ZIP can expand", e.name, e.grid_bytes, packed_bytes));
        packed.resize(size_t(packed_bytes));
        read(packed.data(), packed_bytes, "a compressed grid");
      }
      const uint64_t alloc = (std::max<uint64_t>(buf.size, 1) + 31) / 32 * 32;
      buf.data.reset(static_cast<unsigned char*>(std::aligned_alloc(32, size_t(alloc))));
      if (!buf.data) fail(fmt::format("cannot allocate {} bytes for grid \"{}\"", buf.size, e.name));
      if (codec == kCodecZip) {
        uLongf out = uLongf(buf.size);
        const int status = uncompress(buf.data.get(), &out, packed.data(), uLong(packed.size()));
        if (status != Z_OK || out != buf.size) fail(fmt::format("grid \"{}\": its ZIP data are damaged", e.name));
      } else {
        read(buf.data.get(), buf.size, "a grid");
      }
      return dense_grid(path, name, buf);
    }
  }
  return std::nullopt;
}

void require_non_negative(const NanoVdbGrid& g, const std::string& path) {
  const VoxelGrid& v = g.values;
  for (size_t i = 0; i < v.data.size(); ++i)
    if (v.data[i] < 0) {
      if (g.level_set)
        throw InputError(fmt::format("{}: error: grid \"{}\" is a level set (signed distances to a surface), not densities; "
                                     "convert it to a fog volume",
                                     path, g.name));
      const size_t x = i % size_t(v.nx), y = i / size_t(v.nx) % size_t(v.ny), z = i / (size_t(v.nx) * size_t(v.ny));
      throw InputError(fmt::format("{}: error: grid \"{}\": the value {} at ({}, {}, {}) is negative; a density must be at least 0", path,
                                   g.name, v.data[i], g.lo[0] + int64_t(x), g.lo[1] + int64_t(y), g.lo[2] + int64_t(z)));
    }
}

Transform nanovdb_world_to_unit(const NanoVdbGrid& g) {
  const VoxelGrid& v = g.values;
  // Index point lo + i is sample i, at unit coordinate (i + 0.5) / n.
  const Vec3 n(float(v.nx), float(v.ny), float(v.nz));
  return Transform::scale(Vec3(1 / n.x, 1 / n.y, 1 / n.z)) *
         Transform::translate(Vec3(0.5f - float(g.lo[0]), 0.5f - float(g.lo[1]), 0.5f - float(g.lo[2]))) * g.index_to_world.inverse();
}

VoxelGrid nanovdb_resample(const NanoVdbGrid& src, const NanoVdbGrid& onto) {
  const VoxelGrid& o = onto.values;
  const VoxelGrid& s = src.values;
  VoxelGrid out = VoxelGrid::zeros(o.nx, o.ny, o.nz, 1);
  const Transform to_src = src.index_to_world.inverse() * onto.index_to_world;
  auto at = [&](int64_t x, int64_t y, int64_t z) {
    x -= src.lo[0], y -= src.lo[1], z -= src.lo[2];
    if (x < 0 || y < 0 || z < 0 || x >= s.nx || y >= s.ny || z >= s.nz) return src.background;
    return s.data[size_t((z * s.ny + y) * s.nx + x)];
  };
  for (int z = 0; z < o.nz; ++z)
    for (int y = 0; y < o.ny; ++y)
      for (int x = 0; x < o.nx; ++x) {
        const Vec3 p = to_src.point(Vec3(float(onto.lo[0] + x), float(onto.lo[1] + y), float(onto.lo[2] + z)));
        double c[3], w[3];
        int64_t i[3];
        for (int k = 0; k < 3; ++k) {
          c[k] = double(p[k]);
          // Within a millionth of a lattice point: that point (equal maps give exact values).
          const double r = std::round(c[k]);
          if (std::fabs(c[k] - r) < 1e-6) c[k] = r;
          const double fl = std::floor(c[k]);
          i[k] = std::isfinite(fl) && std::fabs(fl) < 1e9 ? int64_t(fl) : int64_t(1) << 40;
          w[k] = c[k] - fl;
        }
        double v = 0;
        for (int corner = 0; corner < 8; ++corner) {
          const int dx = corner & 1, dy = corner >> 1 & 1, dz = corner >> 2;
          const double wt = (dx ? w[0] : 1 - w[0]) * (dy ? w[1] : 1 - w[1]) * (dz ? w[2] : 1 - w[2]);
          if (wt != 0) v += wt * double(at(i[0] + dx, i[1] + dy, i[2] + dz));
        }
        out.data[(size_t(z) * size_t(o.ny) + size_t(y)) * size_t(o.nx) + size_t(x)] = float(v);
      }
  return out;
}

}  // namespace tray
