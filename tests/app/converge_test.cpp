// `tray converge` on a tiny scene, and `tray render --denoise`.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "io/image_io.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

const char* kScene = R"({
  "render": {"resolution": [12, 8], "spp": 4},
  "camera": {"look_at": {"eye": [0, 0, 3], "target": [0, 0, 0]}},
  "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
  "shapes": [{"type": "sphere", "material": "m"},
             {"type": "quad", "corner": [-4, -1, 4], "edge_u": [8, 0, 0], "edge_v": [0, 0, -8], "material": "m"}],
  "lights": [{"type": "infinite", "radiance": 1}]
})";

struct ConvergeCli : ::testing::Test {
  fs::path dir = test::temp_dir("converge");
  std::string scene = (dir / "scene.json").string();
  void SetUp() override { std::ofstream(scene) << kScene; }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST_F(ConvergeCli, WritesOneRowPerSamplerDenoiserAndSampleCount) {
  auto ref = test::run(test::tray_binary() + " render '" + scene + "' -o '" + path("ref.exr") + "' --spp 64 --exr-float -q");
  ASSERT_EQ(ref.status, 0) << ref.output;
  auto r = test::run(test::tray_binary() + " converge '" + scene + "' --ref '" + path("ref.exr") +
                     "' --sampler independent,sobol --denoise none,atrous --max-spp 2 --csv '" + path("c.csv") +
                     "' --plot '" + path("c.svg") + "' --threads 2 --repeat 2 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  auto rows = read_csv(path("c.csv"));
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"sampler", "denoiser", "spp", "seconds", "relmse", "rmse"}));
  std::set<std::string> seen;
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 6u);
    seen.insert(rows[i][0] + "/" + rows[i][1] + "/" + rows[i][2]);
    EXPECT_GE(std::stod(rows[i][3]), 0);
    double relmse = std::stod(rows[i][4]);
    EXPECT_TRUE(relmse > 0 && relmse < 10) << relmse;
    EXPECT_GT(std::stod(rows[i][5]), 0);
  }
  EXPECT_EQ(seen, (std::set<std::string>{"independent/none/1", "independent/none/2", "independent/atrous/1",
                                         "independent/atrous/2", "sobol/none/1", "sobol/none/2", "sobol/atrous/1",
                                         "sobol/atrous/2"}));
  std::ifstream svg(path("c.svg"));
  std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  EXPECT_NE(text.find("sobol + atrous"), std::string::npos);
}

TEST_F(ConvergeCli, MeasuresCpuTimeWhenAsked) {
  auto ref = test::run(test::tray_binary() + " render '" + scene + "' -o '" + path("ref.exr") + "' --spp 8 -q");
  ASSERT_EQ(ref.status, 0) << ref.output;
  auto r = test::run(test::tray_binary() + " converge '" + scene + "' --ref '" + path("ref.exr") +
                     "' --denoise jensen --max-spp 3 --cpu-time --csv '" + path("c.csv") + "' -q");
  ASSERT_EQ(r.status, 0) << r.output;
  auto rows = read_csv(path("c.csv"));
  ASSERT_EQ(rows.size(), 4u);  // 1, 2 and the last count, 3
  EXPECT_EQ(rows[3][0] + "/" + rows[3][1] + "/" + rows[3][2], "independent/jensen/3");
  EXPECT_GE(std::stod(rows[3][3]), 0);
}

TEST_F(ConvergeCli, BadArgumentsExitWithStatusTwo) {
  auto ref = test::run(test::tray_binary() + " render '" + scene + "' -o '" + path("ref.exr") + "' --spp 1 -q");
  ASSERT_EQ(ref.status, 0) << ref.output;
  auto s = test::run(test::tray_binary() + " converge '" + scene + "' --ref '" + path("ref.exr") + "' --sampler fancy");
  EXPECT_EQ(s.status, 2) << s.output;
  auto d = test::run(test::tray_binary() + " converge '" + scene + "' --ref '" + path("ref.exr") + "' --denoise magic");
  EXPECT_EQ(d.status, 2) << d.output;
  auto m = test::run(test::tray_binary() + " converge '" + scene + "' --ref '" + path("missing.exr") + "'");
  EXPECT_EQ(m.status, 2) << m.output;
}

// A mesh on its own takes --up as tray render does: a slab thin along x lies flat with x up and
// converges to the reference rendered so; stood on its edge (the default, y up) it does not.
// (At 64 spp the first measures 0.004, its noise; the second 0.013.)
TEST_F(ConvergeCli, MeshesOnTheirOwnTakeTheUpAxisOfRender) {
  std::ofstream(path("slab.obj")) << "v 0 0 0\nv 0 6 0\nv 0 6 6\nv 0 0 6\nv 0.2 0 0\nv 0.2 6 0\nv 0.2 6 6\nv 0.2 0 6\n"
                                     "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
  auto ref = test::run(test::tray_binary() + " render '" + path("slab.obj") + "' --up x --resolution 48x48 --spp 1024 -o '" +
                       path("ref.exr") + "' -q");
  ASSERT_EQ(ref.status, 0) << ref.output;
  auto relmse = [&](const std::string& up) {
    auto r = test::run(test::tray_binary() + " converge '" + path("slab.obj") + "' --ref '" + path("ref.exr") + "' " + up +
                       " --max-spp 64 --csv '" + path("c.csv") + "' -q");
    EXPECT_EQ(r.status, 0) << r.output;
    auto rows = read_csv(path("c.csv"));
    return rows.size() == 8 ? std::stod(rows[7][4]) : -1.0;  // 1, 2, ..., 64 spp
  };
  const double stood = relmse("--up x"), lying = relmse("");
  EXPECT_GT(stood, 0);
  EXPECT_LT(stood * 2, lying) << stood << " against " << lying;
  auto scene_up = test::run(test::tray_binary() + " converge '" + scene + "' --ref '" + path("ref.exr") + "' --up z");
  EXPECT_EQ(scene_up.status, 2) << scene_up.output;
  EXPECT_NE(scene_up.output.find("--up: only for a mesh"), std::string::npos) << scene_up.output;
}

TEST_F(ConvergeCli, RenderDenoiseWritesTheFilteredAndTheNoisyImage) {
  for (const char* d : {"jensen", "atrous"}) {
    std::string out = path(std::string(d) + ".exr");
    auto r = test::run(test::tray_binary() + " render '" + scene + "' -o '" + out + "' --denoise " + d + " -q");
    ASSERT_EQ(r.status, 0) << r.output;
    Image filtered = read_exr(out);
    Image noisy = read_exr(path(std::string(d) + ".noisy.exr"));
    EXPECT_EQ(filtered.width, 12);
    EXPECT_EQ(noisy.width, 12);
    EXPECT_NE(filtered.rgb, noisy.rgb) << d;
  }
  auto bad = test::run(test::tray_binary() + " render '" + scene + "' -o '" + path("x.exr") + "' --denoise magic -q");
  EXPECT_EQ(bad.status, 2) << bad.output;
}

}  // namespace
}  // namespace tray
