// Hostile and malformed input: every case of tests/bad-input/cases.txt is refused with exit
// status 2 and a message that names the file (and the line, where the format has lines), with no
// image written and no file changed. And outputs that cannot be written: the render says so,
// exits with status 1, and leaves the images of an earlier render as they were.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "io/film_io.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

struct BadCase {
  int line;                        // in cases.txt
  std::string command;             // render, resume or merge
  std::vector<std::string> files;  // relative to tests/bad-input
  std::string message;             // begins with the file it names: relative to tests/bad-input, or absolute
};

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<BadCase> read_cases(const fs::path& manifest) {
  std::ifstream in(manifest);
  std::vector<BadCase> cases;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    size_t bar = line.find(" | ");
    if (bar == std::string::npos) {
      ADD_FAILURE() << "cases.txt:" << n << ": no \" | \" before the message";
      continue;
    }
    BadCase c{n, "", {}, trim(line.substr(bar + 3))};
    std::istringstream words(line.substr(0, bar));
    words >> c.command;
    for (std::string w; words >> w;) c.files.push_back(w);
    cases.push_back(c);
  }
  return cases;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Every file under a folder, by its path relative to the folder, with its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = bytes_of(e.path());
  return files;
}

std::string quoted(const fs::path& p) {
  std::string q = p.string();
  q.insert(q.begin(), '\'');
  q.push_back('\'');
  return q;
}

TEST(BadInput, EveryCaseIsRefusedAndNamesTheFileAndTheProblem) {
  const fs::path source = fs::path(TRAY_SOURCE_DIR) / "tests" / "bad-input";
  const fs::path dir = test::temp_dir("bad-input"), in = dir / "in", out = dir / "out.exr";
  // A copy, so that a case which wrongly wrote (a resumed checkpoint, say) cannot change the sources.
  fs::copy(source, in, fs::copy_options::recursive);
  const std::vector<BadCase> cases = read_cases(source / "cases.txt");
  EXPECT_GE(cases.size(), 40u);
  const auto before = snapshot(in);

  for (const BadCase& c : cases) {
    SCOPED_TRACE("cases.txt:" + std::to_string(c.line));
    ASSERT_FALSE(c.files.empty());
    for (const auto& f : c.files) ASSERT_TRUE(fs::exists(in / f)) << f;
    std::string cmd = test::tray_binary();
    if (c.command == "render" && c.files.size() == 1) {
      cmd += " render " + quoted(in / c.files[0]) + " -q -o " + quoted(out);
    } else if (c.command == "resume" && c.files.size() == 2) {
      cmd += " render " + quoted(in / c.files[1]) + " --resume " + quoted(in / c.files[0]) + " -q -o " + quoted(out);
    } else if (c.command == "merge") {
      cmd += " merge";
      for (const auto& f : c.files) (cmd += ' ') += quoted(in / f);
      cmd += " -o " + quoted(out);
    } else {
      ADD_FAILURE() << "unknown command or wrong number of files: " << c.command;
      continue;
    }
    test::CommandResult r = test::run(cmd);
    std::string expected = c.message[0] == '/' ? c.message : in.string() + "/" + c.message;
    EXPECT_EQ(r.status, 2) << c.files[0] << ": " << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << "expected: " << expected << "\n  output: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.files[0];
    fs::remove(out);
  }

  const auto after = snapshot(in);
  for (const auto& [name, bytes] : after) {
    auto it = before.find(name);
    EXPECT_TRUE(it != before.end()) << "a case left a new file: " << name;
    if (it != before.end()) {
      EXPECT_TRUE(it->second == bytes) << "a case changed " << name;
    }
  }
  for (const auto& [name, bytes] : before) EXPECT_TRUE(after.count(name)) << "a case removed " << name;
  fs::remove_all(dir);
}

const char* kScene = R"({
  "render": {"resolution": [96, 64], "spp": 2},
  "camera": {"look_at": {"eye": [0, 0, 3], "target": [0, 0, 0]}},
  "materials": [{"name": "m", "type": "lambertian", "albedo": 0.5}],
  "shapes": [{"type": "sphere", "material": "m"}],
  "lights": [{"type": "infinite", "radiance": 1}]
})";

