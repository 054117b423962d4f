// NanoVDB files, written by the NanoVDB library itself: the dense grid holds the tree's values
// at every lattice point, a medium made from it has the density NanoVDB's own trilinear sampler
// gives, and damaged files (bad offsets, repeated tiles, huge boxes, flipped bytes) are errors
// naming the file, never reads outside the grid.
#include <gtest/gtest.h>
#include <nanovdb/NanoVDB.h>  // before the sampler, which uses its traits
#include <nanovdb/util/SampleFromVoxels.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <fmt/core.h>

#include "core/error.h"
#include "core/rng.h"
#include "io/nanovdb_io.h"
#include "io/nanovdb_test_util.h"
#include "io/scene_json.h"
#include "test_util.h"

namespace tray {
namespace {

using test::make_nanovdb_grid;
using test::write_nanovdb;

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
std::string write_bytes(const std::filesystem::path& path, const std::vector<char>& b) {
  std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
  return path.string();
}

std::string error_of(const std::string& path, const std::string& name = "density") {
  return test::input_error_of([&] { read_nanovdb_grid(path, name); });
}
bool has(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

// Where an uncompressed single-grid file's grid bytes begin: the header, the record, the name.
size_t grid_start(const std::string& name) { return 16 + 176 + name.size() + 1; }

TEST(NanoVdb, TheDenseGridHoldsTheTreesValuesAtEveryLatticePoint) {
  const auto dir = test::temp_dir("nvdb");
  for (bool wide : {false, true})
    for (auto codec : {nanovdb::io::Codec::NONE, nanovdb::io::Codec::ZIP}) {
      auto h = make_nanovdb_grid("density", wide);
      const std::string path = write_nanovdb(dir / "g.nvdb", h, codec);
      std::optional<NanoVdbGrid> g = read_nanovdb_grid(path, "density");
      ASSERT_TRUE(g);
      EXPECT_FALSE(read_nanovdb_grid(path, "temperature"));
      const auto* grid = h.grid<float>();
      const nanovdb::CoordBBox box = grid->tree().root().bbox();
      EXPECT_EQ(g->lo[0], box.min()[0]);
      EXPECT_EQ(g->lo[2], box.min()[2]);
      // The active box and one more layer above it on each axis.
      EXPECT_EQ(g->values.nx, box.max()[0] - box.min()[0] + 2);
      EXPECT_EQ(g->values.ny, box.max()[1] - box.min()[1] + 2);
      auto acc = grid->getAccessor();
      size_t mismatches = 0;
      for (int z = 0; z < g->values.nz; ++z)
        for (int y = 0; y < g->values.ny; ++y)
          for (int x = 0; x < g->values.nx; ++x)
            if (g->values.sample(x, y, z).r != acc.getValue(nanovdb::Coord(g->lo[0] + x, g->lo[1] + y, g->lo[2] + z))) ++mismatches;
      EXPECT_EQ(mismatches, 0u) << (wide ? "wide" : "narrow");
      EXPECT_EQ(g->values.sample(g->values.nx - 1, 0, 0).r, 0.0f);  // the layer above: the background
    }
  std::filesystem::remove_all(dir);
}

// Quantised grids: each leaf's codes decoded as NanoVDB decodes them.
template <typename BuildT>
void expect_quantised_grid_read_exactly(const std::filesystem::path& dir) {
  auto h = make_nanovdb_grid<BuildT>("density", true);
  std::optional<NanoVdbGrid> g = read_nanovdb_grid(write_nanovdb(dir / "q.nvdb", h), "density");
  ASSERT_TRUE(g);
  const auto* grid = h.template grid<BuildT>();
  ASSERT_TRUE(grid);
  auto acc = grid->getAccessor();
  size_t mismatches = 0;
  double worst = 0;  // against the float density: the quantisation's error
  for (int z = 0; z < g->values.nz; ++z)
    for (int y = 0; y < g->values.ny; ++y)
      for (int x = 0; x < g->values.nx; ++x) {
        const nanovdb::Coord c(g->lo[0] + x, g->lo[1] + y, g->lo[2] + z);
        const float v = g->values.sample(x, y, z).r;
        if (v != acc.getValue(c)) ++mismatches;
        if (x + 1 < g->values.nx && y + 1 < g->values.ny && z + 1 < g->values.nz)
          worst = std::max(worst, double(std::fabs(v - test::nanovdb_density_at(c[0], c[1], c[2]))));
      }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_LT(worst, 0.06);  // 4-bit codes over a leaf's range of about 0.5
}

TEST(NanoVdb, QuantisedGridsAreDecodedLeafByLeaf) {
  const auto dir = test::temp_dir("nvdb-fp");
  expect_quantised_grid_read_exactly<nanovdb::Fp4>(dir);
  expect_quantised_grid_read_exactly<nanovdb::Fp8>(dir);
  expect_quantised_grid_read_exactly<nanovdb::Fp16>(dir);
  expect_quantised_grid_read_exactly<nanovdb::FpN>(dir);
  std::filesystem::remove_all(dir);
}

// The medium's density at a point is what NanoVDB's trilinear sampler gives at the point's index
// coordinates, everywhere in pbrt-v4's bounds of the grid but the half voxel below the lower faces.
TEST(NanoVdb, AMediumsDensityIsNanoVdbsTrilinearSample) {
  const auto dir = test::temp_dir("nvdb-medium");
  auto h = make_nanovdb_grid("density", false, 0.5, {1, -2, 3});
  const std::string path = write_nanovdb(dir / "g.nvdb", h);
  std::optional<NanoVdbGrid> g = read_nanovdb_grid(path, "density");
  ASSERT_TRUE(g);
  Medium m;
  m.sigma_a = Rgb(1.0f);
  m.sigma_s = Rgb(0.0f);
  auto mg = std::make_shared<MediumGrid>();
  mg->to_unit = nanovdb_world_to_unit(*g);
  mg->a = mg->s = std::make_shared<VoxelGrid>(g->values);
  m.grid = mg;
  m.prepare();
  const auto* grid = h.grid<float>();
  auto acc = grid->getAccessor();
  nanovdb::SampleFromVoxels<decltype(acc), 1, false> sampler(acc);
  const nanovdb::CoordBBox box = grid->tree().root().bbox();
  Pcg32 rng(7, 1);
  double worst = 0;
  for (int n = 0; n < 2000; ++n) {
    nanovdb::Vec3d idx;
    for (int k = 0; k < 3; ++k) idx[k] = box.min()[k] + rng.next_float() * float(box.max()[k] - box.min()[k] + 1);
    const nanovdb::Vec3d w = grid->indexToWorld(idx);
    const float expected = sampler(nanovdb::Vec3f(float(idx[0]), float(idx[1]), float(idx[2])));
    const float got = m.at(Vec3(float(w[0]), float(w[1]), float(w[2]))).sigma_a.r;
    worst = std::max(worst, double(std::fabs(got - expected)));
  }
  EXPECT_LT(worst, 2e-5);  // float rounding of the two maps
  // Outside pbrt's bounds (below the lower faces by more than half a voxel, or beyond the upper
  // layer): vacuum.
  float t0, t1;
  const nanovdb::Vec3d below = grid->indexToWorld(nanovdb::Vec3d(box.min()[0] - 0.7, box.min()[1] + 2, box.min()[2] + 2));
  EXPECT_FALSE(m.clip(Vec3(float(below[0]), float(below[1]), float(below[2])), Vec3(0, 1, 0), 0.01f, t0, t1));
  std::filesystem::remove_all(dir);
}

// Both grids of a file, each found by its name; a second segment (another writeGrid into the
// same stream) is read past.
TEST(NanoVdb, GridsAreFoundByNameInAnySegment) {
  const auto dir = test::temp_dir("nvdb-names");
  const std::string path = (dir / "two.nvdb").string();
  {
    std::ofstream os(path, std::ios::binary);
    nanovdb::io::writeGrid(os, make_nanovdb_grid("density", false));
    nanovdb::io::writeGrid(os, make_nanovdb_grid("temperature", false, 0.5, {1, -2, 3}, 1000), nanovdb::io::Codec::ZIP);
  }
  std::optional<NanoVdbGrid> d = read_nanovdb_grid(path, "density"), t = read_nanovdb_grid(path, "temperature");
  ASSERT_TRUE(d && t);
  EXPECT_FLOAT_EQ(t->values.sample(3, 4, 5).r, d->values.sample(3, 4, 5).r + 1000);
  // Resampled onto the same lattice, a grid keeps its values exactly.
  VoxelGrid r = nanovdb_resample(*t, *d);
  EXPECT_EQ(r.data, t->values.data);
  EXPECT_FALSE(read_nanovdb_grid(path, "velocity"));
  std::filesystem::remove_all(dir);
}

TEST(NanoVdb, DamagedFilesAreErrorsNamingTheFile) {
  const auto dir = test::temp_dir("nvdb-bad");
  const std::string ok = write_nanovdb(dir / "ok.nvdb", make_nanovdb_grid("density", true));
  ASSERT_EQ(error_of(ok), "");
  const std::vector<char> good = bytes_of(ok);
  const size_t g0 = grid_start("density");
  auto patched = [&](const char* file, size_t at, const void* value, size_t n) {
    std::vector<char> b = good;
    std::memcpy(&b[at], value, n);
    return write_bytes(dir / file, b);
  };
  const auto* tree = reinterpret_cast<const nanovdb::TreeData<3>*>(&good[g0 + sizeof(nanovdb::GridData)]);
  const size_t root_at = g0 + sizeof(nanovdb::GridData) + tree->mNodeOffset[3];
  using RootData = nanovdb::NanoRoot<float>::DataType;
  const auto* root = reinterpret_cast<const RootData*>(&good[root_at]);
  ASSERT_GE(root->mTableSize, 2u);
  const size_t tile0 = root_at + sizeof(RootData), tile_bytes = sizeof(RootData::Tile);
  const size_t child_field = tile0 + offsetof(RootData::Tile, child);

  EXPECT_TRUE(has(error_of((dir / "none.nvdb").string()), "none.nvdb: error: cannot open the file"));
  EXPECT_TRUE(has(error_of(write_bytes(dir / "short.nvdb", {'N', 'a', 'n', 'o'})), "short.nvdb: error: not a NanoVDB file"));
  EXPECT_TRUE(has(error_of(patched("magic.nvdb", 0, "XanoVDB0", 8)), "magic.nvdb: error: not a NanoVDB file"));
  const uint32_t old_version = 29u << 21 | 3u << 10;
  EXPECT_TRUE(has(error_of(patched("version.nvdb", 8, &old_version, 4)), "version 29.3.0; tray reads version 32.x"));
  const uint16_t blosc = 2;
  EXPECT_TRUE(has(error_of(patched("blosc.nvdb", 14, &blosc, 2)), "compressed with Blosc"));
  std::vector<char> cut(good.begin(), good.end() - 100);
  EXPECT_TRUE(has(error_of(write_bytes(dir / "cut.nvdb", cut)), "claims"));
  const uint32_t type_double = uint32_t(nanovdb::GridType::Double);
  EXPECT_TRUE(has(error_of(patched("type.nvdb", 16 + 32, &type_double, 4)), "holds double values"));
  const int64_t far = int64_t(1) << 40, odd = 8;
  EXPECT_TRUE(has(error_of(patched("far.nvdb", child_field, &far, 8)), "far.nvdb: error: grid \"density\": a node of 32^3 children lies outside"));
  EXPECT_TRUE(has(error_of(patched("odd.nvdb", child_field, &odd, 8)), "not aligned to 32 bytes"));
  std::vector<char> twice = good;
  std::memcpy(&twice[tile0 + tile_bytes], &twice[tile0], 8);  // the second tile's key = the first's
  EXPECT_TRUE(has(error_of(write_bytes(dir / "twice.nvdb", twice)), "the same tile twice"));
  const int32_t huge = 1 << 24;
  EXPECT_TRUE(has(error_of(patched("huge.nvdb", root_at + 12, &huge, 4)), "at most 2^20 are read"));
  // 2^28 voxels from a grid of a few hundred kilobytes: more than 16 a byte.
  int32_t wide_box[3];
  std::memcpy(wide_box, &good[root_at], 12);
  wide_box[0] += 1023, wide_box[1] += 511, wide_box[2] += 511;
  EXPECT_TRUE(has(error_of(patched("wide.nvdb", root_at + 12, wide_box, 12)), "more than tray makes dense from a grid of"));
  const uint32_t table = 1u << 30;
  EXPECT_TRUE(has(error_of(patched("table.nvdb", root_at + 24, &table, 4)), "runs past the grid's bytes"));
  const uint64_t claim = uint64_t(1) << 33;  // a ZIP grid claiming 8 GiB from a few kilobytes
  const std::string zip = write_nanovdb(dir / "zip.nvdb", make_nanovdb_grid("density", false), nanovdb::io::Codec::ZIP);
  std::vector<char> bomb = bytes_of(zip);
  std::memcpy(&bomb[16], &claim, 8);
  EXPECT_TRUE(has(error_of(write_bytes(dir / "bomb.nvdb", bomb)), "more than ZIP can expand"));
  std::filesystem::remove_all(dir);
}

// A density must not be negative; a level set (signed distances) says what it is instead.
TEST(NanoVdb, NegativeDensitiesAndLevelSetsAreRefused) {
  const auto dir = test::temp_dir("nvdb-sdf");
  for (auto cls : {nanovdb::GridClass::FogVolume, nanovdb::GridClass::LevelSet}) {
    nanovdb::GridBuilder<float> builder(0.5f, cls);
    auto acc = builder.getAccessor();
    for (int i = -3; i <= 3; ++i) acc.setValue(nanovdb::Coord(i, 0, 0), float(i) * 0.1f);
    const std::string path = write_nanovdb(dir / "g.nvdb", builder.getHandle<>(1.0, nanovdb::Vec3d(0), "density"));
    std::optional<NanoVdbGrid> g = read_nanovdb_grid(path, "density");
    ASSERT_TRUE(g);
    const std::string e = test::input_error_of([&] { require_non_negative(*g, path); });
    if (cls == nanovdb::GridClass::LevelSet)
      EXPECT_TRUE(has(e, "g.nvdb: error: grid \"density\" is a level set (signed distances to a surface), not densities")) << e;
    else
      EXPECT_TRUE(has(e, "the value -0.3 at (-3, 0, 0) is negative")) << e;
  }
  std::filesystem::remove_all(dir);
}

// Bytes flipped anywhere in a file (a fixed seed): each read either succeeds or is an
// InputError, and never reads outside the file's grid (the sanitizer builds check that).
TEST(NanoVdb, FlippedBytesAreRefusedOrReadSafely) {
  const auto dir = test::temp_dir("nvdb-flip");
  // A float grid, and a quantised one of leaves of their own widths.
  const std::vector<char> good[2] = {bytes_of(write_nanovdb(dir / "ok.nvdb", make_nanovdb_grid("density", true))),
                                     bytes_of(write_nanovdb(dir / "fpn.nvdb", make_nanovdb_grid<nanovdb::FpN>("density", true)))};
  Pcg32 rng(11, 1);
  int refused = 0;
  for (int n = 0; n < 400; ++n) {
    std::vector<char> b = good[n % 2];
    for (int f = 0; f < 4; ++f) {
      // Mostly the header, the record and the grid's top structures, where offsets live.
      const size_t span = rng.next_float() < 0.7f ? std::min<size_t>(b.size(), 4096) : b.size();
      b[std::min(size_t(rng.next_float() * float(span)), b.size() - 1)] ^= char(1 + rng.next_below(255));
    }
    const std::string path = write_bytes(dir / "flip.nvdb", b);
    try {
      read_nanovdb_grid(path, "density");
    } catch (const InputError& e) {
      EXPECT_TRUE(has(e.what(), "flip.nvdb: error:")) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
  std::filesystem::remove_all(dir);
}

// A JSON medium's grid from a .nvdb file is the same medium as the same values given inline
// over the box that the file's map gives them.
TEST(NanoVdb, AJsonGridFromAFileIsTheInlineGridOverItsBox) {
  const auto dir = test::temp_dir("nvdb-json");
  write_nanovdb(dir / "smoke.nvdb", make_nanovdb_grid("smoke", false, 0.5, {1, -2, 3}));
  std::optional<NanoVdbGrid> g = read_nanovdb_grid((dir / "smoke.nvdb").string(), "smoke");
  ASSERT_TRUE(g);
  const std::string head = R"({"camera": {"type": "pinhole", "fov": 40, "look_at": {"eye": [0, 0, -10], "target": [0, 0, 0], "up": [0, 1, 0]}},
    "media": [{"name": "smoke", "sigma_a": 1, "sigma_s": 2, "grid": )";
  const std::string tail = "}]}";
  std::ofstream(dir / "file.json") << head << R"({"file": "smoke.nvdb", "name": "smoke"})" << tail;
  Scene from_file = load_scene_json((dir / "file.json").string());
  ASSERT_EQ(from_file.media.size(), 1u);
  // Voxel centres sit at index points: the box runs half a voxel (0.25) beyond the first and last.
  const Vec3 lo(1 + 0.5f * (float(g->lo[0]) - 0.5f), -2 + 0.5f * (float(g->lo[1]) - 0.5f), 3 + 0.5f * (float(g->lo[2]) - 0.5f));
  const Vec3 hi = lo + Vec3(0.5f * float(g->values.nx), 0.5f * float(g->values.ny), 0.5f * float(g->values.nz));
  std::string inline_grid = fmt::format(R"({{"resolution": [{}, {}, {}], "min": [{}, {}, {}], "max": [{}, {}, {}], "density": [)", g->values.nx,
                                        g->values.ny, g->values.nz, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
  for (size_t i = 0; i < g->values.data.size(); ++i) inline_grid += fmt::format("{}{}", i ? ", " : "", g->values.data[i]);
  std::ofstream(dir / "inline.json") << head << inline_grid << "]}" << tail;
  Scene inlined = load_scene_json((dir / "inline.json").string());
  Pcg32 rng(3, 1);
  for (int n = 0; n < 500; ++n) {
    const Vec3 p = lo + (hi - lo) * Vec3(rng.next_float(), rng.next_float(), rng.next_float());
    EXPECT_NEAR(from_file.media[0].at(p).sigma_s.g, inlined.media[0].at(p).sigma_s.g, 1e-5f);
  }
  EXPECT_EQ(from_file.media[0].majorant.r, inlined.media[0].majorant.r);
  // Errors name the file and the key.
  std::ofstream(dir / "missing.json") << head << R"({"file": "smoke.nvdb"})" << tail;
  EXPECT_TRUE(has(test::input_error_of([&] { load_scene_json((dir / "missing.json").string()); }), "holds no grid named \"density\""));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
