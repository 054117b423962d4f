// Mitsuba's grid volume files: values, order and box as written; every malformed header or
// size an error naming the file, before any voxel is allocated.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "io/scene_json.h"
#include "io/volume_io.h"
#include "test_util.h"

namespace tray {
namespace {

// A .vol file: the header's fields as given, then `values` as float32.
std::string write_vol(const std::filesystem::path& path, std::vector<int32_t> fields, const std::vector<float>& box,
                      const std::vector<float>& values, const char* magic = "VOL", uint8_t version = 3) {
  std::ofstream f(path, std::ios::binary);
  f.write(magic, 3);
  f.put(char(version));
  for (int32_t v : fields) f.write(reinterpret_cast<const char*>(&v), 4);  // encoding, x, y, z, channels
  for (float v : box) f.write(reinterpret_cast<const char*>(&v), 4);
  for (float v : values) f.write(reinterpret_cast<const char*>(&v), 4);
  return path.string();
}

TEST(MitsubaVol, ReadsValuesInOrderAndTheBox) {
  const auto dir = test::temp_dir("vol");
  std::vector<float> v(3 * 2 * 2);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i);
  Bounds3 box;
  VoxelGrid g = read_mitsuba_vol(write_vol(dir / "a.vol", {1, 3, 2, 2, 1}, {-1, 0, 2, 1, 4, 3}, v), box);
  EXPECT_EQ(g.nx, 3);
  EXPECT_EQ(g.ny, 2);
  EXPECT_EQ(g.nz, 2);
  EXPECT_EQ(g.sample(2, 0, 0).r, 2.0f);  // x fastest, then y, then z
  EXPECT_EQ(g.sample(0, 1, 0).g, 3.0f);
  EXPECT_EQ(g.sample(1, 1, 1).b, 10.0f);
  EXPECT_EQ(box.lo, Vec3(-1, 0, 2));
  EXPECT_EQ(box.hi, Vec3(1, 4, 3));
  // Three channels: one colour a voxel.
  VoxelGrid c = read_mitsuba_vol(write_vol(dir / "c.vol", {1, 2, 1, 1, 3}, {0, 0, 0, 1, 1, 1}, {1, 2, 3, 4, 5, 6}), box);
  EXPECT_EQ(c.sample(1, 0, 0).r, 4.0f);
  EXPECT_EQ(c.sample(1, 0, 0).b, 6.0f);
  std::filesystem::remove_all(dir);
}

TEST(MitsubaVol, MalformedFilesAreErrorsNamingTheFile) {
  const auto dir = test::temp_dir("vol-bad");
  auto error = [&](const std::string& path) {
    Bounds3 box;
    return test::input_error_of([&] { read_mitsuba_vol(path, box); });
  };
  const std::vector<float> box{0, 0, 0, 1, 1, 1};
  const std::string ok = write_vol(dir / "ok.vol", {1, 2, 1, 1, 1}, box, {1, 2});
  EXPECT_EQ(error(ok), "");
  auto has = [](const std::string& message, const std::string& what) { return message.find(what) != std::string::npos; };
  EXPECT_TRUE(has(error(write_vol(dir / "m.vol", {1, 2, 1, 1, 1}, box, {1, 2}, "VOX")), "m.vol: error: not a grid volume"));
  EXPECT_TRUE(has(error(write_vol(dir / "v.vol", {1, 2, 1, 1, 1}, box, {1, 2}, "VOL", 2)), "version 2"));
  EXPECT_TRUE(has(error(write_vol(dir / "e.vol", {3, 2, 1, 1, 1}, box, {1, 2})), "encoding 3"));
  EXPECT_TRUE(has(error(write_vol(dir / "ch.vol", {1, 2, 1, 1, 2}, box, {1, 2, 3, 4})), "2 channels"));
  EXPECT_TRUE(has(error(write_vol(dir / "z.vol", {1, 0, 1, 1, 1}, box, {})), "a resolution of 0 voxels"));
  EXPECT_TRUE(has(error(write_vol(dir / "n.vol", {1, -5, 1, 1, 1}, box, {})), "resolution of 4294967291"));
  EXPECT_TRUE(has(error(write_vol(dir / "h.vol", {1, 1 << 20, 1 << 20, 1 << 20, 1}, box, {1})), "more than 2^27 voxels"));
  EXPECT_TRUE(has(error(write_vol(dir / "t.vol", {1, 2, 2, 1, 1}, box, {1, 2, 3})), "60 bytes, but a 2x2x1 grid of 1 channel takes 64"));
  EXPECT_TRUE(has(error(write_vol(dir / "l.vol", {1, 2, 1, 1, 1}, box, {1, 2, 3})), "takes 56"));
  EXPECT_TRUE(has(error(write_vol(dir / "neg.vol", {1, 2, 1, 1, 1}, box, {1, -2})), "voxel 1 holds -2"));
  EXPECT_TRUE(has(error(write_vol(dir / "nan.vol", {1, 2, 1, 1, 1}, box, {1, std::nanf("")})), "voxel 1 holds"));
  {
    std::ofstream(dir / "short.vol") << "VOL";
  }
  EXPECT_TRUE(has(error((dir / "short.vol").string()), "shorter than its 48-byte header"));
  EXPECT_TRUE(has(error((dir / "none.vol").string()), "none.vol: error: cannot open the file"));
  EXPECT_TRUE(has(error("/dev/zero"), "/dev/zero: error: not a regular file"));
  std::filesystem::remove_all(dir);
}

// A JSON medium's grid from a file: its densities, and its box unless min and max are given.
TEST(MitsubaVol, JsonGridsReadFiles) {
  const auto dir = test::temp_dir("vol-json");
  write_vol(dir / "smoke.vol", {1, 2, 1, 1, 1}, {0, 0, 0, 2, 1, 1}, {1, 3});
  auto scene = [&](const std::string& grid) {
    const auto path = dir / "s.json";
    std::ofstream(path) << R"({"media": [{"name": "smoke", "sigma_s": 2, "grid": )" << grid
                        << R"(}], "camera": {"medium": "smoke", "look_at": {"eye": [0, 0, 5], "target": [0, 0, 0]}}})";
    return load_scene_json(path.string());
  };
  Scene a = scene(R"({"file": "smoke.vol"})");
  a.prepare();
  EXPECT_FLOAT_EQ(a.media[0].at(Vec3(0.5f, 0.5f, 0.5f)).sigma_s.r, 2.0f);  // the first voxel's centre in the file's box
  EXPECT_FLOAT_EQ(a.media[0].at(Vec3(1.5f, 0.5f, 0.5f)).sigma_s.r, 6.0f);
  Scene b = scene(R"({"file": "smoke.vol", "min": [0, 0, 0], "max": [4, 1, 1]})");
  EXPECT_FLOAT_EQ(b.media[0].at(Vec3(3, 0.5f, 0.5f)).sigma_s.r, 6.0f);
  auto error = [&](const std::string& grid) { return test::input_error_of([&] { scene(grid); }); };
  EXPECT_NE(error(R"({"file": "smoke.vol", "resolution": [2, 1, 1]})").find("media[0].grid.file: give a file"), std::string::npos);
  EXPECT_NE(error(R"({"file": "fog.vol"})").find("fog.vol: error: cannot open the file"), std::string::npos);
  EXPECT_NE(error(R"({"file": "smoke.vol", "emission_scale": [1]})").find("media[0].grid.emission_scale: expected 2 numbers"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tray