// Films made, with valid checksums, to hold what no render writes: the command line's limits and
// the exact sums' range hold for them too.
TEST(BadInput, CraftedFilmsAreRefused) {
  const fs::path dir = test::temp_dir("crafted-films"), out = dir / "out.exr";
  std::ofstream(dir / "scene.json") << kScene;
  // Settings beyond --spp's and --max-depth's limits, for a resume without the scene.
  for (const std::string& settings : {std::string(R"({"spp": 2000000000})"), std::string(R"({"max_depth": -1})")}) {
    write_film((dir / "c.exr").string(), Film(96, 64), FilmInfo{(dir / "scene.json").string(), 1, 0, 0, 2, settings});
    auto r = test::run(test::tray_binary() + " render --resume " + quoted(dir / "c.exr") + " -q -o " + quoted(out));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find((dir / "c.exr").string() + ": error: the checkpoint's settings are damaged: "), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // Parts that hold, together, more samples in a pixel than a render takes: merging them would
  // overflow the sums before their overlap is found.
  Film full(2, 2);
  for (FilmPixel& p : full.pixels()) p.count = kMaxFilmSamples;
  write_film((dir / "a.exr").string(), full, FilmInfo{"s.json", 1, 0, 0, kMaxFilmSamples, "{}"});
  write_film((dir / "b.exr").string(), full, FilmInfo{"s.json", 1, 0, kMaxFilmSamples - 1, kMaxFilmSamples, "{}"});
  auto r = test::run(test::tray_binary() + " merge " + quoted(dir / "a.exr") + " " + quoted(dir / "b.exr") + " -o " + quoted(out));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "b.exr").string() + ": error: with the parts before it, a pixel has more than 16777216 samples"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

struct OutputFailure : ::testing::Test {
  fs::path dir = test::temp_dir("output-failure");
  fs::path scene = dir / "scene.json";
  void SetUp() override { std::ofstream(scene) << kScene; }
  void TearDown() override { fs::remove_all(dir); }
  std::string render(const std::string& outputs) { return test::tray_binary() + " render " + quoted(scene) + " -q " + outputs; }
  // Nothing but the scene and the given files: no temporary file left behind.
  void expect_only(std::initializer_list<std::string> names) {
    std::set<std::string> expected(names), found;
    expected.insert("scene.json");
    for (const auto& e : fs::directory_iterator(dir)) found.insert(e.path().filename().string());
    EXPECT_EQ(found, expected);
  }
};

TEST_F(OutputFailure, AFullDiskLeavesTheEarlierImagesAsTheyWere) {
  fs::path exr = dir / "out.exr", png = dir / "out.png";
  ASSERT_EQ(test::run(render("-o " + quoted(exr) + " -o " + quoted(png) + " --spp 1")).status, 0);
  std::string old_exr = bytes_of(exr), old_png = bytes_of(png);
  ASSERT_GT(old_exr.size(), 4096u);
  // Files may grow to a few KiB (ulimit -f 4: 2 KiB in dash, 4 in bash), less than either image,
  // and root is bound by it too: writes past it fail as on a full disk (EFBIG, SIGXFSZ ignored).
  auto r = test::run("sh -c \"trap '' XFSZ; ulimit -f 4; exec " + render("-o " + quoted(exr) + " -o " + quoted(png)) + "\"");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(exr.string() + ": cannot write the image"), std::string::npos) << r.output;
  EXPECT_TRUE(bytes_of(exr) == old_exr) << "the earlier image was changed";
  EXPECT_TRUE(bytes_of(png) == old_png) << "the earlier image was changed";
  expect_only({"out.exr", "out.png"});
}

TEST_F(OutputFailure, AFileWhereTheFolderShouldBeFailsBeforeRendering) {
  std::ofstream(dir / "file") << "not a folder";
  auto r = test::run(render("-o " + quoted(dir / "file" / "out.exr")));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "file" / "out.exr").string() + ": cannot write"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Mrays/s"), std::string::npos) << "it rendered first: " << r.output;
  expect_only({"file"});
}

TEST_F(OutputFailure, AFolderThatTakesNoFilesIsReported) {
  // /proc takes no new files, even from root (for whom the folder looks writable).
  auto r = test::run(render("-o /proc/tray-bad-input-test.exr"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("/proc/tray-bad-input-test.exr: cannot write"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/proc/tray-bad-input-test.exr"));
}

}  // namespace
}  // namespace tray
