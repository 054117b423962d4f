// Distributed rendering: mpirun with 1, 2 and 3 ranks gives the bits of a one-process render,
// also when the ranks were stopped (by a time budget, by a signal) and resumed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>

#include "io/film_io.h"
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

const char* kScene = R"({
    "render": {"resolution": [32, 24], "spp": 10, "max_depth": 5, "seed": 4},
    "camera": {"fov": 45, "look_at": {"eye": [0, 1, 4], "target": [0, 0.5, 0]}},
    "materials": [{"name": "a", "type": "lambertian", "albedo": [0.8, 0.4, 0.2]}],
    "shapes": [
      {"type": "quad", "corner": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6], "material": "a"},
      {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "a"},
      {"type": "disc", "center": [0, 2.5, 0], "normal": [0, -1, 0], "radius": 0.7, "emission": {"radiance": 4}}
    ]
  })";

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

const std::string kMpirun = "mpirun --oversubscribe --allow-run-as-root -np ";

#define SKIP_WITHOUT_MPI()                                                                   \
  if (!built_with_mpi()) GTEST_SKIP() << "tray is built without MPI";                        \
  if (test::run("command -v mpirun").status != 0) GTEST_SKIP() << "mpirun is not installed"

TEST(Distributed, RankFilesAreNamedAfterTheirSet) {
  EXPECT_EQ(rank_file("out/ck.exr", 2), "out/ck.rank2.exr");
  EXPECT_EQ(rank_set_of("out/ck.rank2.exr"), "out/ck.exr");
  EXPECT_EQ(rank_set_of(rank_file("a.b.exr", 17)), "a.b.exr");
  for (const char* not_a_rank : {"ck.exr", "ck.rank.exr", "ck.rankx.exr", "ck.rank2b.exr"}) EXPECT_EQ(rank_set_of(not_a_rank), "") << not_a_rank;
}

TEST(Distributed, MpirunGivesTheBitsOfOneProcess) {
  SKIP_WITHOUT_MPI();
  auto dir = test::temp_dir("mpi");
  std::string scene = (dir / "s.json").string();
  std::ofstream(scene) << kScene;
  std::string args = " render " + scene + " -q --exr-float --threads 1 -o ";
  ASSERT_EQ(test::run(test::tray_binary() + args + (dir / "one.exr").string()).status, 0);
  // The separate accounts and the filtered image too.
  std::string filtered = " --denoise atrous --aovs ";
  ASSERT_EQ(test::run(test::tray_binary() + args + (dir / "f1.exr").string() + filtered + (dir / "a1.exr").string()).status, 0);
  const std::string& mpirun = kMpirun;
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
  // An error that every rank meets is said once, by rank 0.
  auto missing = test::run(mpirun + "3 " + test::tray_binary() + " render " + (dir / "missing.json").string() + " -q");
  EXPECT_EQ(missing.status, 2) << missing.output;
  const std::string said = (dir / "missing.json").string() + ": error: cannot open";
  const size_t first = missing.output.find(said);
  EXPECT_NE(first, std::string::npos) << missing.output;
  EXPECT_EQ(missing.output.find(said, first + 1), std::string::npos) << "said more than once:\n" << missing.output;
  // Under mpirun, options that need one process are refused clearly.
  auto bad = test::run(mpirun + "2 " + test::tray_binary() + args + (dir / "x.exr").string() + " --preview-every 5s");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("not under mpirun"), std::string::npos) << bad.output;
}

