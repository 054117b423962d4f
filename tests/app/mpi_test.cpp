// Distributed rendering: mpirun with 1, 2 and 3 ranks gives the bits of a one-process render.
#include <gtest/gtest.h>

#include <fstream>

#include "render/distributed.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

TEST(Distributed, SamplesAreSplitIntoContiguousBlocks) {
  for (int size : {1, 2, 3, 7}) {
    uint64_t next = 5;
    for (int r = 0; r < size; ++r) {
      uint64_t b, e;
      split_samples(5, 27, r, size, b, e);
      EXPECT_EQ(b, next);
      EXPECT_LE(e - b, 22u / uint64_t(size) + 1);
      next = e;
    }
    EXPECT_EQ(next, 27u);
  }
}

TEST(Distributed, MpirunGivesTheBitsOfOneProcess) {
  if (!built_with_mpi()) GTEST_SKIP() << "tray is built without MPI";
  if (test::run("command -v mpirun").status != 0) GTEST_SKIP() << "mpirun is not installed";
  auto dir = test::temp_dir("mpi");
  std::string scene = (dir / "s.json").string();
  std::ofstream(scene) << R"({
    "render": {"resolution": [32, 24], "spp": 10, "max_depth": 5, "seed": 4},
    "camera": {"fov": 45, "look_at": {"eye": [0, 1, 4], "target": [0, 0.5, 0]}},
    "materials": [{"name": "a", "type": "lambertian", "albedo": [0.8, 0.4, 0.2]}],
    "shapes": [
      {"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"},
      {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "a"},
      {"type": "disc", "center": [0, 2.5, 0], "normal": [0, -1, 0], "radius": 0.7, "emission": {"radiance": 4}}
    ]
  })";
  auto read = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  std::string args = " render " + scene + " -q --exr-float --threads 1 -o ";
  ASSERT_EQ(test::run(test::tray_binary() + args + (dir / "one.exr").string()).status, 0);
  // The separate accounts and the filtered image too.
  std::string filtered = " --denoise atrous --aovs ";
  ASSERT_EQ(test::run(test::tray_binary() + args + (dir / "f1.exr").string() + filtered + (dir / "a1.exr").string()).status, 0);
  std::string mpirun = "mpirun --oversubscribe --allow-run-as-root -np ";
  for (int n : {2, 3}) {
    std::string k = std::to_string(n);
    auto out = dir / ("n" + k + ".exr");
    auto r = test::run(mpirun + k + " " + test::tray_binary() + args + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(read(dir / "one.exr"), read(out)) << n << " ranks";
    auto f = test::run(mpirun + k + " " + test::tray_binary() + args + (dir / ("f" + k + ".exr")).string() + filtered +
                       (dir / ("a" + k + ".exr")).string());
    ASSERT_EQ(f.status, 0) << f.output;
    EXPECT_EQ(read(dir / "f1.exr"), read(dir / ("f" + k + ".exr"))) << n << " ranks, filtered";
    EXPECT_EQ(read(dir / "f1.noisy.exr"), read(dir / ("f" + k + ".noisy.exr"))) << n << " ranks, as rendered";
    EXPECT_EQ(read(dir / "a1.exr"), read(dir / ("a" + k + ".exr"))) << n << " ranks, accounts";
  }
  // Under mpirun, options that need one process are refused clearly.
  auto bad = test::run(mpirun + "2 " + test::tray_binary() + args + (dir / "x.exr").string() + " --time 5s");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("not under mpirun"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace tray