// Every rank keeps its own checkpoint: a budgeted or signalled render resumes on as many ranks
// to the bits of one uninterrupted process, and the ranks' files merge into the image so far.
TEST(Distributed, StoppedRanksResumeToTheBitsOfOneProcess) {
  SKIP_WITHOUT_MPI();
  auto dir = test::temp_dir("mpi-resume");
  std::string scene = (dir / "s.json").string();
  std::ofstream(scene) << kScene;
  auto at = [&](const std::string& name) { return (dir / name).string(); };
  const std::string tray = std::string(" ").append(test::tray_binary()).append(" render ");
  const std::string opts = " -q --exr-float --threads 1 --spp 3000 --aovs ";
  auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run(test::tray_binary() + " render " + scene + opts + at("one-aovs.exr") + " -o " + at("one.exr")).status, 0);
  const double seconds_3000 = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Stopped by a time budget.
  auto b = test::run(kMpirun + "2" + tray + scene + opts + at("b-aovs.exr") + " --time 0.3s --checkpoint " + at("ck.exr") + " -o " + at("b.exr"));
  ASSERT_EQ(b.status, 0) << b.output;
  ASSERT_TRUE(fs::exists(at("ck.rank0.exr")) && fs::exists(at("ck.rank1.exr"))) << b.output;
  FilmInfo info;
  Film part = read_film(at("ck.rank1.exr"), info);
  EXPECT_EQ(info.sample_begin, 1500u);  // rank 1's block
  bool stopped = part.at(0, 0).count < 1500;
  // Resumed on another number of ranks, or without mpirun: refused, saying how to resume.
  auto three = test::run(kMpirun + "3" + tray + "--resume " + at("ck.exr") + " -q");
  EXPECT_EQ(three.status, 2);
  EXPECT_NE(three.output.find("resume the set with mpirun -np 2 tray render --resume " + at("ck.exr")), std::string::npos) << three.output;
  auto one_of = test::run(kMpirun + "2" + tray + "--resume " + at("ck.rank0.exr") + " -q");
  EXPECT_EQ(one_of.status, 2);
  EXPECT_NE(one_of.output.find("--resume takes the name of the set of checkpoints: " + at("ck.exr")), std::string::npos) << one_of.output;
  auto alone = test::run(test::tray_binary() + " render --resume " + at("ck.rank1.exr") + " -q");
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.output.find(at("ck.rank1.exr") + ": error: the checkpoint is rank 1's of a render on 2 MPI ranks"), std::string::npos)
      << alone.output;
  // A rank whose file is damaged stops every rank (none waits for it), with its message.
  fs::copy_file(at("ck.rank1.exr"), at("ck1.exr"));
  std::ofstream(at("ck.rank1.exr"), std::ios::trunc) << "damaged";
  auto d = test::run("timeout 120 " + kMpirun + "2" + tray + "--resume " + at("ck.exr") + " -q");
  EXPECT_EQ(d.status, 2) << d.output;
  EXPECT_NE(d.output.find(at("ck.rank1.exr") + ": error: not a valid OpenEXR file"), std::string::npos) << d.output;
  fs::rename(at("ck1.exr"), at("ck.rank1.exr"));
  auto r = test::run(kMpirun + "2" + tray + "--resume " + at("ck.exr") + " -q --checkpoint " + at("ck.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read(at("one.exr")), read(at("b.exr")));
  EXPECT_EQ(read(at("one-aovs.exr")), read(at("b-aovs.exr")));
  auto m = test::run(test::tray_binary() + " merge " + at("ck.rank1.exr") + " " + at("ck.rank0.exr") + " --exr-float -o " + at("m.exr"));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(read(at("one.exr")), read(at("m.exr")));

  // Stopped by SIGTERM, as a scheduler ends a job (it signals mpirun and the ranks), once the
  // ranks have begun (their first checkpoints are there), in a render that takes about 4 s on
  // one process on this machine, sanitized or not. mpirun passes the signal on after its
  // odls_base_sigkill_timeout and kills the ranks after another; 2 s each leave the ranks 4 s
  // to save, also on a busy machine (the default, 1 s, can be too short for a disk that is
  // flushing a build).
  const long spp = std::clamp(long(3000 * 4.0 / seconds_3000), 3000l, 1l << 24);
  const std::string many = " -q --exr-float --threads 1 --spp " + std::to_string(spp) + " -o ";
  ASSERT_EQ(test::run(test::tray_binary() + " render " + scene + many + at("long.exr")).status, 0);
  const std::string ck = at("sig.ckpt.exr");
  const std::string patient = "mpirun --mca odls_base_sigkill_timeout 2" + kMpirun.substr(kMpirun.find(' '));
  auto s = test::run("sh -c '" + patient + "2" + tray + scene + many + at("sig.exr") + " --checkpoint " + ck +
                     " --checkpoint-every 0.2s & pid=$!; i=0; while [ ! -e " + at("sig.ckpt.rank1.exr") +
                     " ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; kill -TERM $pid; pkill -TERM -P $pid; wait $pid'");
  if (s.output.find("interrupted") == std::string::npos) {
    if (!stopped) GTEST_SKIP() << "neither render was stopped before it ended";
    return;
  }
  EXPECT_NE(s.output.find("continue with: mpirun -np 2 tray render --resume " + ck), std::string::npos) << s.output;
  EXPECT_FALSE(fs::exists(at("sig.exr")));  // the ranks' files hold the work; tray merge makes the image so far
  auto rs = test::run(kMpirun + "2" + tray + "--resume " + ck + " -q");
  ASSERT_EQ(rs.status, 0) << rs.output;
  EXPECT_EQ(read(at("long.exr")), read(at("sig.exr")));
}

}  // namespace
}  // namespace tray
